"""Bags: the recorder's rosbag2/MCAP output read back by rosbags and by mcap, SIGTERM safe."""

import glob
import math
import os
from pathlib import Path
import signal

from conftest import REPO, wait_for
from fgnp_msgs.msg import WorldState
from fgnp_msgs.srv import ResetEpisode
from fgnp_sim.ros_qos import world_state_qos
from geometry_msgs.msg import Twist
from mcap_ros2.reader import read_ros2_messages
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosbags.highlevel import AnyReader
import yaml


@pytest.fixture
def ros():
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('bag_test', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    yield node, executor
    executor.remove_node(node)
    node.destroy_node()
    executor.shutdown()
    rclpy.try_shutdown(context=context)


def read_with_rosbags(path, topic):
    with AnyReader([Path(path)]) as reader:
        connections = [c for c in reader.connections if c.topic == topic]
        return [reader.deserialize(raw, c.msgtype)
                for c, _, raw in reader.messages(connections=connections)]


def read_with_mcap(path, topic):
    (mcap_file,) = glob.glob(os.path.join(path, '*.mcap'))
    return [m.ros_msg for m in read_ros2_messages(mcap_file, topics=[topic])]


def start_recorder(processes, bag, namespace, *topics, **kwargs):
    """Start `ros2 run fgnp_sim record` into `bag` in `namespace` (default topics: none given)."""
    return processes.start('ros2', 'run', 'fgnp_sim', 'record', '-o', str(bag), *topics,
                           '--ros-args', '-r', f'__ns:={namespace}', **kwargs)


def test_recorder_writes_exactly_what_was_published_and_finishes_on_sigterm(ros, processes,
                                                                            tmp_path):
    node, executor = ros
    bag = tmp_path / 'bag'
    recorder = start_recorder(processes, bag, '/rec1', 'world_state', 'cmd_vel')
    reliable = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
    states = node.create_publisher(WorldState, '/rec1/world_state', reliable)
    commands = node.create_publisher(Twist, '/rec1/cmd_vel', reliable)

    def spin(timeout):
        executor.spin_once(timeout_sec=timeout)
    wait_for(lambda: states.get_subscription_count() and commands.get_subscription_count(),
             'the recorder to subscribe', spin)
    for step in range(120):
        msg = WorldState(episode=4, step=step, wall_contact=step % 7 == 0, done=step == 119)
        msg.robot.x, msg.robot.theta, msg.ball.y = 0.01 * step, -0.5, math.pi / (step + 1)
        msg.header.frame_id = 'field'
        states.publish(msg)
        if step % 2 == 0:
            command = Twist()
            command.linear.x, command.angular.z = 0.5 + step, -float(step)
            commands.publish(command)
    assert states.wait_for_all_acked() and commands.wait_for_all_acked()
    code, _, err = processes.stop(recorder, signal.SIGTERM)
    assert code == 0, err

    metadata = yaml.safe_load((bag / 'metadata.yaml').read_text())['rosbag2_bagfile_information']
    assert metadata['version'] == 9 and metadata['storage_identifier'] == 'mcap'
    counts = {t['topic_metadata']['name']: t['message_count']
              for t in metadata['topics_with_message_count']}
    assert counts == {'/rec1/world_state': 120, '/rec1/cmd_vel': 60}
    offered = metadata['topics_with_message_count'][0]['topic_metadata']['offered_qos_profiles']
    assert offered and offered[0]['reliability'] in (1, 'reliable')
    for reader in (read_with_rosbags, read_with_mcap):
        decoded = reader(bag, '/rec1/world_state')
        assert [m.step for m in decoded] == list(range(120))
        assert [m.robot.x for m in decoded] == [0.01 * s for s in range(120)]
        assert [m.ball.y for m in decoded] == [math.pi / (s + 1) for s in range(120)]
        assert [m.wall_contact for m in decoded] == [s % 7 == 0 for s in range(120)]
        assert decoded[-1].done and decoded[0].header.frame_id == 'field'
        twists = reader(bag, '/rec1/cmd_vel')
        assert [t.angular.z for t in twists] == [-float(s) for s in range(0, 120, 2)]


def test_a_recorder_stopped_right_after_a_burst_writes_every_acknowledged_message(
        ros, processes, tmp_path):
    # Stopped the moment the last of 3,000 states is acknowledged, the recorder still has a
    # backlog to write: it drains until the messages stop coming, not for a fixed moment.
    node, executor = ros
    bag = tmp_path / 'bag'
    recorder = start_recorder(processes, bag, '/rec_burst', 'world_state')
    states = node.create_publisher(WorldState, '/rec_burst/world_state',
                                   QoSProfile(depth=4000, reliability=ReliabilityPolicy.RELIABLE))
    wait_for(states.get_subscription_count, 'the recorder to subscribe',
             lambda timeout: executor.spin_once(timeout_sec=timeout))
    for step in range(3000):
        states.publish(WorldState(episode=1, step=step))
    assert states.wait_for_all_acked()
    code, _, err = processes.stop(recorder, signal.SIGTERM, timeout=60.0)
    assert code == 0, err
    assert [m.step for m in read_with_mcap(bag, '/rec_burst/world_state')] == \
        list(range(3000))


def test_the_mcap_file_has_the_ros2_profile_and_schemas(ros, processes, tmp_path):
    from mcap.reader import make_reader
    node, executor = ros
    bag = tmp_path / 'bag'
    recorder = start_recorder(processes, bag, '/rec2')
    pub = node.create_publisher(WorldState, '/rec2/world_state',
                                QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
    wait_for(lambda: pub.get_subscription_count(), 'the recorder',
             lambda t: executor.spin_once(timeout_sec=t))
    pub.publish(WorldState(step=1))
    assert pub.wait_for_all_acked()
    code, _, err = processes.stop(recorder, signal.SIGINT)
    assert code == 0, err
    (mcap_file,) = glob.glob(str(bag / '*.mcap'))
    with open(mcap_file, 'rb') as stream:
        reader = make_reader(stream)
        header = reader.get_header()
        summary = reader.get_summary()
    assert header.profile == 'ros2'
    schemas = {s.name: s for s in summary.schemas.values()}
    assert schemas['fgnp_msgs/msg/WorldState'].encoding == 'ros2msg'
    assert b'geometry_msgs/Pose2D robot' in schemas['fgnp_msgs/msg/WorldState'].data
    assert {c.message_encoding for c in summary.channels.values()} == {'cdr'}
    assert summary.statistics.message_count == 1


def stamp_ns(stamp):
    return stamp.sec * 10 ** 9 + stamp.nanosec


def test_controller_run_with_record_records_its_namespace(ros, processes, tmp_path):
    from ament_index_python.packages import get_package_share_directory
    node, executor = ros
    genome = os.path.join(get_package_share_directory('fgnp_controller'), 'examples',
                          'example_pursuit_avoid.json')
    bag = tmp_path / 'run_bag'
    # A one-step start-up episode: the controller picks it up as a late joiner and is done
    # with it before the episodes the test starts.
    sim = processes.start('ros2', 'run', 'fgnp_sim', 'sim', '--ros-args', '-r',
                          '__ns:=/rec3', '-p', 'mode:=lockstep', '-p', 'publish_clock:=false',
                          '-p', 'max_steps:=1')
    controller = processes.start('ros2', 'run', 'fgnp_controller', 'run', '--genome', genome,
                                 '--record', str(bag), '--ros-args', '-r', '__ns:=/rec3',
                                 '-p', 'auto_reset:=false')
    client = node.create_client(ResetEpisode, '/rec3/sim/reset')
    done, started = [], []
    # Transient local, as the controller asks: the start-up episode's last state comes too.
    node.create_subscription(WorldState, '/rec3/world_state',
                             lambda m: (done if m.episode else started).append(m)
                             if m.done else None, world_state_qos(late_join=True))

    def spin(timeout):
        executor.spin_once(timeout_sec=timeout)
    wait_for(client.service_is_ready, 'the simulator', spin)
    wait_for(lambda: node.count_subscribers('/rec3/controller/active_node') >= 1,
             'the recorder on active_node', spin)
    # The start-up episode's step 1 exists only once the controller answered its step 0.
    wait_for(lambda: started, 'the controller on the start-up episode', spin)
    future = client.call_async(ResetEpisode.Request(episode=1, seed=2, max_steps=90))
    wait_for(lambda: done, 'the episode', spin)
    # A second, short episode: its end comes after the first one's on every reader.
    client.call_async(ResetEpisode.Request(episode=2, seed=3, max_steps=5))
    wait_for(lambda: len(done) == 2, 'the second episode', spin)
    code, _, err = processes.stop(controller, signal.SIGINT)
    assert code == 0, err
    processes.stop(sim)
    assert future.done()
    states = read_with_rosbags(bag, '/rec3/world_state')
    # Every state from the first the controller acted on (the start-up episode's step 0),
    # each once, stamps strictly increasing across the resets.
    assert [(s.episode, s.step) for s in states] == \
        [(0, 0), (0, 1)] + [(1, k) for k in range(91)] + [(2, k) for k in range(6)]
    stamps = [stamp_ns(s.header.stamp) for s in states]
    assert all(a < b for a, b in zip(stamps, stamps[1:]))
    # One command per state that is not done, as the controller sent them.
    assert len(read_with_mcap(bag, '/rec3/cmd_vel')) == sum(not s.done for s in states)
    active = [a for a in read_with_rosbags(bag, '/rec3/controller/active_node')
              if a.episode == 1]
    assert len(active) == 90 and {a.node_type for a in active} >= {'fuzzy_rl'}


def test_run_record_beside_a_running_simulator_holds_every_state_it_answered(
        ros, processes, tmp_path):
    # The simulator runs (realtime, its own start-up episode) before the controller starts
    # recording: the bag has each state the controller answered, once, before its command.
    bag = tmp_path / 'late_bag'
    sim = processes.start('ros2', 'run', 'fgnp_sim', 'sim', '--ros-args', '-r',
                          '__ns:=/rec4', '-p', 'max_steps:=0')
    node, executor = ros
    states = []
    node.create_subscription(WorldState, '/rec4/world_state', states.append,
                             QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))

    def spin(timeout):
        executor.spin_once(timeout_sec=timeout)
    wait_for(lambda: len(states) > 30, 'the running simulator', spin)
    # No reset while it joins: on a loaded machine its first state can take longer than the
    # default idle_reset (2 s) to come, and it would start an episode of its own (seen once).
    controller = processes.start(
        'ros2', 'run', 'fgnp_controller', 'run', '--genome',
        os.path.join(REPO, 'results', 'paper', 'best.json'), '--record', str(bag),
        '--ros-args', '-r', '__ns:=/rec4', '-p', 'idle_reset:=60.0')
    wait_for(lambda: any(s.command.linear.x != 0.0 for s in states[-5:]),
             'the controller driving', spin, timeout=60)
    count = len(states)
    wait_for(lambda: len(states) > count + 120, 'two more seconds of steps', spin)
    code, _, err = processes.stop(controller, signal.SIGINT)
    assert code == 0, err
    processes.stop(sim)
    recorded = read_with_rosbags(bag, '/rec4/world_state')
    commands = read_with_mcap(bag, '/rec4/cmd_vel')
    keys = [(s.episode, s.step) for s in recorded]
    assert len(keys) == len(set(keys)) and len(keys) > 100
    assert keys == sorted(keys) and recorded[0].step > 0  # joined a running episode
    # A command per state, but those answered before the simulator's cmd_vel subscription
    # was matched (each replaced by the next, the one held for it).
    assert len(recorded) - 60 <= len(commands) <= len(recorded)
    with AnyReader([Path(bag)]) as reader:
        order = [c.topic for c, _, _ in reader.messages()
                 if c.topic in ('/rec4/world_state', '/rec4/cmd_vel')]
    assert order[0] == '/rec4/world_state'


@pytest.mark.parametrize('environment', ['env.sh', 'venv and install/setup.bash'])
def test_the_default_topics_are_recorded_in_both_usual_environments(ros, processes, tmp_path,
                                                                    environment):
    # The usual colcon habit, `source install/setup.bash` over the venv, leaves the venv (the
    # wheels' ROS prefix) off AMENT_PREFIX_PATH: the recorder must still find geometry_msgs.
    env = dict(os.environ)
    if environment != 'env.sh':
        venv = os.environ['VIRTUAL_ENV']
        for name in ('AMENT_PREFIX_PATH', 'CMAKE_PREFIX_PATH'):
            env[name] = ':'.join(p for p in env.get(name, '').split(':') if p and p != venv)
    node, executor = ros
    bag = tmp_path / 'bag'
    ns = f"/rec_env{'1' if environment == 'env.sh' else '2'}"
    recorder = start_recorder(processes, bag, ns, env=env)
    reliable = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
    commands = node.create_publisher(Twist, f'{ns}/cmd_vel', reliable)

    def spin(timeout):
        executor.spin_once(timeout_sec=timeout)
    wait_for(lambda: commands.get_subscription_count(), 'the recorder on cmd_vel', spin)
    for k in range(10):
        command = Twist()
        command.linear.x = float(k)
        commands.publish(command)
    assert commands.wait_for_all_acked()
    code, _, err = processes.stop(recorder, signal.SIGTERM)
    assert code == 0, err
    assert 'not recording' not in err
    assert [t.linear.x for t in read_with_rosbags(bag, f'{ns}/cmd_vel')] == \
        [float(k) for k in range(10)]


def test_a_killed_recording_is_recovered_losing_at_most_the_last_second(
        ros, processes, tmp_path):
    import subprocess
    import time
    node, executor = ros
    bag = tmp_path / 'killed_bag'
    recorder = start_recorder(processes, bag, '/rec_kill', 'cmd_vel')
    commands = node.create_publisher(Twist, '/rec_kill/cmd_vel', QoSProfile(
        depth=1000, reliability=ReliabilityPolicy.RELIABLE))

    def spin(timeout):
        executor.spin_once(timeout_sec=timeout)
    wait_for(lambda: commands.get_subscription_count(), 'the recorder on cmd_vel', spin)
    sent = []  # (monotonic time, value)
    command = Twist()
    while len(sent) < 400:  # 4 s at 100 Hz, then the kill in the middle of the stream
        command.linear.x = float(len(sent))
        commands.publish(command)
        sent.append((time.monotonic(), command.linear.x))
        spin(0.01)
    recorder.send_signal(signal.SIGKILL)
    killed_at = time.monotonic()
    recorder.wait()
    assert not (bag / 'metadata.yaml').exists()  # what a killed recorder leaves
    result = subprocess.run(['ros2', 'run', 'fgnp_sim', 'recover', str(bag)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert 'recovered' in result.stdout
    by_rosbags = [t.linear.x for t in read_with_rosbags(bag, '/rec_kill/cmd_vel')]
    by_mcap = [t.linear.x for t in read_with_mcap(bag, '/rec_kill/cmd_vel')]
    assert by_rosbags == by_mcap == [float(k) for k in range(len(by_rosbags))]
    older = [value for at, value in sent if at < killed_at - 1.0]
    assert len(by_rosbags) >= len(older)  # only the last second may be lost
    again = subprocess.run(['ros2', 'run', 'fgnp_sim', 'recover', str(bag)],
                           capture_output=True, text=True, timeout=120)
    assert again.returncode == 2 and 'nothing to do' in again.stderr


@pytest.mark.parametrize('type_name, words', [
    ('antigravity/msg/Fly', 'not an interface package'), ('os/msg/Path', 'not an interface'),
    ('geometry_msgs/msg/NoSuch', 'no message NoSuch'), ('geometry_msgs/Twist', 'not a message'),
])
def test_nothing_the_graph_names_is_imported_unless_it_is_an_interface(type_name, words):
    import sys
    from fgnp_sim.recorder import message_class
    before = set(sys.modules)
    with pytest.raises(ValueError, match=words):
        message_class(type_name)
    assert 'antigravity' not in set(sys.modules) - before
    assert message_class('geometry_msgs/msg/Twist') is Twist


def test_a_bag_of_in_process_episodes_starts_its_clock_as_the_simulator_does(tmp_path):
    # evolve --record-best and the showcase bag: /clock never says 0.0 (the live simulator
    # publishes from step 1 on) and only goes forward, across episodes too.
    from fgnp_evolver.baselines import fuzzy_rl_only_genome
    from fgnp_evolver.evaluation import EvaluationSettings, Episode
    from fgnp_evolver.recording import record_episodes
    episodes = [Episode(3, 4, 20), Episode(5, 6, 20)]
    record_episodes(tmp_path / 'bag', fuzzy_rl_only_genome(), episodes, EvaluationSettings())
    for reader in (read_with_rosbags, read_with_mcap):
        messages = reader(tmp_path / 'bag', '/clock')
        clocks = [c.clock.sec * 10**9 + c.clock.nanosec for c in messages]
        assert len(clocks) == 2 * 21 - 1 and clocks[0] > 0
        assert all(b > a for a, b in zip(clocks, clocks[1:]))
