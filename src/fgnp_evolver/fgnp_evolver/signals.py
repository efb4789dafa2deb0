"""
SIGTERM handled like SIGINT, so that a command stops its children and exits cleanly.

The handler raises KeyboardInterrupt, except inside `deferred()`: there (around rclpy's
C++ executor, which turns an exception raised in a callback into a RuntimeError) it only
marks the interrupt, and `check_interrupt()` raises it once the executor has returned.
"""

import contextlib
import signal

INTERRUPTED = 130  # the exit status of a command stopped by SIGINT or SIGTERM

_state = {'deferred': 0, 'pending': False}


def _interrupt(signum, frame):
    if _state['deferred']:
        _state['pending'] = True
        return
    raise KeyboardInterrupt


def interrupt_on_sigterm():
    """Make SIGTERM raise KeyboardInterrupt in the main thread, as SIGINT does."""
    signal.signal(signal.SIGTERM, _interrupt)


@contextlib.contextmanager
def deferred():
    """Hold a SIGTERM that arrives within until `check_interrupt()`."""
    _state['deferred'] += 1
    try:
        yield
    finally:
        _state['deferred'] -= 1


def check_interrupt():
    """Raise KeyboardInterrupt if a SIGTERM was held."""
    if _state['pending']:
        _state['pending'] = False
        raise KeyboardInterrupt
