"""The `main()` of every FGNP node: spin, stop cleanly on a signal, report bad start-up input."""

import signal
import sys
import threading
import time

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.signals import SignalHandlerOptions

DRAIN_QUIET = 0.3  # s: after a stop request, handle what arrives until this long a lull
DRAIN_LIMIT = 10.0  # s: ... but no longer than this in all


def fast_executor(context=None):
    """
    Return the fastest single-threaded executor rclpy has.

    rclpy's EventsExecutor (C++, experimental in Jazzy) dispatches a lockstep round trip in a
    fraction of the SingleThreadedExecutor's Python overhead; the latter is the fallback.
    """
    try:
        from rclpy.experimental import EventsExecutor
        return EventsExecutor(context=context)
    except ImportError:
        from rclpy.executors import SingleThreadedExecutor
        return SingleThreadedExecutor(context=context)


def _drain(executor, node):
    # Handle what already arrived: a node with `activity()` (the recorder's message count)
    # is drained until that stops changing for DRAIN_QUIET, so a busy machine's backlog of
    # acknowledged messages is written, not dropped; any other node for DRAIN_QUIET.
    activity = getattr(node, 'activity', lambda: None)
    started = quiet_since = time.monotonic()
    last = activity()
    while rclpy.ok() and time.monotonic() - started < DRAIN_LIMIT:
        executor.spin_once(timeout_sec=0.01)
        now, current = time.monotonic(), activity()
        if current != last:
            last, quiet_since = current, now
        elif now - quiet_since >= DRAIN_QUIET:
            return


def spin_node(factory, args=None):
    """
    Create a node with `factory()` and spin it until SIGINT or SIGTERM; return an exit status.

    The signals only set a flag (rclpy's own handlers are off), so a signal that comes while
    the node is being built, or inside a callback, never leaves a half-made node or an open
    bag behind: the loop ends, messages that already arrived are handled (`_drain`), then
    the node is destroyed (its `destroy_node` finishes what it writes) and rclpy shuts down.
    Status 0 then. A refused parameter or start-up value (ValueError, ParameterException)
    prints one line and returns 2, no traceback.
    """
    stop = threading.Event()
    previous = {}
    for number in (signal.SIGINT, signal.SIGTERM):
        previous[number] = signal.signal(number, lambda *_: stop.set())
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    node = None
    executor = fast_executor()
    try:
        node = factory()
        executor.add_node(node)
        while not stop.is_set() and rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
        _drain(executor, node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ParameterException, ValueError) as error:
        print(f'error: {error}', file=sys.stderr)
        return 2
    finally:
        if node is not None:
            executor.remove_node(node)
            node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown()
        for number, handler in previous.items():
            signal.signal(number, handler)
    return 0
