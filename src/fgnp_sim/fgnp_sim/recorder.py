"""
A recorder helper: raw CDR subscriptions on a node, written to a rosbag2/MCAP bag.

It takes a node instead of subclassing one (like tf2_ros's TransformBroadcaster), so the
`record` executable and `run --record` share it. Topics are subscribed as soon as they appear
in the graph, with the type and QoS their publishers offer; each message is written as the
bytes that arrived, stamped with the node's clock at reception (as `ros2 bag record` does).
"""

import importlib
import re

from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from .bag import BagWriter, qos

DEFAULT_TOPICS = ('world_state', 'cmd_vel', 'robot/pose', 'ball/pose',
                  'controller/active_node', '/clock')
_TYPE_NAME = re.compile(r'^([a-z][a-z0-9_]*)/msg/([A-Z][A-Za-z0-9]*)$')


def message_class(type_name):
    """Return the Python class of an installed message type `pkg/msg/Name`."""
    match = _TYPE_NAME.match(type_name)
    if not match:
        raise ValueError(f'not a message type name: {type_name!r}')
    from ament_index_python.packages import get_resource
    try:
        get_resource('rosidl_interfaces', match.group(1))
    except LookupError:
        raise ValueError(f'{match.group(1)} is not an installed interface package') from None
    return getattr(importlib.import_module(f'{match.group(1)}.msg'), match.group(2))


class Recorder:
    """Record `topics` (relative names resolve in the node's namespace) into a new bag."""

    def __init__(self, node, directory, topics=DEFAULT_TOPICS, poll_period=0.2):
        """Open the bag and start looking for the topics."""
        self.node = node
        self.topics = [node.resolve_topic_name(t) for t in topics]
        self.bag = BagWriter(directory)
        self.subscriptions = {}
        self.timer = node.create_timer(poll_period, self._discover)
        self._discover()

    def _discover(self):
        if self.bag is None:
            return
        available = dict(self.node.get_topic_names_and_types())
        for topic in self.topics:
            if topic in self.subscriptions or topic not in available:
                continue
            type_name = available[topic][0]
            publishers = self.node.get_publishers_info_by_topic(topic)
            if not publishers:
                continue
            try:
                cls = message_class(type_name)
            except (ValueError, ImportError, AttributeError) as error:
                self.node.get_logger().warning(f'not recording {topic}: {error}')
                self.subscriptions[topic] = None
                continue
            reliable = all(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE
                           for p in publishers)
            latched = all(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
                          for p in publishers)
            depth = max(p.qos_profile.depth for p in publishers)
            offered = [qos(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE,
                           p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL,
                           p.qos_profile.depth) for p in publishers]
            self.bag.add_topic(topic, type_name, offered)
            profile = QoSProfile(depth=max(depth, 100),
                                 reliability=ReliabilityPolicy.RELIABLE if reliable
                                 else ReliabilityPolicy.BEST_EFFORT,
                                 durability=DurabilityPolicy.TRANSIENT_LOCAL if latched
                                 else DurabilityPolicy.VOLATILE)
            self.subscriptions[topic] = self.node.create_subscription(
                cls, topic, lambda data, t=topic: self._write(t, data), profile, raw=True)
            self.node.get_logger().info(f'recording {topic} ({type_name})')

    def _write(self, topic, data):
        if self.bag is not None:
            self.bag.write_raw(topic, self.node.get_clock().now().nanoseconds, data)

    def counts(self):
        """Return {topic: messages written} so far."""
        return dict(self.bag.counts) if self.bag is not None else {}

    def close(self):
        """Stop subscribing and finish the bag (nothing recorded is lost)."""
        if self.bag is None:
            return
        self.node.destroy_timer(self.timer)
        for subscription in self.subscriptions.values():
            if subscription is not None:
                self.node.destroy_subscription(subscription)
        self.bag.close()
        self.bag = None
