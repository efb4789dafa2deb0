"""
Fuzzed input classes of issues 13 and 23.

Numbers at and past float range, files that are not regular, YAML aliases, checkpoint
shapes, byte-length limits, corner geometry; experiment files and every numeric setting of an
evolve config (issue 23).

Each case gets a clear error or is used soundly: no traceback, no hang, no value that later
breaks a node. Same profiles as test_fuzz.py (`make fuzz`: 10,000 cases per target).
"""

import copy
import json
import math
import os

from fgnp_controller import genome as genomes
from fgnp_controller import jsonio
from fgnp_controller.interpreter import Program
from fgnp_evolver.config import ConfigError, load_config, merge, read_yaml_mapping, validate
from fgnp_evolver.evaluation.local import LocalEvaluator
from fgnp_evolver.evolution import evolve
from fgnp_evolver.run_directory import load_checkpoint, prepare, RunDirectoryError, \
    RunDirectoryReporter
from fgnp_evolver.settings import RunSettings
from fgnp_sim.observation import observe
from fgnp_sim.parameters import WorldConfig
from fgnp_sim.world import Pose, ResetError, World
import fuzz_profiles  # noqa: F401 (loads the hypothesis profile)
from hypothesis import given, strategies as st
import pytest
from test_fuzz import EXAMPLE, JSON, paths

# Number texts as JSON may carry them: past float range, past Python's 4,300-digit limit for
# integers, subnormal, non-finite (Python's json reads NaN and Infinity), at int64's ends.
NUMBER_TEXTS = st.sampled_from([
    '1e400', '-1e400', '1' + '0' * 400, '-' + '9' * 5000, '1' + '0' * 4400, '5e-324',
    '1.7976931348623157e308', '-1.7976931348623157e308', 'NaN', 'Infinity', '-Infinity',
    str(2 ** 63), str(-2 ** 63), str(2 ** 64), '0', '-0.0', '1e-400', '4.9e-324',
]) | st.floats(allow_nan=True, allow_infinity=True).map(repr) | \
    st.integers(-10 ** 30, 10 ** 30).map(str)


def example_with_embedded_model():
    document = copy.deepcopy(EXAMPLE)
    document['fuzzy_rl'] = {'model': genomes.resolve_model(EXAMPLE).to_dict()}
    return document


EMBEDDED = example_with_embedded_model()


def _get(document, path):
    for key in path:
        document = document[key]
    return document


def _numeric_paths(document):
    return [path for path in paths(document)
            if isinstance(_get(document, path), (int, float))
            and not isinstance(_get(document, path), bool)]


NUMERIC_PATHS = _numeric_paths(EMBEDDED)
MARK = '"__number_under_test__"'


def _with_number(path, text):
    document = copy.deepcopy(EMBEDDED)
    parent = _get(document, path[:-1])
    parent[path[-1]] = MARK[1:-1]
    return json.dumps(document).replace(MARK, text, 1)


def _observation(world):
    state = world.last_state
    return observe(state.robot_x, state.robot_y, state.robot_theta, state.ball_x,
                   state.ball_y, world.half_length, world.half_width)


@given(st.sampled_from(NUMERIC_PATHS), NUMBER_TEXTS)
def test_any_number_anywhere_in_a_genome_is_refused_or_runs_finitely(path, text):
    try:
        document = genomes.loads(_with_number(path, text))
    except genomes.GenomeError as error:
        message = str(error)
        assert message.startswith('$') and len(message) < 600, message[:600]
        return
    # Accepted: the genome runs, learns online, and still writes valid JSON.
    program = Program(document, learn=True, epsilon=0.5)
    world = World()
    world.reset(seed=3)
    program.reset(3)
    for _ in range(30):
        linear, angular = program.step(_observation(world))
        assert math.isfinite(linear) and math.isfinite(angular)
        world.step(linear, angular)
    program.finish(_observation(world))
    saved = dict(document, fuzzy_rl={'model': program.model.to_dict()})
    genomes.validate(json.loads(genomes.dumps(saved)))


@st.composite
def special_files(draw, directory):
    kind = draw(st.sampled_from(['fifo', 'directory', 'device', 'symlink to a device',
                                 'bytes', 'missing', 'over the limit']))
    path = os.path.join(directory, 'input')
    if kind == 'fifo':
        os.mkfifo(path)  # no writer: opening it to read would wait for ever
    elif kind == 'directory':
        os.makedirs(path)
    elif kind == 'device':
        path = draw(st.sampled_from(['/dev/zero', '/dev/null', '/dev/urandom']))
    elif kind == 'symlink to a device':
        os.symlink('/dev/zero', path)
    elif kind == 'bytes':
        with open(path, 'wb') as stream:
            stream.write(draw(st.binary(max_size=300)))
    elif kind == 'over the limit':
        with open(path, 'wb') as stream:
            stream.write(b'{"a": "' + b'x' * (2 * 1024 * 1024) + b'"}')
    return kind, path


@given(st.data())
def test_files_that_are_not_regular_or_not_text_get_a_clear_error(tmp_path_factory, data):
    directory = str(tmp_path_factory.mktemp('special'))
    kind, path = data.draw(special_files(directory))
    with pytest.raises(genomes.GenomeError) as genome_error:
        genomes.load(path)
    assert len(str(genome_error.value)) < 600
    try:
        load_config(path)
    except ConfigError as error:
        assert len(str(error)) < 600
    else:
        assert kind == 'bytes'  # a few bytes can be a valid partial config ({} or a comment)


def _alias_document(draw):
    # Billion-laughs shapes: nested lists of aliases, or mappings merged by `<<`, under
    # random anchor names, at some key of the config.
    depth = draw(st.integers(1, 12))
    width = draw(st.integers(1, 20))
    names = draw(st.lists(st.from_regex(r'[a-z][a-z0-9_]{0,7}', fullmatch=True),
                          min_size=depth + 1, max_size=depth + 1, unique=True))
    merge = draw(st.booleans())
    lines = [f'{names[0]}: &{names[0]} ' + ('{x: lol}' if merge else '[lol]')]
    for level in range(1, depth + 1):
        previous = names[level - 1]
        if merge:
            lines.append(f'{names[level]}: &{names[level]} {{<<: *{previous}, '
                         f'k{level}: [{", ".join([f"*{previous}"] * width)}]}}')
        else:
            lines.append(f'{names[level]}: &{names[level]} '
                         f'[{", ".join([f"*{previous}"] * width)}]')
    key = draw(st.sampled_from(['genome', 'fitness', 'seed', 'unknown', 'test']))
    lines.append(f'{key}: *{names[depth]}')
    draw(st.randoms()).shuffle(lines)  # an alias before its anchor is refused too
    return '\n'.join(lines) + '\n'


@given(st.data())
def test_yaml_aliases_are_refused_before_they_expand(tmp_path_factory, data):
    text = _alias_document(data.draw)
    path = tmp_path_factory.mktemp('aliases') / 'config.yaml'
    path.write_text(text)
    with pytest.raises(ConfigError, match='aliases|not valid YAML') as caught:
        read_yaml_mapping(str(path))
    assert len(str(caught.value)) < 600


@pytest.fixture(scope='module')
def checkpoint(tmp_path_factory):
    directory = tmp_path_factory.mktemp('run')
    config = RunSettings.from_config(merge(load_config(), {
        'generations': 2, 'population': 6, 'episodes': 1, 'steps': 20, 'seed': 3,
        'hill_climbing': {'top': 1, 'every': 1, 'stagnation': 1, 'budget': 2},
        'validation': {'top': 2, 'episodes': 1}, 'test': {'elites': 1, 'episodes': 1},
        'workers': 1}))
    prepare(directory, force=True)
    with LocalEvaluator(1) as evaluator:
        evolve(config, evaluator, reporters=[RunDirectoryReporter(directory)])
    return json.loads((directory / 'checkpoint.json').read_text())


@st.composite
def damaged_checkpoints(draw, document):
    document = copy.deepcopy(document)
    for _ in range(draw(st.integers(1, 3))):
        places = list(paths(document))[1:]
        path = draw(st.sampled_from(places))
        parent = _get(document, path[:-1])
        if draw(st.booleans()) and isinstance(parent, dict):
            del parent[path[-1]]
        else:
            parent[path[-1]] = draw(JSON | st.integers(-2 ** 70, 2 ** 70))
    return document


@given(st.data())
def test_damaged_checkpoints_are_refused_with_their_path_or_resume(
        checkpoint, tmp_path_factory, data):
    document = data.draw(damaged_checkpoints(checkpoint))
    directory = tmp_path_factory.mktemp('resume')
    (directory / 'checkpoint.json').write_text(json.dumps(document, allow_nan=True))
    try:
        config, state = load_checkpoint(directory)
    except RunDirectoryError as error:
        message = str(error)
        assert len(message) < 1000, message[:1000]
        return
    # Accepted: it is whole enough to run one more generation.
    config = config.changed({'generations': state.generation + 1})
    with LocalEvaluator(1) as evaluator:
        evolve(config, evaluator, state)


@given(st.integers(0, 3), st.integers(-3000, 3000), st.sampled_from(['é', '€', '𝄞', 'ü', 'x']))
def test_the_genome_size_limit_counts_bytes(monkeypatch_limit, unit, offset, character):
    limit = monkeypatch_limit
    base = len(genomes.dumps(dict(EXAMPLE, provenance={'note': ''})).encode())
    count = max(0, (limit - base) // len(character.encode()) + offset + unit)
    text = genomes.dumps(dict(EXAMPLE, provenance={'note': character * count}))
    size = len(text.encode())
    try:
        genomes.loads(text)
    except genomes.GenomeError as error:
        assert size > limit and 'larger than' in str(error)
    else:
        assert size <= limit


@pytest.fixture()
def monkeypatch_limit(monkeypatch):
    monkeypatch.setattr(jsonio, 'MAX_BYTES', 8192)
    return 8192


@given(st.integers(0, 2 ** 32), st.floats(0.0, 0.3), st.floats(0.5, 3.0), st.floats(0.5, 3.0),
       st.floats(0.0, 0.2))
def test_random_starts_keep_clear_of_the_corner_triangles(seed, size, length, width, margin):
    config = WorldConfig(corner_triangles=True, corner_size=size, field_length=length,
                         field_width=width, start_wall_clearance=margin)
    world = World(config)
    try:
        world.reset(seed=seed)
    except ResetError as error:
        assert 'too small' in str(error)
        return
    state = world.last_state
    line = world.half_length + world.half_width - size
    for x, y in ((state.robot_x, state.robot_y), (state.ball_x, state.ball_y)):
        assert (line - abs(x) - abs(y)) / math.sqrt(2.0) >= margin - 1e-9


@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.sampled_from([-1, 1]),
       st.sampled_from([-1, 1]))
def test_an_explicit_pose_inside_a_corner_triangle_is_refused(u, v, sx, sy):
    world = World(WorldConfig(corner_triangles=True, corner_size=0.2))
    hl, hw, s = world.half_length, world.half_width, 0.2
    if u + v > 1.0:
        u, v = 1.0 - u, 1.0 - v
    # A point of the triangle (corner, corner - s along x, corner - s along y).
    x, y = sx * (hl - u * s), sy * (hw - v * s)
    with pytest.raises(ResetError):
        world.reset(robot=Pose(0.0, 0.0, 0.0), ball=Pose(x, y))


# -- round 3 (issue 23): experiment files and numeric settings --------------------------------

def _shipped(name):
    from ament_index_python.packages import get_package_share_directory
    return os.path.join(get_package_share_directory('fgnp_evolver'), 'config', name)


TINY_EXPERIMENT = read_yaml_mapping(_shipped(os.path.join('experiments', 'tiny.yaml')))
EVOLVE_CONFIG = read_yaml_mapping(_shipped('evolve.yaml'))
# What an experiment file is made of, good and bad: names that escape `--out`, seeds of the
# wrong kind or repeated, counts past every bound, the wrong types.
EXPERIMENT_VALUES = st.sampled_from([
    '../up', '/abs', 'a/b', '..', '', 'x' * 300, 'ok_name', True, False, None, 0, -1, 1.5,
    10 ** 12, [1], [1, 1], [True], {}, {'kind': 'evolve'}, {'kind': 'rules', 'genome': 'x'},
    {'kind': 'evolve', 'genome': '/etc/passwd'}, {'kind': 'evolve', 'config': '../evolve.yaml'},
]) | JSON


@st.composite
def mutated_experiments(draw):
    document = copy.deepcopy(TINY_EXPERIMENT)
    for _ in range(draw(st.integers(1, 3))):
        places = list(paths(document))[1:]
        path = draw(st.sampled_from(places))
        parent = document
        for key in path[:-1]:
            parent = parent[key]
        # A copy: sampled_from gives the same object each time, and a shared mapping
        # mutated again would come to hold itself.
        value = copy.deepcopy(draw(EXPERIMENT_VALUES))
        if isinstance(parent, dict) and draw(st.booleans()):
            parent[draw(st.sampled_from(['../x', 'a/b', 'extra', path[-1]]))] = value
        else:
            parent[path[-1]] = value
    return document


@given(st.data())
def test_any_experiment_file_is_refused_in_one_line_or_safe_to_run(tmp_path_factory, data):
    import yaml
    from fgnp_evolver.experiment import load_experiment
    document = data.draw(mutated_experiments())
    path = tmp_path_factory.mktemp('experiment') / 'experiment.yaml'
    path.write_text(yaml.safe_dump(document))
    try:
        config = load_experiment(str(path))
    except ConfigError as error:
        message = str(error)
        assert '\n' not in message and len(message) < 1000, message[:1000]
        return
    # Accepted: plain arm names (nothing written outside --out), unique integer seeds,
    # bounded counts.
    assert all(name and '/' not in name and name not in ('.', '..')
               for name in config['arms'])
    seeds = config['seeds']
    assert len(set(seeds)) == len(seeds) and not any(isinstance(s, bool) for s in seeds)
    assert 1 <= config['held_out']['episodes'] <= 100000


def _numeric_paths(value, prefix=()):
    if isinstance(value, bool):
        return
    if isinstance(value, (int, float)):
        yield prefix
    elif isinstance(value, dict):
        for key, item in value.items():
            yield from _numeric_paths(item, prefix + (key,))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from _numeric_paths(item, prefix + (index,))


def _finite_numbers(value):
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, dict):
        return all(_finite_numbers(v) for v in value.values())
    if isinstance(value, list):
        return all(_finite_numbers(v) for v in value)
    return True


@given(st.sampled_from(list(_numeric_paths(EVOLVE_CONFIG))),
       st.floats(allow_nan=True, allow_infinity=True) | st.integers(-10 ** 20, 10 ** 20))
def test_any_number_of_an_evolve_config_is_refused_or_finite_and_in_range(path, number):
    config = copy.deepcopy(EVOLVE_CONFIG)
    parent = config
    for key in path[:-1]:
        parent = parent[key]
    parent[path[-1]] = number
    try:
        checked = validate(config, 'the fuzzed config')
    except ConfigError as error:
        message = str(error)
        assert '\n' not in message and len(message) < 1000, message[:1000]
        return
    assert _finite_numbers(checked)
