"""
Bad input, fuzzed with hypothesis: each gets a clear error, nothing crashes, nothing corrupts.

Targets: genome documents (text and through ~/load_genome over DDS), cmd_vel values, reset
poses (core and over DDS), run-time parameter changes of the simulator followed by resets and
of the controller followed by an episode (over DDS), evolve configs, evolve command lines;
test_fuzz_inputs.py has the file and number classes. `make test` runs a sample; `make fuzz`
runs 10,000 or more cases per target (see fuzz_profiles.py).
"""

import copy
import json
import math
import os
import time

from fgnp_controller import genome as genomes
from fgnp_controller.controller_node import ControllerNode, SETTINGS as CONTROLLER_SETTINGS
from fgnp_evolver.config import ConfigError, load_config, merge, validate
from fgnp_msgs.msg import WorldState
from fgnp_msgs.srv import LoadGenome, ResetEpisode
from fgnp_sim.parameters import NODE_SETTINGS, WORLD_SETTINGS
from fgnp_sim.ros_qos import world_state_qos
from fgnp_sim.sim_node import SimNode
from fgnp_sim.world import Pose, ResetError, World
import fuzz_profiles  # noqa: F401 (loads the hypothesis profile)
from geometry_msgs.msg import Pose2D, Twist
from hypothesis import given, strategies as st
import pytest
from rcl_interfaces.srv import SetParameters
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter

JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=20),
    lambda children: st.lists(children, max_size=6) |
    st.dictionaries(st.text(max_size=10), children, max_size=6), max_leaves=30)
NUMBERS = st.floats(allow_nan=True, allow_infinity=True) | st.sampled_from(
    [1e308, -1e308, 1e-320, 0.0, -0.0, 2.0, 20.0, 2.0000001, -20.0000001])


def example():
    from ament_index_python.packages import get_package_share_directory
    return genomes.load(os.path.join(get_package_share_directory('fgnp_controller'),
                                     'examples', 'example_pursuit_avoid.json'))


EXAMPLE = example()


def paths(value, prefix=()):
    yield prefix
    if isinstance(value, dict):
        for key, item in value.items():
            yield from paths(item, prefix + (key,))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from paths(item, prefix + (index,))


EXAMPLE_PATHS = list(paths(EXAMPLE))[1:]


@st.composite
def mutated_genomes(draw):
    document = copy.deepcopy(EXAMPLE)
    for _ in range(draw(st.integers(1, 3))):
        where = draw(st.sampled_from(EXAMPLE_PATHS))
        parent = document
        try:
            for key in where[:-1]:
                parent = parent[key]
            parent[where[-1]] = draw(JSON)
        except (KeyError, IndexError, TypeError):
            pass  # an earlier mutation removed this path
    return document


def check_genome_text(text):
    try:
        genomes.loads(text)
    except genomes.GenomeError as error:
        assert str(error).startswith('$'), str(error)  # the JSON path comes first


@given(JSON)
def test_random_json_genomes_get_a_clear_error(document):
    check_genome_text(json.dumps(document))


@given(mutated_genomes())
def test_mutated_genomes_are_valid_or_get_a_clear_error(document):
    check_genome_text(json.dumps(document, allow_nan=True))


@given(st.lists(st.sampled_from(['[', '{"a":']), min_size=1, max_size=3000))
def test_deep_nesting_gets_a_clear_error(openers):
    closers = ''.join(']' if opener == '[' else '}' for opener in reversed(openers))
    check_genome_text(''.join(openers) + '1' + closers)


DEFECTS = {
    'none': lambda nodes: None,
    'dangling connection': lambda nodes: nodes[-1].update(next=-1 + 10 ** 9),
    'duplicate id': lambda nodes: nodes[-1].update(id=nodes[0]['id']),
    'zero time': lambda nodes: nodes[-1].update(time=0),
}


@given(st.integers(0, 12000), st.sampled_from(sorted(DEFECTS)))
def test_huge_genomes_get_a_clear_error_or_load(extra, defect):
    document = copy.deepcopy(EXAMPLE)
    document['nodes'] += [{'id': 100 + k, 'type': 'speed', 'time': 1, 'next': 1}
                          for k in range(extra)]
    DEFECTS[defect](document['nodes'])
    check_genome_text(json.dumps(document))


@given(NUMBERS, NUMBERS)
def test_any_command_keeps_the_world_finite(linear, angular):
    world = World()
    world.reset(seed=1)
    for _ in range(3):
        state, _ = world.step(linear, angular)
    assert all(math.isfinite(v) for v in state[2:15])
    assert abs(state.command_linear) <= world.config.max_linear_speed


@given(NUMBERS, NUMBERS, NUMBERS, NUMBERS, NUMBERS)
def test_any_reset_pose_is_refused_or_used_and_never_corrupts(rx, ry, rt, bx, by):
    world = World()
    world.reset(seed=2)
    before = world.last_state
    try:
        state = world.reset(robot=Pose(rx, ry, rt), ball=Pose(bx, by))
    except ResetError:
        assert world.last_state == before
        state = world.step(0.5, 0.0)[0]
    assert all(math.isfinite(v) for v in state[2:15])


CONFIG_KEYS = st.sampled_from(['seed', 'generations', 'population', 'episodes', 'steps',
                               'mutation_probability', 'crossover_probability', 'backend',
                               'workers', 'selection', 'fitness', 'genome', 'hill_climbing',
                               'test', 'ros', 'cluster', 'unknown'])


@given(st.dictionaries(CONFIG_KEYS, JSON, max_size=4))
def test_bad_configs_get_a_clear_error(overrides):
    base = load_config()
    try:
        validate(merge(base, overrides))
    except ConfigError as error:
        assert str(error).startswith('config:'), str(error)


ARGUMENTS = st.lists(st.sampled_from(
    ['--generations', '--population', '--episodes', '--steps', '--seed', '--backend',
     '--workers', '--spawn-workers', '--force', '--resume', '--config', '-1', '0', '2',
     'x', 'ros', 'local', 'gpu', '1e9', '--', '--nope', '99999999999999999999']), max_size=6)


@given(ARGUMENTS)
def test_malformed_command_lines_are_refused_cleanly(tmp_path_factory, argv):
    from fgnp_evolver.commands import evolve
    from fgnp_evolver.run_directory import RunDirectoryError
    out = tmp_path_factory.mktemp('cli')
    try:
        args = evolve.parser().parse_args(argv + ['--out', str(out / 'run'), '--no-ros'])
    except SystemExit as stop:
        assert stop.code == 2
        return
    try:
        evolve.resolve(args)
    except (ConfigError, RunDirectoryError, genomes.GenomeError):
        pass


# -- through DDS ----------------------------------------------------------------------------

class Rig:
    def __init__(self):
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.sim = SimNode(namespace='/fuzz', context=self.context,
                           parameter_overrides=[Parameter('mode', value='lockstep')])
        self.controller = ControllerNode(namespace='/fuzz', context=self.context,
                                         parameter_overrides=[Parameter('learn', value=False)])
        self.node = rclpy.create_node('fuzzer', namespace='/fuzz', context=self.context)
        for node in (self.sim, self.controller, self.node):
            self.executor.add_node(node)
        self.states = []
        self.node.create_subscription(WorldState, 'world_state', self.states.append,
                                      world_state_qos())
        self.cmd = self.node.create_publisher(Twist, 'cmd_vel', 100)
        self.load = self.node.create_client(LoadGenome, 'controller/load_genome')
        self.reset = self.node.create_client(ResetEpisode, 'sim/reset')
        self.parameters = self.node.create_client(SetParameters, 'sim/set_parameters')
        self.controller_parameters = self.node.create_client(SetParameters,
                                                             'controller/set_parameters')

    def call(self, client, request):
        deadline = time.monotonic() + 30
        while not client.service_is_ready():
            assert time.monotonic() < deadline
            self.executor.spin_once(timeout_sec=0.05)
        future = client.call_async(request)
        while not future.done():
            assert time.monotonic() < deadline, 'the node stopped serving'
            self.executor.spin_once(timeout_sec=0.05)
        return future.result()

    def close(self):
        for node in (self.sim, self.controller, self.node):
            self.executor.remove_node(node)
            node.destroy_node()
        self.executor.shutdown()
        rclpy.try_shutdown(context=self.context)


@pytest.fixture(scope='module')
def rig():
    rig = Rig()
    yield rig
    # After all the bad input both nodes still serve: a good genome drives an episode.
    assert rig.call(rig.load, LoadGenome.Request(genome_json=json.dumps(EXAMPLE))).success
    assert rig.call(rig.reset, ResetEpisode.Request(episode=77, seed=1, max_steps=20)).success
    deadline = time.monotonic() + 30
    while not any(s.episode == 77 and s.done for s in rig.states):
        assert time.monotonic() < deadline, 'the pair no longer plays an episode'
        rig.executor.spin_once(timeout_sec=0.05)
    rig.close()


@given(JSON | mutated_genomes() | st.text(max_size=200))
def test_load_genome_service_answers_every_document(rig, document):
    text = document if isinstance(document, str) else json.dumps(document, allow_nan=True)
    reply = rig.call(rig.load, LoadGenome.Request(genome_json=text, seed=1))
    assert reply.success or reply.message.startswith('$')


@given(NUMBERS, NUMBERS, NUMBERS, NUMBERS, NUMBERS, st.booleans())
def test_reset_service_answers_every_pose(rig, rx, ry, rt, bx, by, use_poses):
    reply = rig.call(rig.reset, ResetEpisode.Request(
        episode=1, seed=3, max_steps=5, use_poses=use_poses,
        robot=Pose2D(x=rx, y=ry, theta=rt), ball=Pose2D(x=bx, y=by)))
    assert reply.success or reply.message
    state = reply.state
    if reply.success:
        assert all(math.isfinite(v) for v in (state.robot.x, state.robot.y, state.ball.x))


@given(NUMBERS, NUMBERS)
def test_cmd_vel_with_any_values_keeps_the_simulator_finite(rig, linear, angular):
    assert rig.call(rig.reset, ResetEpisode.Request(episode=2, seed=4, max_steps=0)).success
    msg = Twist()
    msg.linear.x, msg.angular.z = linear, angular
    start = len(rig.states)
    rig.cmd.publish(msg)
    deadline = time.monotonic() + 30
    while not any(s.episode == 2 and s.step >= 1 for s in rig.states[start:]):
        assert time.monotonic() < deadline, 'no state after the command'
        rig.executor.spin_once(timeout_sec=0.02)
    for state in rig.states[start:]:
        values = (state.robot.x, state.robot.y, state.command.linear.x,
                  state.command.angular.z)
        assert all(math.isfinite(v) for v in values)


SETTINGS = WORLD_SETTINGS + NODE_SETTINGS


@st.composite
def parameter_changes(draw, settings=SETTINGS, texts=('.',)):
    # In range (the dangerous ones: a valid world in which no reset can succeed), at the
    # ends, out of range, of another type.
    changes = []
    for setting in draw(st.lists(st.sampled_from(settings), min_size=1, max_size=3,
                                 unique_by=lambda s: s.name)):
        if setting.choices:
            value = draw(st.sampled_from(setting.choices) | st.text(max_size=8))
        elif isinstance(setting.default, str):
            # Paths: the candidates, or any name inside the first (a directory) so that
            # nothing is written outside it.
            value = draw(st.sampled_from(texts) | NUMBERS | st.text(max_size=8).map(
                lambda name: os.path.join(texts[0], name.replace('/', '_'))))
        elif isinstance(setting.default, bool):
            value = draw(st.booleans() | st.integers(-2, 2))
        elif setting.integer:
            value = draw(st.integers(int(setting.low), min(int(setting.high), 200)) |
                         st.integers(-2 ** 63, 2 ** 63 - 1))
        else:
            value = draw(st.floats(setting.low, setting.high) |
                         st.sampled_from([setting.low, setting.high]) | NUMBERS |
                         st.text(max_size=4))
        changes.append(Parameter(setting.name, value=value))
    return changes


@given(parameter_changes(), st.integers(0, 2 ** 32), st.booleans())
def test_parameter_changes_then_resets_leave_the_simulator_serving(rig, changes, seed, again):
    before = rig.call(rig.reset, ResetEpisode.Request(episode=3, seed=5, max_steps=0))
    assert before.success
    saved = [rig.sim.get_parameter(s.name) for s in SETTINGS if not s.read_only]
    try:
        # Over the parameter service, as `ros2 param set` sends them.
        rig.call(rig.parameters, SetParameters.Request(
            parameters=[change.to_parameter_msg() for change in changes]))
        reply = rig.call(rig.reset, ResetEpisode.Request(episode=4, seed=seed, max_steps=0))
        assert reply.success or reply.message
        if again:
            reply = rig.call(rig.reset, ResetEpisode.Request(episode=4, seed=seed + 1))
            assert reply.success or reply.message
        # A command steps whichever episode is current: the new one, or the one before it when
        # every reset was refused (a refused reset leaves the node as it was).
        start = len(rig.states)
        msg = Twist()
        msg.linear.x, msg.angular.z = 0.5, 1.0
        rig.cmd.publish(msg)
        deadline = time.monotonic() + 30
        while not any(s.episode in (3, 4) and s.step >= 1 for s in rig.states[start:]):
            assert time.monotonic() < deadline, 'no state after the command'
            rig.executor.spin_once(timeout_sec=0.02)
        assert all(math.isfinite(v) for s in rig.states[start:]
                   for v in (s.robot.x, s.robot.y, s.ball.x, s.ball.y))
    finally:
        # Restored even when the case fails, so that one failure does not leak into the
        # cases after it (hypothesis counted 358 'failures' after the first one).
        restored = rig.sim.set_parameters(saved)
    assert all(result.successful for result in restored)


@given(st.data())
def test_controller_parameter_changes_leave_it_serving(rig, tmp_path_factory, data):
    # Any change, in range or not, then a learning genome plays an episode to its end (the
    # learned model is saved wherever save_model points, or the node says why it cannot).
    directory = tmp_path_factory.mktemp('model')
    texts = (str(directory), str(directory / 'model.json'), '/proc/none/model.json',
             str(directory / ('x' * 300)), str(directory / 'a\x00b'), '')
    changes = data.draw(parameter_changes(CONTROLLER_SETTINGS, texts))
    saved = [rig.controller.get_parameter(s.name) for s in CONTROLLER_SETTINGS
             if not s.read_only]
    try:
        rig.call(rig.controller_parameters, SetParameters.Request(
            parameters=[change.to_parameter_msg() for change in changes]))
        assert rig.call(rig.load, LoadGenome.Request(
            genome_json=json.dumps(EXAMPLE), seed=1, learn=True, epsilon=0.05)).success
        start = len(rig.states)
        assert rig.call(rig.reset, ResetEpisode.Request(episode=6, seed=7, max_steps=5)).success
        deadline = time.monotonic() + 30
        while not any(s.episode == 6 and s.done for s in rig.states[start:]):
            assert time.monotonic() < deadline, 'the controller stopped driving'
            rig.executor.spin_once(timeout_sec=0.02)
    finally:
        restored = rig.controller.set_parameters(saved)
    assert all(result.successful for result in restored)
