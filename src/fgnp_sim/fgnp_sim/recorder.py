"""
A recorder helper: raw CDR subscriptions on a node, written to a rosbag2/MCAP bag.

It takes a node instead of subclassing one (like tf2_ros's TransformBroadcaster), so the
`record` executable and `run --record` share it. Topics are subscribed as soon as they appear
in the graph, with the type and QoS their publishers offer; each message is written as the
bytes that arrived, stamped with the node's clock at reception (as `ros2 bag record` does).
"""

import glob
import importlib
import importlib.util
import os
import re

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message

from .bag import BagWriter, qos

DEFAULT_TOPICS = ('world_state', 'cmd_vel', 'robot/pose', 'ball/pose',
                  'controller/active_node', '/clock')
BEST_EFFORT_DEPTH = 1000  # samples a best-effort topic's reader holds before it drops
_TYPE_NAME = re.compile(r'^([a-z][a-z0-9_]*)/msg/([A-Z][A-Za-z0-9]*)$')


def message_class(type_name):
    """
    Return the Python class of a message type `pkg/msg/Name` that this process can import.

    Nothing named by the graph is imported unless it is a rosidl-generated interface package
    (its directory holds the `<pkg>_s__rosidl_typesupport_c` library), found where Python
    finds packages: the venv, a sourced install, or both. The ament index is not asked,
    since a venv's packages need not be on AMENT_PREFIX_PATH.
    """
    match = _TYPE_NAME.match(type_name)
    if not match:
        raise ValueError(f'not a message type name: {type_name!r}')
    package, name = match.groups()
    spec = importlib.util.find_spec(package)  # locates without importing
    locations = list(spec.submodule_search_locations or ()) if spec else []
    if not any(glob.glob(os.path.join(place, f'{package}_s__rosidl_typesupport_c*'))
               for place in locations):
        raise ValueError(f'{package} is not an interface package this Python can import')
    try:
        return getattr(importlib.import_module(f'{package}.msg'), name)
    except (ImportError, AttributeError):
        raise ValueError(f'{package} has no message {name}') from None


class RecorderError(ValueError):
    """A topic asked for by name that cannot be recorded."""


class Recorder:
    """Record `topics` (relative names resolve in the node's namespace) into a new bag."""

    def __init__(self, node, directory, topics=DEFAULT_TOPICS, poll_period=0.2,
                 strict=False, fed=None):
        """
        Open the bag and start looking for the topics.

        `strict` (topics asked for by name): a topic there at start-up whose type cannot be
        recorded raises RecorderError instead of being skipped with an error in the log.
        `fed`: {topic: (type `pkg/msg/Name`, QoSProfile)} that the node hands over itself
        (`feed`) instead of being subscribed: a node records the messages it acts on and
        sends from the first, none lost while a subscription of its own is matched.
        """
        self.node = node
        fed = {node.resolve_topic_name(t): spec for t, spec in (fed or {}).items()}
        self.topics = [t for t in (node.resolve_topic_name(t) for t in topics) if t not in fed]
        self.strict = strict
        self.subscriptions = {}
        self.bag = None
        if strict:
            self._check_types()
        self.bag = BagWriter(directory)
        for topic, (type_name, profile) in fed.items():
            self.bag.add_topic(topic, type_name, [qos(
                profile.reliability == ReliabilityPolicy.RELIABLE,
                profile.durability == DurabilityPolicy.TRANSIENT_LOCAL, profile.depth)])
        self.timer = node.create_timer(poll_period, self._discover)
        self._discover()

    def _check_types(self):
        available = dict(self.node.get_topic_names_and_types())
        for topic in self.topics:
            if topic in available:
                try:
                    message_class(available[topic][0])
                except ValueError as error:
                    raise RecorderError(f'cannot record {topic}: {error}') from None

    def _discover(self):
        if self.bag is None:
            return
        self.bag.flush_if_due()  # a quiet topic's last messages reach the disk too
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
            except ValueError as error:
                self.node.get_logger().error(f'not recording {topic}: {error}')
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
            # Reliable topics are kept whole (KEEP_ALL): with a bounded history a recorder
            # starved of CPU lost acknowledged samples (depth is not in discovery, so the
            # publisher's own is unknown here). Best-effort topics keep a deep last-N.
            profile = QoSProfile(
                history=HistoryPolicy.KEEP_ALL if reliable else HistoryPolicy.KEEP_LAST,
                depth=max(depth, BEST_EFFORT_DEPTH),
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

    def feed(self, topic, message):
        """Write a message of a `fed` topic (its resolved name), stamped with the node's clock."""
        if self.bag is not None:
            self.bag.write_raw(topic, self.node.get_clock().now().nanoseconds,
                               serialize_message(message))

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
