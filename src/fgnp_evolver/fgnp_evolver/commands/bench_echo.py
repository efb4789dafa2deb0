"""
The benchmark's echo process: answer every `world_state` with one `cmd_vel` at once.

`python -m fgnp_evolver.commands.bench_echo /namespace`, started and stopped (SIGINT) by
`bench`'s DDS round-trip measurement, which times the fastest possible lockstep partner.
"""

import sys


def main(argv=None):
    """Echo in the namespace given as the first argument until interrupted."""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from fgnp_msgs.msg import WorldState
    from geometry_msgs.msg import Twist
    from fgnp_sim.ros_main import fast_executor
    from fgnp_sim.ros_qos import command_qos, world_state_qos
    argv = sys.argv[1:] if argv is None else argv
    rclpy.init()
    node = rclpy.create_node('bench_echo', namespace=argv[0])
    pub = node.create_publisher(Twist, 'cmd_vel', command_qos())
    reply = Twist()
    node.create_subscription(WorldState, 'world_state', lambda msg: pub.publish(reply),
                             world_state_qos())
    executor = fast_executor()
    executor.add_node(node)
    try:
        while rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        executor.remove_node(node)
        node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
