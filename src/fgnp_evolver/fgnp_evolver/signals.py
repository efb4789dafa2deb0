"""SIGTERM handled like SIGINT, so that a command stops its children and exits cleanly."""

import signal

INTERRUPTED = 130  # the exit status of a command stopped by SIGINT or SIGTERM


def _interrupt(signum, frame):
    raise KeyboardInterrupt


def interrupt_on_sigterm():
    """Make SIGTERM raise KeyboardInterrupt in the main thread, as SIGINT does."""
    signal.signal(signal.SIGTERM, _interrupt)
