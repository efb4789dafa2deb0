"""The `main()` of every FGNP node: spin, shut down cleanly, report bad start-up input."""

import sys

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException


def spin_node(factory, args=None, executor=None):
    """
    Create a node with `factory()` and spin it until shut down; return an exit status.

    SIGINT and SIGTERM end it cleanly (status 0). A parameter or start-up value that is
    refused (ValueError, ParameterException) prints one line and returns 2, no traceback.
    """
    rclpy.init(args=args)
    node = None
    try:
        node = factory()
        if executor is None:
            rclpy.spin(node)
        else:
            executor.add_node(node)
            executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except (ParameterException, ValueError) as error:
        print(f'error: {error}', file=sys.stderr)
        return 2
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
