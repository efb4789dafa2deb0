"""
`ros2 run fgnp_sim record -o DIR [topics...]`: record topics into a rosbag2/MCAP bag.

Default topics: world_state, cmd_vel, robot/pose, ball/pose, controller/active_node, /clock
(relative names resolve in the node's namespace: `--ros-args -r __ns:=/w0`). SIGINT or
SIGTERM finishes the bag, so nothing recorded is lost.
"""

import argparse
import os
import sys

from rclpy.node import Node
import rclpy.utilities

from .recorder import DEFAULT_TOPICS, Recorder
from .ros_main import spin_node


class RecordNode(Node):
    """A node that only records."""

    def __init__(self, directory, topics, strict=False):
        """Start recording into `directory`; `strict` for topics asked for by name."""
        super().__init__('recorder')
        self.directory = directory
        self.recorder = Recorder(self, directory, topics, strict=strict)
        self.get_logger().info(f'recording into {directory}')

    def activity(self):
        """Return how many messages were recorded so far (stopping drains until it stays)."""
        return sum(self.recorder.counts().values())

    def destroy_node(self):
        """Finish the bag, then destroy the node."""
        counts = self.recorder.counts()
        self.recorder.close()
        self.get_logger().info(f'bag finished: {self.directory}, '
                               f'{sum(counts.values())} messages')
        super().destroy_node()


def main(args=None):
    """Parse arguments and record until SIGINT or SIGTERM."""
    argv = sys.argv if args is None else args
    parser = argparse.ArgumentParser(prog='ros2 run fgnp_sim record',
                                     description='Record topics into a rosbag2 MCAP bag.')
    parser.add_argument('-o', '--output', required=True, help='bag directory to create')
    parser.add_argument('topics', nargs='*', default=list(DEFAULT_TOPICS))
    options = parser.parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    if os.path.exists(options.output):
        print(f'error: {options.output} exists: a bag is never overwritten', file=sys.stderr)
        return 2
    strict = options.topics != list(DEFAULT_TOPICS)
    return spin_node(lambda: RecordNode(options.output, options.topics, strict), argv)


if __name__ == '__main__':
    sys.exit(main())
