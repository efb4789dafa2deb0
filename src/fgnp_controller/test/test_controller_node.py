"""The controller node over real DDS, driving the lockstep simulator."""

import json
import math
import os
import time

from fgnp_controller import genome as genomes
from fgnp_controller.controller_node import ControllerNode
from fgnp_msgs.msg import ActiveNode, WorldState
from fgnp_msgs.srv import LoadGenome, ResetEpisode
from fgnp_sim.ros_qos import world_state_qos
from fgnp_sim.sim_node import SimNode
from geometry_msgs.msg import Twist
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter

EXAMPLE = os.path.join(os.path.dirname(__file__), '..', 'examples',
                       'example_pursuit_avoid.json')
TIMEOUT = 30.0  # s; a failing condition gives up after this (never a measured time)


@pytest.fixture(scope='module')
def ros():
    rclpy.init()
    yield
    rclpy.try_shutdown()


class Rig:
    """A lockstep sim, a controller and an observer node in one namespace."""

    def __init__(self, namespace, controller_parameters):
        self.executor = SingleThreadedExecutor()
        # The start-up episode lasts one step, so that a controller that picks it up (a late
        # joiner of world_state gets the pending state) is done before the tests'.
        self.sim = SimNode(namespace=namespace,
                           parameter_overrides=[Parameter('mode', value='lockstep'),
                                                Parameter('max_steps', value=1)])
        self.controller = ControllerNode(namespace=namespace, parameter_overrides=[
            Parameter(k, value=v) for k, v in controller_parameters.items()])
        self.node = rclpy.create_node('observer', namespace=namespace)
        for node in (self.sim, self.controller, self.node):
            self.executor.add_node(node)
        self.states, self.commands, self.active = [], [], []
        # Transient local: a late observer still gets the start-up episode's last state.
        self.node.create_subscription(WorldState, 'world_state', self.states.append,
                                      world_state_qos(late_join=True))
        self.node.create_subscription(Twist, 'cmd_vel', self.commands.append, 1000)
        self.node.create_subscription(ActiveNode, 'controller/active_node', self.active.append,
                                      1000)
        self.reset_client = self.node.create_client(ResetEpisode, 'sim/reset')
        self.load_client = self.node.create_client(LoadGenome, 'controller/load_genome')

    def wait(self, condition, what):
        deadline = time.monotonic() + TIMEOUT
        while not condition():
            assert time.monotonic() < deadline, f'timed out waiting for {what}'
            self.executor.spin_once(timeout_sec=0.05)

    def call(self, client, request):
        self.wait(client.service_is_ready, client.srv_name)
        future = client.call_async(request)
        self.wait(future.done, client.srv_name)
        return future.result()

    def episode(self, episode, seed, steps):
        self.wait(lambda: self.node.count_subscribers('cmd_vel') >= 2, 'the subscribers')
        self.wait(lambda: any(s.episode == 0 and s.done for s in self.states),
                  'the end of the start-up episode')
        for _ in range(10):  # its one command has arrived
            self.executor.spin_once(timeout_sec=0.01)
        start = len(self.commands)
        reply = self.call(self.reset_client, ResetEpisode.Request(
            episode=episode, seed=seed, max_steps=steps))
        assert reply.success
        self.wait(lambda: any(s.episode == episode and s.done for s in self.states),
                  'the end of the episode')
        self.wait(lambda: len(self.commands) >= start + steps, 'the commands')
        for _ in range(20):
            self.executor.spin_once(timeout_sec=0.01)
        return [s for s in self.states if s.episode == episode], self.commands[start:]

    def close(self):
        for node in (self.sim, self.controller, self.node):
            self.executor.remove_node(node)
            node.destroy_node()
        self.executor.shutdown()


@pytest.fixture
def rig(ros):
    rig = Rig('/t_ctl', {'genome': EXAMPLE, 'learn': False, 'auto_reset': False})
    yield rig
    rig.close()


def distance(state):
    return math.hypot(state.ball.x - state.robot.x, state.ball.y - state.robot.y)


def test_one_command_per_state_for_200_steps_and_the_robot_closes_in(rig):
    states, commands = rig.episode(1, seed=3, steps=200)
    assert [s.step for s in states] == list(range(201))
    assert len(commands) == 200  # one for each state that is not done
    assert states[-1].done
    last_half = [distance(s) for s in states[100:]]
    assert sum(last_half) / len(last_half) < 0.5 * distance(states[0])
    types = {a.node_type for a in rig.active if a.episode == 1}
    assert types <= {'speed', 'fuzzy_rl', 'avoid_north', 'avoid_east', 'avoid_south',
                     'avoid_west'}
    assert 'fuzzy_rl' in types


def test_load_genome_swaps_between_episodes_and_refuses_bad_ones(rig):
    bad = rig.call(rig.load_client, LoadGenome.Request(genome_json='{"nodes": []}'))
    assert not bad.success and '$' in bad.message
    nan = rig.call(rig.load_client, LoadGenome.Request(genome_json='{"x": NaN}'))
    assert not nan.success and 'NaN' in nan.message
    states, commands = rig.episode(2, seed=4, steps=20)
    assert len(commands) == 20  # the old genome still drives

    document = genomes.empty_genome()
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 5},
                         {'id': 5, 'type': 'turn_left', 'time': 2, 'next': 5}]
    good = rig.call(rig.load_client, LoadGenome.Request(
        genome_json=json.dumps(document), seed=9, learn=False, epsilon=0.0))
    assert good.success, good.message
    states, commands = rig.episode(3, seed=4, steps=20)
    assert [c.angular.z for c in commands] == [pytest.approx(math.pi / 4 * 10.0)] * 20
    assert {a.node_id for a in rig.active if a.episode == 3} == {5}


def test_the_same_seeds_give_the_same_episode_as_in_process(rig):
    from fgnp_controller.episode import run_episode
    from fgnp_controller.interpreter import Program
    from fgnp_sim.world import World
    document = genomes.load(EXAMPLE)
    reply = rig.call(rig.load_client, LoadGenome.Request(
        genome_json=json.dumps(document), seed=77, learn=False, epsilon=0.0))
    assert reply.success
    states, _ = rig.episode(4, seed=21, steps=100)
    local = run_episode(World(), Program(document), 21, 77, 100)
    assert [(s.robot.x, s.robot.y, s.ball.x) for s in states] == \
        [(s.robot_x, s.robot_y, s.ball_x) for s in local]


def test_a_genome_bound_to_an_episode_ignores_the_others(rig):
    from fgnp_controller.episode import run_episode
    from fgnp_controller.interpreter import Program
    from fgnp_sim.world import World
    document = genomes.load(EXAMPLE)
    rig.wait(lambda: any(s.episode == 0 and s.done for s in rig.states), 'start-up episode')
    reply = rig.call(rig.load_client, LoadGenome.Request(
        genome_json=json.dumps(document), seed=78, learn=False, epsilon=0.0,
        bind_episode=True, episode=6))
    assert reply.success
    # Another episode starts first: the controller leaves it alone (no command, no step).
    before = len(rig.commands)
    assert rig.call(rig.reset_client, ResetEpisode.Request(episode=5, seed=1,
                                                           max_steps=10)).success
    for _ in range(40):
        rig.executor.spin_once(timeout_sec=0.01)
    assert len(rig.commands) == before
    assert [s.step for s in rig.states if s.episode == 5] == [0]
    # Its own episode takes the seed: the same states as in process.
    states, _ = rig.episode(6, seed=22, steps=50)
    local = run_episode(World(), Program(document), 22, 78, 50)
    assert [(s.robot.x, s.robot.y, s.ball.x) for s in states] == \
        [(s.robot_x, s.robot_y, s.ball_x) for s in local]


def test_keep_learned_goes_on_learning_as_one_program_does_in_process(rig):
    from fgnp_controller.episode import run_episode
    from fgnp_controller.interpreter import Program
    from fgnp_sim.world import World
    document = genomes.load(EXAMPLE)
    text = json.dumps(document)
    # The start-up genome came from a file, not ~/load_genome: there is nothing to keep.
    refused = rig.call(rig.load_client, LoadGenome.Request(
        genome_json=text, seed=5, learn=True, epsilon=0.2, keep_learned=True))
    assert not refused.success and 'keep_learned' in refused.message
    # Bound to their episodes: the start-up episode takes no seed. A genome bound to episode 7
    # leaves episode 0 alone, so episode 0 must be over first: if the controller had not yet
    # answered its one state (under load), it never would.
    rig.wait(lambda: any(s.episode == 0 and s.done for s in rig.states),
             'the end of the start-up episode')
    assert rig.call(rig.load_client, LoadGenome.Request(
        genome_json=text, seed=5, learn=True, epsilon=0.2, bind_episode=True,
        episode=7)).success
    rig.episode(7, seed=31, steps=80)
    other = rig.call(rig.load_client, LoadGenome.Request(
        genome_json=text, seed=6, learn=True, epsilon=0.3, keep_learned=True))
    assert not other.success and 'not the loaded one' in other.message
    kept = rig.call(rig.load_client, LoadGenome.Request(
        genome_json=text, seed=6, learn=True, epsilon=0.2, keep_learned=True,
        bind_episode=True, episode=8))
    assert kept.success and 'kept' in kept.message
    states, _ = rig.episode(8, seed=32, steps=80)
    program = Program(document, learn=True, epsilon=0.2)
    run_episode(World(), program, 31, 5, 80)
    learned = run_episode(World(), program, 32, 6, 80)
    fresh = run_episode(World(), Program(document, learn=True, epsilon=0.2), 32, 6, 80)
    poses = [(s.robot.x, s.robot.y, s.ball.x) for s in states]
    assert poses == [(s.robot_x, s.robot_y, s.ball_x) for s in learned]
    assert poses != [(s.robot_x, s.robot_y, s.ball_x) for s in fresh]  # learning carried


def test_a_kept_program_learns_once_from_the_last_state_whichever_comes_first(ros):
    from fgnp_controller.episode import run_episode
    from fgnp_controller.interpreter import Program
    from fgnp_sim.observation import observe
    from fgnp_sim.ros_world_state import fill_world_state
    from fgnp_sim.world import World
    document = genomes.load(EXAMPLE)
    world = World()
    states = run_episode(world, Program(document), 31, 5, 40)
    messages = [fill_world_state(WorldState(), state, 0) for state in states]
    for message in messages:
        message.episode = 7
    assert messages[-1].done
    reference = Program(document, learn=True, epsilon=0.2)  # in process: 40 steps, the end
    reference.reset(5)
    for state in states[:-1]:
        reference.step(observe(state.robot_x, state.robot_y, state.robot_theta, state.ball_x,
                               state.ball_y, world.half_length, world.half_width))
    last = states[-1]
    reference.finish(observe(last.robot_x, last.robot_y, last.robot_theta, last.ball_x,
                             last.ball_y, world.half_length, world.half_width))
    text = json.dumps(document)

    def learned(done_first, last_state):
        node = ControllerNode(namespace='/t_keep')
        try:
            assert node._on_load_genome(LoadGenome.Request(
                genome_json=text, seed=5, learn=True, epsilon=0.2, bind_episode=True,
                episode=7), LoadGenome.Response()).success
            for message in messages[:-1] + messages[-1:] * done_first:
                node._on_state(message)
            request = LoadGenome.Request(genome_json=text, seed=6, learn=True, epsilon=0.2,
                                         bind_episode=True, episode=8, keep_learned=True)
            if last_state:
                request.last_state = messages[-1]
            assert node._on_load_genome(request, LoadGenome.Response()).success
            node._on_state(messages[-1])  # the last state, late: it teaches nothing more
            return {kind: model.q.copy() for kind, model in node.program.models.items()}
        finally:
            node.destroy_node()

    expected = {kind: model.q for kind, model in reference.models.items()}
    for done_first in (True, False):
        got = learned(done_first, last_state=True)
        assert all(np.array_equal(got[kind], expected[kind]) for kind in expected)
    # Without the request's copy, a last state that comes after the load is never learnt.
    missed = learned(False, last_state=False)
    assert not all(np.array_equal(missed[kind], expected[kind]) for kind in expected)


def test_start_up_parameters_are_read_only_and_the_others_act(rig):
    from rclpy.parameter_client import AsyncParameterClient
    client = AsyncParameterClient(rig.node, '/t_ctl/controller')
    rig.wait(client.services_are_ready, 'parameter services')
    for name, value in (('genome', '/tmp/other.json'), ('learn', True), ('record', 'bag'),
                        ('epsilon', 0.5), ('auto_reset', True)):
        future = client.set_parameters([Parameter(name, value=value)])
        rig.wait(future.done, 'set_parameters')
        result = future.result().results[0]
        assert not result.successful and 'read-only' in result.reason and name in result.reason
    future = client.set_parameters([Parameter('epsilon', value=2.0)])
    rig.wait(future.done, 'set_parameters')
    assert not future.result().results[0].successful
    # The field size acts at once: the wall observations use it.
    future = client.set_parameters([Parameter('field_length', value=3.0)])
    rig.wait(future.done, 'set_parameters')
    assert future.result().results[0].successful
    assert rig.controller.half_length == 1.5
