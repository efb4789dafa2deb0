"""
What a ROS 2 user expects of a simulator and its controller, tried with outside rclpy clients.

TF beside odom, one /clock owner of several simulators, start-up at the same instant, a
renamed simulator, the two velocity types. Each node runs as `ros2 run` starts it.
"""

import math
import os
import signal

from conftest import REPO, wait_for
from fgnp_msgs.msg import WorldState
from fgnp_sim.ros_qos import world_state_qos
from nav_msgs.msg import Odometry
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from tf2_msgs.msg import TFMessage

BEST = os.path.join(REPO, 'results', 'paper', 'best.json')
# tf2_msgs/msg/TFMessage's type hash in ROS 2 Jazzy: the workspace's fallback must be the
# same type on the wire as a full install's.
JAZZY_TF_MESSAGE_HASH = 'RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087'


class Observer:
    """An outside node: subscriptions of its own, spun by the test."""

    def __init__(self, name='fit_observer'):
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(name, context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def spin(self, timeout):
        self.executor.spin_once(timeout_sec=timeout)

    def wait(self, condition, what, timeout=60):
        wait_for(condition, what, spin=self.spin, timeout=timeout)

    def collect(self, msg_type, topic, qos=None):
        received = []
        if qos is None:  # world_state as the controller asks for it: a late match gets the last
            qos = world_state_qos(late_join=True) if msg_type is WorldState else QoSProfile(
                depth=2048, reliability=ReliabilityPolicy.RELIABLE)
        self.node.create_subscription(msg_type, topic, received.append, qos)
        return received

    def settle(self, topics):
        """Wait until the graph shows a publisher on each topic, then a second more."""
        self.wait(lambda: all(self.node.get_publishers_info_by_topic(t) for t in topics),
                  f'publishers on {topics}')
        for _ in range(20):  # the subscriptions match shortly after the graph shows them
            self.spin(0.05)

    def close(self):
        self.executor.remove_node(self.node)
        self.node.destroy_node()
        self.executor.shutdown()
        rclpy.try_shutdown(context=self.context)


@pytest.fixture
def observer():
    watcher = Observer()
    yield watcher
    watcher.close()


def executable(package, name):
    """Return the installed executable itself, as a launch file starts it (no `ros2 run`)."""
    from ament_index_python.packages import get_package_prefix
    return os.path.join(get_package_prefix(package), 'lib', package, name)


def sim(processes, namespace, *parameters, node_name=None, direct=False):
    command = [executable('fgnp_sim', 'sim')] if direct else ['ros2', 'run', 'fgnp_sim', 'sim']
    argv = command + ['--ros-args', '-r', f'__ns:={namespace}']
    if node_name:
        argv += ['-r', f'__node:={node_name}']
    for parameter in parameters:
        argv += ['-p', parameter]
    return processes.start(*argv)


def controller(processes, namespace, *parameters, remaps=(), direct=False):
    command = [executable('fgnp_controller', 'run')] if direct else \
        ['ros2', 'run', 'fgnp_controller', 'run']
    argv = command + ['--genome', BEST, '--ros-args', '-r', f'__ns:={namespace}']
    for remap in remaps:
        argv += ['-r', remap]
    for parameter in parameters:
        argv += ['-p', parameter]
    return processes.start(*argv)


def stop_cleanly(processes, *children, timeout=15.0):
    errors = []
    for child in children:
        code, _, err = processes.stop(child, signal.SIGINT, timeout=timeout)
        assert code == 0 and 'Traceback' not in err, err
        errors.append(err)
    return errors


def test_the_tf_message_is_the_jazzy_type():
    import json
    from ament_index_python.packages import get_package_share_directory
    path = os.path.join(get_package_share_directory('tf2_msgs'), 'msg', 'TFMessage.json')
    with open(path) as stream:
        hashes = json.load(stream)['type_hashes']
    assert hashes[0] == {'type_name': 'tf2_msgs/msg/TFMessage',
                         'hash_string': JAZZY_TF_MESSAGE_HASH}


def test_tf_carries_the_robot_where_odom_says_at_every_step(observer, processes):
    # The root namespace, as a user starts one simulator: the frames are on /tf itself.
    tf, odometry = observer.collect(TFMessage, '/tf'), observer.collect(Odometry, '/odom')
    states = observer.collect(WorldState, '/world_state')
    children = [sim(processes, '/', 'mode:=lockstep', 'max_steps:=80')]
    observer.settle(['/tf', '/odom', '/world_state'])  # matched before the episode moves
    children.append(controller(processes, '/', 'auto_reset:=false'))
    observer.wait(lambda: any(s.done for s in states), 'the start-up episode')
    observer.wait(lambda: len(odometry) >= 80 and len(tf) >= 80, 'odom and tf of each step')
    stop_cleanly(processes, *reversed(children))
    by_stamp = {(o.header.stamp.sec, o.header.stamp.nanosec): o for o in odometry}
    compared = 0
    for message in tf:
        frames = {t.child_frame_id: t for t in message.transforms}
        assert set(frames) == {'base_link', 'ball'}
        robot = frames['base_link']
        assert robot.header.frame_id == 'field' == frames['ball'].header.frame_id
        odom = by_stamp[(robot.header.stamp.sec, robot.header.stamp.nanosec)]
        assert (robot.transform.translation.x, robot.transform.translation.y) == \
            (odom.pose.pose.position.x, odom.pose.pose.position.y)
        assert (robot.transform.rotation.z, robot.transform.rotation.w) == \
            (odom.pose.pose.orientation.z, odom.pose.pose.orientation.w)
        compared += 1
    assert compared >= 80
    moved = {(m.transforms[0].transform.translation.x, m.transforms[0].transform.translation.y)
             for m in tf}
    assert len(moved) > 40  # the robot drove: not one pose repeated


def test_one_clock_owner_beside_another_pair_and_time_never_goes_back(observer, processes):
    # Two pairs side by side, realtime, short episodes so that both reset often: only the
    # simulator given publish_clock:=true publishes /clock, the other says so in one line.
    ticks = observer.collect(Clock, '/clock', QoSProfile(
        depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT))
    owner = sim(processes, '/fit_c0', 'publish_clock:=true')
    other = sim(processes, '/fit_c1')
    pairs = [controller(processes, '/fit_c0', 'episode_steps:=40'),
             controller(processes, '/fit_c1', 'episode_steps:=40')]
    states = observer.collect(WorldState, '/fit_c1/world_state')
    observer.wait(lambda: len({s.episode for s in states}) >= 4, 'resets of the other pair')
    observer.wait(lambda: len(ticks) > 300, 'five seconds of /clock')
    assert len(observer.node.get_publishers_info_by_topic('/clock')) == 1
    stop_cleanly(processes, *pairs)
    owner_err, other_err = stop_cleanly(processes, owner, other)
    stamps = [t.clock.sec * 10 ** 9 + t.clock.nanosec for t in ticks]
    assert all(a < b for a, b in zip(stamps, stamps[1:]))
    assert 'not publishing /clock' in other_err and 'not publishing' not in owner_err


def test_twenty_pairs_started_at_the_same_instant_each_play_their_episode(
        observer, processes):
    # As a launch file starts them, with no reset to hide a stall.
    count = 20
    done = {}
    for k in range(count):
        observer.node.create_subscription(
            WorldState, f'/fit_s{k}/world_state',
            lambda m, k=k: done.setdefault(k, m.step) if m.done else None,
            world_state_qos(late_join=True))
    children = []
    for k in range(count):
        children.append(sim(processes, f'/fit_s{k}', 'mode:=lockstep', 'max_steps:=30',
                            direct=True))
        children.append(controller(processes, f'/fit_s{k}', 'auto_reset:=false', direct=True))
    observer.wait(lambda: len(done) == count, 'every start-up episode to its end', 240)
    assert set(done.values()) == {30}
    # 40 nodes and the observer on two cores: on a fresh-clone CI run one simulator took
    # longer than 15 s to finish after its SIGINT (it exited cleanly in every rerun here,
    # 9 of 9); a clean exit is what is checked, not how fast.
    stop_cleanly(processes, *children, timeout=60.0)


def test_a_renamed_simulator_says_so_and_a_remap_reaches_it(observer, processes):
    states = {ns: observer.collect(WorldState, f'{ns}/world_state')
              for ns in ('/fit_r0', '/fit_r1')}
    sims = [sim(processes, ns, 'mode:=lockstep', 'max_steps:=20', node_name='field_sim')
            for ns in states]
    observer.settle([f'{ns}/world_state' for ns in states])
    plain = controller(processes, '/fit_r0', 'idle_reset:=0.5')
    remapped = controller(processes, '/fit_r1', 'idle_reset:=0.5',
                          remaps=['sim/reset:=field_sim/reset'])
    observer.wait(lambda: any(s.episode >= 2 for s in states['/fit_r1']),
                  'episodes of the remapped controller')
    observer.wait(lambda: any(s.done for s in states['/fit_r0']), 'the start-up episode')
    plain_err, _ = stop_cleanly(processes, plain, remapped)
    stop_cleanly(processes, *sims)
    assert {s.episode for s in states['/fit_r0']} == {0}
    said = [line for line in plain_err.splitlines() if 'no reset service' in line]
    assert len(said) == 1 and '/fit_r0/sim/reset' in said[0]


@pytest.mark.parametrize('stamped', [True, False])
def test_both_velocity_types_drive_and_a_mismatch_is_said_by_both_nodes(observer, processes,
                                                                        stamped):
    flag = f'use_stamped_velocity:={str(stamped).lower()}'
    ns = f'/fit_v{int(stamped)}'
    states = observer.collect(WorldState, f'{ns}/world_state')
    children = [sim(processes, ns, 'mode:=lockstep', 'max_steps:=50', flag)]
    observer.settle([f'{ns}/world_state'])  # it sees the episode from its first step
    children.append(controller(processes, ns, 'auto_reset:=false', flag))
    observer.wait(lambda: any(s.done for s in states), 'an episode driven')
    assert math.hypot(states[-1].robot.x - states[0].robot.x,
                      states[-1].robot.y - states[0].robot.y) > 0.05
    # The other type on the same topic: nothing goes through, and each node says so.
    other = f'use_stamped_velocity:={str(not stamped).lower()}'
    odd_ns = f'/fit_w{int(stamped)}'
    odd = [sim(processes, odd_ns, 'mode:=lockstep', flag),
           controller(processes, odd_ns, 'auto_reset:=false', other)]
    publishers = observer.node.get_publishers_info_by_topic
    observer.wait(lambda: len(publishers(f'{odd_ns}/cmd_vel')) == 1, 'the odd controller')
    observer.wait(lambda: len(publishers(f'{odd_ns}/world_state')) == 1, 'the odd simulator')
    for _ in range(60):  # the nodes look every second
        observer.spin(0.05)
    sim_err, controller_err = stop_cleanly(processes, *odd)
    stop_cleanly(processes, *children)
    for err in (sim_err, controller_err):
        assert sum('speak another type' in line for line in err.splitlines()) == 1, err


def test_a_lockstep_controller_that_joins_late_gets_the_pending_state_once(observer,
                                                                           processes):
    # The simulator waits on its step 0; a controller joining later gets that state as a late
    # joiner, and an outside subscriber never sees any state twice.
    states = observer.collect(WorldState, '/fit_late/world_state')
    simulator = sim(processes, '/fit_late', 'mode:=lockstep', 'max_steps:=25')
    observer.settle(['/fit_late/world_state'])
    extra = [Observer(f'fit_joiner_{k}') for k in range(3)]  # subscribers that join later
    try:
        for joiner in extra:
            joiner.collect(WorldState, '/fit_late/world_state')
            joiner.spin(0.2)
        pair = controller(processes, '/fit_late', 'auto_reset:=false')
        observer.wait(lambda: any(s.done for s in states), 'the episode')
    finally:
        for joiner in extra:
            joiner.close()
    stop_cleanly(processes, pair, simulator)
    keys = [(s.episode, s.step) for s in states]
    assert len(keys) == len(set(keys)) and keys[-1] == (0, 25)
