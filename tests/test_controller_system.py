"""`ros2 run fgnp_controller run` and `train_pursuit` as a user runs them."""

import json
import os
import signal
import subprocess
import time

from conftest import REPO, wait_for
from fgnp_msgs.msg import WorldState
from fgnp_msgs.srv import ResetEpisode
from fgnp_sim.ros_qos import world_state_qos
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy


def example_genome():
    from ament_index_python.packages import get_package_share_directory
    return os.path.join(get_package_share_directory('fgnp_controller'), 'examples',
                        'example_pursuit_avoid.json')


@pytest.mark.parametrize('content, words', [
    (None, 'cannot read'),
    ('{"format": "fgnp-genome", "version": 1, "nodes": [', 'not valid JSON'),
    ('{"format": "fgnp-genome", "version": 1, "nodes": NaN}', 'NaN'),
    ('[]', 'object'),
])
def test_a_bad_genome_file_exits_2_with_one_line(tmp_path, content, words):
    path = tmp_path / 'bad.json'
    if content is not None:
        path.write_text(content)
    result = subprocess.run(['ros2', 'run', 'fgnp_controller', 'run', '--genome', str(path),
                             '--ros-args', '-r', '__ns:=/sys_bad_genome'],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0], result.stderr
    assert 'Traceback' not in result.stderr


def test_controller_and_sim_processes_run_an_episode(processes):
    ns = '/sys_pair'
    # A one-step start-up episode: the controller picks it up (a late joiner of world_state
    # gets the pending state) and is done with it before the test's own.
    sim = processes.start('ros2', 'run', 'fgnp_sim', 'sim', '--ros-args', '-r',
                          f'__ns:={ns}', '-p', 'mode:=lockstep', '-p', 'max_steps:=1')
    controller = processes.start('ros2', 'run', 'fgnp_controller', 'run', '--genome',
                                 example_genome(), '--no-learn', '--seed', '3', '--ros-args',
                                 '-r', f'__ns:={ns}', '-p', 'auto_reset:=false')
    rclpy.init()
    node = rclpy.create_node('system_observer', namespace=ns)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    try:
        states = []
        # Transient local, as the controller asks: the last state comes when it matches.
        node.create_subscription(WorldState, 'world_state', states.append,
                                 world_state_qos(late_join=True))
        client = node.create_client(ResetEpisode, 'sim/reset')

        def spin(timeout):
            executor.spin_once(timeout_sec=timeout)
        wait_for(client.service_is_ready, 'sim/reset', spin)
        wait_for(lambda: node.count_subscribers('world_state') >= 2, 'the controller', spin)
        # A state has come: this subscription is matched, so it sees the whole episode below.
        wait_for(lambda: states, 'the first state', spin)
        future = client.call_async(ResetEpisode.Request(episode=1, seed=5, max_steps=120))
        wait_for(future.done, 'the reset', spin)
        wait_for(lambda: any(s.done and s.episode == 1 for s in states),
                 'the end of the episode', spin)
        # Every step once: nothing is repeated on the topic.
        assert [s.step for s in states if s.episode == 1] == list(range(121))
    finally:
        executor.remove_node(node)
        node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown()
    for child in (controller, sim):
        code, _, err = processes.stop(child, signal.SIGINT)
        assert code == 0, err
        assert 'Traceback' not in err


def test_train_pursuit_writes_a_model_that_a_genome_can_embed(tmp_path):
    out = tmp_path / 'model.json'
    result = subprocess.run(['ros2', 'run', 'fgnp_controller', 'train_pursuit', '-o', str(out),
                             '--episodes', '3', '--steps', '30', '--seed', '7'],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    model = json.loads(out.read_text())
    assert model['format'] == 'fgnp-fuzzy-rl'
    assert model['training']['seed'] == 7 and model['training']['episodes'] == 3
    from fgnp_controller import genome as genomes
    document = genomes.load(example_genome())
    document['fuzzy_rl']['model'] = model
    genomes.validate(document)


def test_train_pursuit_refuses_bad_arguments(tmp_path):
    result = subprocess.run(['ros2', 'run', 'fgnp_controller', 'train_pursuit', '-o',
                             str(tmp_path / 'm.json'), '--episodes', '0'],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert 'episodes' in result.stderr and 'Traceback' not in result.stderr


@pytest.mark.parametrize('first, mode, sim_time', [
    ('sim', 'lockstep', False), ('controller', 'lockstep', False),
    ('sim', 'lockstep', True), ('controller', 'realtime', True)])
def test_the_readme_commands_play_episodes_in_either_start_order(
        processes, first, mode, sim_time):
    # The README's two commands, as typed (here in a namespace of their own): a simulator
    # and `run --genome`, neither told to reset, play one episode and the next; also with
    # use_sim_time on every node, as launch files often set it.
    ns = f'/sys_readme_{first}_{mode}_{int(sim_time)}'
    extra = ('-p', 'use_sim_time:=true') if sim_time else ()
    commands = {
        'sim': ('ros2', 'run', 'fgnp_sim', 'sim', '--ros-args', '-p', f'mode:={mode}',
                '-r', f'__ns:={ns}', *extra),
        'controller': ('ros2', 'run', 'fgnp_controller', 'run', '--genome',
                       os.path.join(REPO, 'results', 'paper', 'best.json'), '--ros-args',
                       '-r', f'__ns:={ns}', *extra),
    }
    second = 'controller' if first == 'sim' else 'sim'
    rclpy.init()
    node = rclpy.create_node('readme_observer', namespace=ns)
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    states = []
    node.create_subscription(WorldState, 'world_state', states.append,
                             QoSProfile(depth=2048, reliability=ReliabilityPolicy.RELIABLE))

    def spin(timeout):
        executor.spin_once(timeout_sec=timeout)
    try:
        children = {first: processes.start(*commands[first])}
        if first == 'sim':
            wait_for(lambda: node.count_publishers('world_state') >= 1, 'the simulator', spin)
        else:
            wait_for(lambda: node.count_subscribers('world_state') >= 2, 'the controller',
                     spin)
        deadline = time.monotonic() + 2.0  # the first one is well up before the second
        while time.monotonic() < deadline:
            spin(0.05)
        children[second] = processes.start(*commands[second])
        wait_for(lambda: any(s.done for s in states), 'a whole episode', spin, timeout=90)
        last = next(s for s in states if s.done)
        assert last.step == 1000
        if mode == 'lockstep':  # only commands advance it: step 1000 means 1000 answers
            assert sum(1 for s in states if s.episode == last.episode) >= 2
        else:  # realtime: the controller's commands were applied (not the watchdog's stop)
            assert any(s.command.linear.x > 0 for s in states if s.episode == last.episode)
        wait_for(lambda: any(s.episode != last.episode and s.step >= 10 for s in states),
                 'the next episode', spin, timeout=90)
    finally:
        executor.remove_node(node)
        node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown()
    for child in children.values():
        code, _, err = processes.stop(child, signal.SIGINT)
        assert code == 0, err
        assert 'Traceback' not in err
