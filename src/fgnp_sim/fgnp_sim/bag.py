"""
rosbag2 bags with MCAP storage, written with rosbags (pure Python, no ROS needed).

`BagWriter` registers the fgnp_msgs types from their installed `.msg` files, so the bag's
`ros2msg` schemas include them, and writes either raw CDR (from a recorder) or messages it
serialises itself (from an episode run in process). `write_episode` turns core `State`s into
the topics a live run publishes, so an evolved individual's test episode can be recorded
without DDS and looks the same in `ros2 bag play`, Foxglove or the plotting tools.

Crash safety: the writer puts what it has on disk as a whole MCAP chunk at least every
FLUSH_PERIOD, so a recorder killed with SIGKILL (no metadata.yaml, no MCAP summary) loses at
most that much, and `recover` (`ros2 run fgnp_sim recover BAG`) rebuilds such a bag in place
into one that rosbags and mcap's indexed reader both open.
"""

import glob
import math
import os
import shutil
import struct
import time

from rosbags.interfaces import (Qos, QosDurability, QosHistory, QosLiveliness,
                                QosReliability, QosTime)
from rosbags.rosbag2 import StoragePlugin, Writer
from rosbags.rosbag2.metadata import parse_qos
from rosbags.typesys import get_types_from_msg, get_typestore, Stores

_INTERFACE_PACKAGES = ('fgnp_msgs',)
_NEVER = QosTime(sec=0x7FFFFFFF, nsec=0xFFFFFFFF)
FLUSH_PERIOD = 1.0  # s: the most of a recording that a killed recorder can lose


def typestore():
    """Return a Jazzy typestore that also knows the fgnp_msgs types."""
    from ament_index_python.packages import get_package_share_directory
    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for package in _INTERFACE_PACKAGES:
        share = get_package_share_directory(package)
        for path in sorted(glob.glob(os.path.join(share, 'msg', '*.msg'))):
            name = f'{package}/msg/{os.path.splitext(os.path.basename(path))[0]}'
            with open(path) as stream:
                types.update(get_types_from_msg(stream.read(), name))
    store.register(types)
    return store


def qos(reliable=True, transient_local=False, depth=10):
    """Return a rosbags Qos profile (for offered_qos_profiles in metadata.yaml)."""
    return Qos(history=QosHistory.KEEP_LAST, depth=depth,
               reliability=QosReliability.RELIABLE if reliable else QosReliability.BEST_EFFORT,
               durability=QosDurability.TRANSIENT_LOCAL if transient_local
               else QosDurability.VOLATILE,
               deadline=_NEVER, lifespan=_NEVER, liveliness=QosLiveliness.AUTOMATIC,
               liveliness_lease_duration=_NEVER, avoid_ros_namespace_conventions=False)


class BagWriter:
    """A rosbag2 bag (metadata.yaml version 9 + .mcap, ros2 profile) being written."""

    def __init__(self, path, store=None, flush_period=FLUSH_PERIOD):
        """Open a new bag directory at `path` (it must not exist); flush every flush_period s."""
        self.store = store or typestore()
        self.path = path
        self.writer = Writer(path, version=9, storage_plugin=StoragePlugin.MCAP)
        self.writer.open()
        self.connections = {}
        self.counts = {}
        self.flush_period = flush_period
        self.last_flush = time.monotonic()

    def add_topic(self, topic, msgtype, offered_qos=()):
        """Declare a topic of type `pkg/msg/Name` once; later calls return the same one."""
        if topic not in self.connections:
            self.connections[topic] = self.writer.add_connection(
                topic, msgtype, typestore=self.store, offered_qos_profiles=list(offered_qos))
            self.counts[topic] = 0
        return self.connections[topic]

    def write_raw(self, topic, timestamp_ns, data):
        """Write serialised CDR bytes on a declared topic at a time in ns."""
        self.writer.write(self.connections[topic], int(timestamp_ns), bytes(data))
        self.counts[topic] += 1
        self.flush_if_due()

    def flush_if_due(self):
        """Put the messages so far on disk as a whole chunk, once flush_period has passed."""
        now = time.monotonic()
        if self.writer is None or now - self.last_flush < self.flush_period:
            return
        self.last_flush = now
        # rosbags (pinned) keeps the open chunk in memory until it holds 1 MiB: closing it
        # early is its own close_chunk, and a test kills a recorder to hold it to that.
        storage = self.writer.storage
        if storage.chunk.msgs:
            storage.close_chunk()
        storage.bio.flush()

    def write(self, topic, timestamp_ns, message):
        """Serialise a rosbags message object and write it."""
        self.write_raw(topic, timestamp_ns,
                       self.store.serialize_cdr(message, self.connections[topic].msgtype))

    def close(self):
        """Finish the bag: chunk index, statistics and metadata.yaml."""
        if self.writer is not None:
            self.writer.close()
            self.writer = None

    def __enter__(self):
        """Use as a context manager."""
        return self

    def __exit__(self, *exc):
        """Close on leaving the block."""
        self.close()


EPISODE_TOPICS = {
    'world_state': 'fgnp_msgs/msg/WorldState', 'cmd_vel': 'geometry_msgs/msg/Twist',
    'robot/pose': 'geometry_msgs/msg/PoseStamped', 'ball/pose': 'geometry_msgs/msg/PoseStamped',
    'controller/active_node': 'fgnp_msgs/msg/ActiveNode', '/clock': 'rosgraph_msgs/msg/Clock',
}


def _topic(namespace, name):
    return name if name.startswith('/') else f"{namespace.rstrip('/')}/{name}"


def write_episode(bag, states, control_period, active_nodes=None, namespace='/',
                  start_ns=0):
    """
    Write one episode's states as a live run publishes them.

    `states` are core `State`s from step 0; `active_nodes` optionally gives the (id, type) of
    the GNP node that acted at each step 0..N-1. Stamps are simulation time from `start_ns`;
    returns the stamp after the last state, to chain episodes in one bag.
    """
    types = bag.store.types
    msg = {name: types[msgtype] for name, msgtype in EPISODE_TOPICS.items()}
    for name, msgtype in EPISODE_TOPICS.items():
        bag.add_topic(_topic(namespace, name), msgtype,
                      [qos(depth=2048)] if name == 'world_state' else [qos()])
    time_cls = types['builtin_interfaces/msg/Time']
    header_cls = types['std_msgs/msg/Header']
    vector = types['geometry_msgs/msg/Vector3']
    pose2d = types['geometry_msgs/msg/Pose2D']
    twist = types['geometry_msgs/msg/Twist']
    period_ns = round(control_period * 1e9)
    stamp_ns = start_ns
    for index, s in enumerate(states):
        stamp_ns = start_ns + s.step * period_ns
        stamp = time_cls(sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9)
        header = header_cls(stamp=stamp, frame_id='field')
        command = twist(linear=vector(x=s.command_linear, y=0.0, z=0.0),
                        angular=vector(x=0.0, y=0.0, z=s.command_angular))
        state_msg = msg['world_state'](
            header=header, episode=s.episode, step=s.step,
            robot=pose2d(x=s.robot_x, y=s.robot_y, theta=s.robot_theta),
            robot_velocity=twist(linear=vector(x=s.robot_vx, y=s.robot_vy, z=0.0),
                                 angular=vector(x=0.0, y=0.0, z=s.robot_omega)),
            ball=pose2d(x=s.ball_x, y=s.ball_y, theta=0.0),
            ball_velocity=vector(x=s.ball_vx, y=s.ball_vy, z=0.0), command=command,
            wall_contact=bool(s.wall_contact), done=bool(s.done))
        bag.write(_topic(namespace, 'world_state'), stamp_ns, state_msg)
        for name, (x, y, theta) in (('robot/pose', (s.robot_x, s.robot_y, s.robot_theta)),
                                    ('ball/pose', (s.ball_x, s.ball_y, 0.0))):
            pose = _pose_stamped(types, header, x, y, theta)
            bag.write(_topic(namespace, name), stamp_ns, pose)
        if stamp_ns > 0:
            # As the live simulator: time 0 means "not set yet" to a node on sim time, so
            # /clock starts with step 1.
            bag.write('/clock', stamp_ns, msg['/clock'](clock=stamp))
        if index + 1 < len(states):
            nxt = states[index + 1]
            # The command answering this state is the one applied in the next step.
            bag.write(_topic(namespace, 'cmd_vel'), stamp_ns, twist(
                linear=vector(x=nxt.command_linear, y=0.0, z=0.0),
                angular=vector(x=0.0, y=0.0, z=nxt.command_angular)))
            if active_nodes is not None and index < len(active_nodes):
                node_id, node_type = active_nodes[index]
                bag.write(_topic(namespace, 'controller/active_node'), stamp_ns,
                          msg['controller/active_node'](header=header, episode=s.episode,
                                                        step=s.step, node_id=int(node_id),
                                                        node_type=node_type))
    return stamp_ns + period_ns


def _pose_stamped(types, header, x, y, theta):
    point = types['geometry_msgs/msg/Point'](x=x, y=y, z=0.0)
    orientation = types['geometry_msgs/msg/Quaternion'](x=0.0, y=0.0, z=math.sin(theta / 2),
                                                        w=math.cos(theta / 2))
    return types['geometry_msgs/msg/PoseStamped'](
        header=header, pose=types['geometry_msgs/msg/Pose'](position=point,
                                                            orientation=orientation))


def read_episodes(path):
    """
    Read a bag's world_state and active_node topics, per episode.

    Returns {episode: {'states': [row in STATE_FIELDS order, ...], 'active': [(step, id,
    type), ...]}}, states sorted by step. Any topic of type fgnp_msgs/msg/WorldState counts.
    """
    from pathlib import Path

    from rosbags.highlevel import AnyReader
    episodes = {}
    with AnyReader([Path(path)], default_typestore=typestore()) as reader:
        wanted = [c for c in reader.connections
                  if c.msgtype in ('fgnp_msgs/msg/WorldState', 'fgnp_msgs/msg/ActiveNode')]
        for connection, _, raw in reader.messages(connections=wanted):
            msg = reader.deserialize(raw, connection.msgtype)
            record = episodes.setdefault(int(msg.episode), {'states': [], 'active': []})
            if connection.msgtype == 'fgnp_msgs/msg/ActiveNode':
                record['active'].append((int(msg.step), int(msg.node_id), msg.node_type))
                continue
            stamp = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
            record['states'].append((
                msg.episode, msg.step, stamp, msg.robot.x, msg.robot.y, msg.robot.theta,
                msg.robot_velocity.linear.x, msg.robot_velocity.linear.y,
                msg.robot_velocity.angular.z, msg.ball.x, msg.ball.y, msg.ball_velocity.x,
                msg.ball_velocity.y, msg.command.linear.x, msg.command.angular.z,
                float(msg.wall_contact), float(msg.done)))
    for record in episodes.values():
        record['states'].sort(key=lambda row: row[1])
        record['active'].sort()
    return episodes


class RecoverError(ValueError):
    """A bag that `recover` cannot rebuild (not a killed recording of this kind)."""


def _records(path):
    # Every whole record of a possibly truncated MCAP file, in order (a streaming read: the
    # summary an indexed reader needs is what a killed writer never wrote).
    from mcap.exceptions import McapError
    from mcap.records import Channel, Message, Schema
    from mcap.stream_reader import StreamReader
    with open(path, 'rb') as stream:
        reader = StreamReader(stream, skip_magic=False)
        try:
            for record in reader.records:
                if isinstance(record, (Schema, Channel, Message)):
                    yield record
        except (McapError, struct.error, EOFError, ValueError):
            return  # the cut: a record the writer had not finished


def recover(path):
    """
    Rebuild a killed recording's bag in place; return {topic: messages recovered}.

    The bag directory's one `.mcap` is read as far as it is whole, and a complete bag
    (metadata.yaml, indexed MCAP with summary) with the same topics, types, offered QoS and
    message times replaces it. A bag that is already complete is refused (nothing to do).
    """
    from mcap.records import Channel, Message, Schema
    path = os.path.abspath(path)
    if os.path.isfile(os.path.join(path, 'metadata.yaml')):
        raise RecoverError(f'{path} has a metadata.yaml: it is a finished bag, nothing to do')
    files = glob.glob(os.path.join(path, '*.mcap'))
    if len(files) != 1:
        raise RecoverError(f'{path} holds {len(files)} .mcap files, not one: not a bag '
                           'recorded here')
    schemas, channels, messages = {}, {}, []
    for record in _records(files[0]):
        if isinstance(record, Schema):
            schemas[record.id] = record
        elif isinstance(record, Channel):
            channels[record.id] = record
        elif isinstance(record, Message) and record.channel_id in channels:
            messages.append(record)
    store = typestore()
    rebuilt = path.rstrip(os.sep) + '.recovering'
    if os.path.exists(rebuilt):
        shutil.rmtree(rebuilt)  # an earlier recover stopped halfway
    with BagWriter(rebuilt, store, flush_period=math.inf) as bag:
        topics = {}
        for channel in channels.values():
            msgtype = schemas[channel.schema_id].name
            if msgtype not in store.types:
                store.register(get_types_from_msg(
                    schemas[channel.schema_id].data.decode(), msgtype))
            offered = parse_qos(channel.metadata.get('offered_qos_profiles', '') or [])
            bag.add_topic(channel.topic, msgtype, offered)
            topics[channel.id] = channel.topic
        for message in messages:
            bag.write_raw(topics[message.channel_id], message.log_time, message.data)
        counts = dict(bag.counts)
    # The rebuilt bag takes the killed one's name and place, file by file.
    made = f'{os.path.basename(rebuilt)}.mcap'
    os.replace(os.path.join(rebuilt, made), files[0])
    with open(os.path.join(rebuilt, 'metadata.yaml')) as stream:
        metadata = stream.read().replace(made, os.path.basename(files[0]))
    with open(os.path.join(path, 'metadata.yaml'), 'w') as stream:
        stream.write(metadata)
    shutil.rmtree(rebuilt)
    return counts
