"""
The genome: a GNP individual as a plain, validated JSON record.

A genome is a dict that follows `schema/genome.schema.json` (format `fgnp-genome`, version 1):

==================  ======================================================================
key                 meaning
==================  ======================================================================
nodes               list of nodes: `id`, `type`; `next` (start and processing nodes),
                    `branches` (judgement nodes, one per branch), `time` (processing nodes,
                    control steps, >= 1), optional `params` of the type
judgement_sets      fuzzy sets per judgement type, e.g. `ball_angle`: five triangles (rad)
speed_levels        S1..S4 (m/s); the initial level is S1
speed_thresholds    Db1..Db3 (m) of the speed rule
steering_gain       1/s: turn rate (rad/s) = steering angle (rad) x gain
idle                optional: a step in which no node gives a command keeps the last one
                    (`keep`, the default) or stops the robot for that step (`stop`); or
                    (`repeat`) a judgement-only cycle runs the last processing node again
idle_wait           optional, with `idle: stop`: a standstill lasts at most this many
                    control steps in a row, then the kept command drives again
idle_after_wait     optional, with `idle_wait`: what drives after the wait in a
                    judgement-only cycle: the kept command (`keep`, the default) or the
                    last processing node acting again (`repeat`)
online_learning     optional: where a learned node learns online in test mode: in every
                    state (`everywhere`, the default) or only where its reward depends on
                    nothing its inputs do not see (`where_seen`; `Behaviour.sees`)
frozen_types        optional: learned node types that act greedily and learn nothing online
                    in test mode while the others explore and learn (a diagnosis)
stop_at_goal        optional: learned node types that command a stop (0 m/s, no turn)
                    where their behaviour's episode ends (`Behaviour.done`: a goal reached,
                    or the ball lost), instead of acting there by rules no training
                    episode fired
fuzzy_rl            {"model": "<installed model name>"} or {"model": {<embedded model>}}
behaviour_models    optional: learned node type -> installed model name or embedded model;
                    a type not named uses its shipped model `<type>_default`
provenance          where it came from: seed, generation, fitness, config, ...
==================  ======================================================================

At most MAX_NODES nodes: a bigger genome is refused before anything else is checked, so a
load never stalls the controller for long (5,000 network nodes, 4 MB: `ros2 run
fgnp_evolver bench` measures it). Loading executes nothing (no pickle, no eval); node types
come only from the registry (`fgnp_controller.nodes`). An invalid document raises
`GenomeError` naming the JSON path of the first problem. The interpreter
(`fgnp_controller.interpreter`) is built from a genome and kept apart from it, so the genetic
operators work on plain data.
"""

import copy
import functools
import json
import os

import fastjsonschema
from fgnp_sim.units import cm_to_m, deg_to_rad
import jsonschema

from . import nodes as node_types
from .fql import FuzzyQModel, ModelError
from .jsonio import (check_plain, JsonError, parse_json, read_json, schema_message,
                     write_json_atomic)

FORMAT = 'fgnp-genome'
VERSION = 1
SCHEMA_PATH = os.path.join(os.path.dirname(__file__), 'schema', 'genome.schema.json')
DEFAULT_MODEL = 'pursuit_default'
MAX_NODES = 5000  # evolved genomes have tens of nodes; the limit keeps a load short
PURSUIT_TYPE = 'fuzzy_rl'  # the node type of the paper's Fuzzy-RL pursuit system

# The paper's settings (Algorithm 1 and Fig. 3), converted to SI here.
PAPER_SPEED_LEVELS = (0.5, 1.0, 1.5, 2.0)  # m/s, S1..S4
PAPER_BALL_DISTANCES_CM = (10, 20, 50)  # Db1..Db3 as the paper gives them, cm
PAPER_SPEED_THRESHOLDS = tuple(cm_to_m(d) for d in PAPER_BALL_DISTANCES_CM)  # m, Db1..Db3
# Five triangular sets over angle_to_ball forming a strong partition (degrees sum to 1).
BALL_ANGLE_SETS = (
    ('far_right', (-180, -180, -45)), ('right', (-90, -45, 0)), ('ahead', (-45, 0, 45)),
    ('left', (0, 45, 90)), ('far_left', (45, 180, 180)),
)
DEFAULT_JUDGEMENT_SETS = {'ball_angle': [
    {'name': name, 'points': [deg_to_rad(p) for p in points]}
    for name, points in BALL_ANGLE_SETS]}
DEFAULT_STEERING_GAIN = 10.0  # 1/s
# What a step in which no node gives a command does (the genome's `idle`).
KEEP_COMMAND, STOP, REPEAT_NODE = 'keep', 'stop', 'repeat'
IDLE_MODES = (KEEP_COMMAND, STOP, REPEAT_NODE)
# What drives a judgement-only cycle once a standstill's wait is over (`idle_after_wait`).
AFTER_WAIT_MODES = (KEEP_COMMAND, REPEAT_NODE)
# Where a learned node learns online in test mode (`online_learning`).
LEARN_EVERYWHERE, LEARN_WHERE_SEEN = 'everywhere', 'where_seen'
ONLINE_LEARNING_MODES = (LEARN_EVERYWHERE, LEARN_WHERE_SEEN)


class GenomeError(ValueError):
    """An invalid genome; `path` is the JSON path of the first problem."""

    def __init__(self, path, message):
        """Keep the path and the reason; str() gives both."""
        super().__init__(f'{path}: {message}')
        self.path = path
        self.reason = message


def inline_local_refs(schema):
    """Return the schema with every `#/$defs/...` reference replaced by its definition."""
    definitions = schema.get('$defs', {})

    def inline(value):
        if isinstance(value, dict):
            ref = value.get('$ref', '')
            if len(value) == 1 and ref.startswith('#/$defs/'):
                return inline(definitions[ref[len('#/$defs/'):]])
            return {key: inline(item) for key, item in value.items() if key != '$defs'}
        if isinstance(value, list):
            return [inline(item) for item in value]
        return value
    return inline(schema)


@functools.lru_cache(maxsize=1)
def _schema_validator():
    with open(SCHEMA_PATH) as stream:
        schema = json.load(stream)
    # Resolving a $ref costs jsonschema more than checking the node it names; the schema
    # has no recursion, so inlining once halves the time to validate a large genome.
    return jsonschema.Draft202012Validator(inline_local_refs(schema))


@functools.lru_cache(maxsize=64)
def _params_validator(type_name):
    cls = node_types.node_class(type_name)
    return jsonschema.Draft202012Validator(getattr(cls, 'params_schema', {}))


@functools.lru_cache(maxsize=64)
def _params_check(type_name):
    # The same schema compiled to Python (fastjsonschema): a network node's 101 weights are
    # checked in microseconds instead of milliseconds, so a load of thousands of nodes takes
    # a fraction of a second. It only says "valid"; an invalid document is explained by
    # jsonschema (`_first_schema_error`), whose message names the path and the reason.
    cls = node_types.node_class(type_name)
    return fastjsonschema.compile(getattr(cls, 'params_schema', {}))


def _params_error(type_name, params, prefix):
    try:
        _params_check(type_name)(params)
        return None
    except fastjsonschema.JsonSchemaException:
        return _first_schema_error(_params_validator(type_name), params, prefix)


def _first_schema_error(validator, document, prefix='$'):
    error = jsonschema.exceptions.best_match(validator.iter_errors(document))
    if error is None:
        return None
    path = prefix + error.json_path[1:]
    return GenomeError(path, schema_message(error))


# -- loading and saving ----------------------------------------------------------------------

def validate(document):
    """
    Check a genome document (a dict) and return it; raise GenomeError otherwise.

    Structure comes from the JSON Schema, then the graph: exactly one start node, unique ids,
    known types, the right branch count, connections to existing non-start nodes, fuzzy sets
    in order, speed thresholds matching the levels, learned types in `frozen_types`, learned
    types with a goal in `stop_at_goal`, and Fuzzy-RL models that resolve.
    """
    try:
        check_plain(document)
    except JsonError as error:
        path, _, reason = str(error).partition(': ')
        raise GenomeError(path, reason) from None
    nodes = document.get('nodes') if isinstance(document, dict) else None
    if isinstance(nodes, list) and len(nodes) > MAX_NODES:
        raise GenomeError('$.nodes', f'{len(nodes):,} nodes: at most {MAX_NODES:,} (a bigger '
                          'genome would stall the controller while it loads)')
    error = _first_schema_error(_schema_validator(), document)
    if error:
        raise error
    nodes = document['nodes']
    ids = {}
    for index, node in enumerate(nodes):
        if node['id'] in ids:
            raise GenomeError(f'$.nodes[{index}].id',
                              f"duplicate node id {node['id']} (also at "
                              f"$.nodes[{ids[node['id']]}])")
        ids[node['id']] = index
    starts = [i for i, node in enumerate(nodes) if node['type'] == node_types.START]
    if not starts:
        raise GenomeError('$.nodes', 'no start node (a node of type "start")')
    if len(starts) > 1:
        raise GenomeError(f'$.nodes[{starts[1]}]', 'a second start node')
    start_id = nodes[starts[0]]['id']
    sets = document['judgement_sets']
    for name, type_sets in sets.items():
        for k, fuzzy_set in enumerate(type_sets):
            a, b, c = fuzzy_set['points']
            if not a <= b <= c:
                raise GenomeError(f'$.judgement_sets.{name}[{k}].points',
                                  f'a fuzzy set needs a <= b <= c, got {[a, b, c]}')
    for index, node in enumerate(nodes):
        _validate_node(node, f'$.nodes[{index}]', ids, start_id, sets)
    levels, thresholds = document['speed_levels'], document['speed_thresholds']
    if len(thresholds) != len(levels) - 1:
        raise GenomeError('$.speed_thresholds', f'{len(levels)} speed levels need '
                          f'{len(levels) - 1} thresholds, got {len(thresholds)}')
    if any(b <= a for a, b in zip(thresholds, thresholds[1:])):
        raise GenomeError('$.speed_thresholds', 'thresholds must increase')
    if type(document.get('idle_wait', 0)) is not int:  # the schema lets 30.0 through
        raise GenomeError('$.idle_wait', 'a whole number of control steps, got '
                          f"{document['idle_wait']!r}")
    if 'idle_wait' in document and document.get('idle', KEEP_COMMAND) != STOP:
        raise GenomeError('$.idle_wait', f'a wait needs idle: {STOP} (with idle: '
                          f'{KEEP_COMMAND} or {REPEAT_NODE} the robot never stands still)')
    if document.get('idle_after_wait', KEEP_COMMAND) != KEEP_COMMAND and \
            'idle_wait' not in document:
        raise GenomeError('$.idle_after_wait', 'what drives after a wait needs idle_wait '
                          '(without one a standstill never ends)')
    for k, kind in enumerate(document.get('frozen_types', ())):
        if not is_learned_type(kind):
            raise GenomeError(f'$.frozen_types[{k}]', f"'{kind}' is not a learned node type")
    for k, kind in enumerate(document.get('stop_at_goal', ())):
        problem = goal_problem(kind)
        if problem:
            raise GenomeError(f'$.stop_at_goal[{k}]', problem)
    resolve_models(document)
    return document


def _validate_node(node, path, ids, start_id, sets):
    kind = node['type']
    if kind == node_types.START:
        required, forbidden = ('next',), ('branches', 'time', 'params')
    else:
        try:
            cls = node_types.node_class(kind)
        except node_types.UnknownNodeType as error:
            raise GenomeError(f'{path}.type', str(error)) from None
        if issubclass(cls, node_types.JudgementNode):
            required, forbidden = ('branches',), ('next', 'time')
        else:
            required, forbidden = ('next', 'time'), ('branches',)
    for key in required:
        if key not in node:
            raise GenomeError(path, f"a {kind} node needs '{key}'")
    for key in forbidden:
        if key in node:
            raise GenomeError(f'{path}.{key}', f"a {kind} node has no '{key}'")
    if 'branches' in node:
        want = cls.branch_count(sets)
        if len(node['branches']) != want:
            raise GenomeError(f'{path}.branches', f'a {kind} node has {want} branches, '
                              f"got {len(node['branches'])}")
        targets = [(f'{path}.branches[{k}]', t) for k, t in enumerate(node['branches'])]
    else:
        targets = [(f'{path}.next', node['next'])]
    for target_path, target in targets:
        if target not in ids:
            raise GenomeError(target_path, f'connection to unknown node id {target}')
        if target == start_id:
            raise GenomeError(target_path, 'a connection may not lead to the start node')
    if kind != node_types.START:
        # Absent params are checked only where the type requires some (the network's
        # weights): a genome's hundreds of other nodes cost nothing here.
        if 'params' in node or _params_validator(kind).schema.get('required'):
            error = _params_error(kind, node.get('params', {}), f'{path}.params')
            if error:
                raise error


def without_provenance(document):
    """Return the genome without its `provenance` (what the interpreter and operators use)."""
    return {key: value for key, value in document.items() if key != 'provenance'}


def loads(text):
    """Parse and validate genome JSON text; raise GenomeError."""
    try:
        document = parse_json(text)
    except JsonError as error:
        raise GenomeError('$', str(error)) from None
    return validate(document)


def load(path):
    """Read and validate a genome file; raise GenomeError (the path names the file)."""
    try:
        document = read_json(path)
    except JsonError as error:
        raise GenomeError('$', str(error)) from None
    return validate(document)


def dumps(document):
    """Return a genome's JSON text (indented, no NaN)."""
    return json.dumps(document, indent=2, allow_nan=False) + '\n'


def save(path, document):
    """Validate and write a genome file atomically."""
    validate(document)
    write_json_atomic(path, document)


# -- the Fuzzy-RL model -----------------------------------------------------------------------

def models_directory():
    """Return the directory of installed Fuzzy-RL models (the package's share/models)."""
    from ament_index_python.packages import get_package_share_directory
    return os.path.join(get_package_share_directory('fgnp_controller'), 'models')


@functools.lru_cache(maxsize=16)
def installed_model(name):
    """Return the installed model `name` (cached; copy before learning)."""
    path = os.path.join(models_directory(), name + '.json')
    if not os.path.isfile(path):
        raise ModelError(f"no installed Fuzzy-RL model '{name}' (looked for {path})")
    return FuzzyQModel.load(path)


def _model(reference):
    if isinstance(reference, str):
        return installed_model(reference)
    return FuzzyQModel.from_dict(reference)


def resolve_model(document):
    """Return the Fuzzy-RL pursuit model a genome names or embeds (shared; copy to learn)."""
    return _model(document['fuzzy_rl']['model'])


def learned_types(document):
    """Return the learned node types of a genome's nodes other than fuzzy_rl, in order."""
    types = []
    for node in document['nodes']:
        kind = node['type']
        if kind not in types and kind != PURSUIT_TYPE and kind != node_types.START and \
                getattr(node_types.node_class(kind), 'behaviour', None) is not None:
            types.append(kind)
    return types


def check_model_fits(model, behaviour):
    """Raise ModelError unless the model reads the behaviour's inputs and gives its outputs."""
    inputs, outputs = model.names
    want = tuple(name for name, _ in behaviour.inputs), tuple(o.name for o in behaviour.outputs)
    if (inputs, outputs) != want:
        raise ModelError(f"a {behaviour.name} model reads {', '.join(want[0])} and gives "
                         f"{', '.join(want[1])}; this one reads {', '.join(inputs)} and gives "
                         f"{', '.join(outputs)}")


def resolve_models(document):
    """
    Return {learned node type: FuzzyQModel} of a validated genome (shared; copy to learn).

    `fuzzy_rl` is always there (the genome's `fuzzy_rl` model); every other learned type
    its nodes use, from `behaviour_models` or its shipped model. Raises GenomeError.
    """
    from .behaviours import PURSUIT
    try:
        pursuit = resolve_model(document)
        check_model_fits(pursuit, PURSUIT)
    except (ModelError, JsonError) as error:
        raise GenomeError('$.fuzzy_rl.model', str(error)) from None
    models = {PURSUIT_TYPE: pursuit}
    named = document.get('behaviour_models', {})
    for kind in sorted(set(named) - set(learned_types(document))):
        if getattr(_node_class_or_none(kind), 'behaviour', None) is None or \
                kind == PURSUIT_TYPE:
            raise GenomeError(f'$.behaviour_models.{kind}',
                              f"'{kind}' is not a learned node type other than fuzzy_rl")
    for kind in learned_types(document):
        behaviour = node_types.node_class(kind).behaviour
        try:
            model = _model(named.get(kind, behaviour.default_model))
            check_model_fits(model, behaviour)
        except (ModelError, JsonError) as error:
            raise GenomeError(f'$.behaviour_models.{kind}', str(error)) from None
        models[kind] = model
    return models


def is_learned_type(kind):
    """Tell whether `kind` names a learned node type (one that explores and learns online)."""
    return getattr(_node_class_or_none(kind), 'learns', False)


def goal_problem(kind):
    """Say why node type `kind` cannot stand still past its goal (`stop_at_goal`), or None."""
    if not is_learned_type(kind):
        return f"'{kind}' is not a learned node type"
    has = getattr(_node_class_or_none(kind), 'has_goal', None)
    if has is None or not has():
        return f"'{kind}' has no goal (its Behaviour.done never holds)"
    return None


def _node_class_or_none(kind):
    try:
        return node_types.node_class(kind)
    except node_types.UnknownNodeType:
        return None


# -- making genomes ---------------------------------------------------------------------------

def empty_genome(model=DEFAULT_MODEL, speed_levels=PAPER_SPEED_LEVELS,
                 speed_thresholds=PAPER_SPEED_THRESHOLDS, judgement_sets=None,
                 steering_gain=DEFAULT_STEERING_GAIN, idle=KEEP_COMMAND, idle_wait=None,
                 idle_after_wait=KEEP_COMMAND, online_learning=LEARN_EVERYWHERE,
                 behaviour_models=None, stop_at_goal=()):
    """
    Return a genome with the paper's settings and no nodes yet (not valid until filled).

    `idle`, `idle_wait` (control steps), `idle_after_wait`, `online_learning`,
    `behaviour_models` (learned node type -> installed model name) and `stop_at_goal`
    (learned node types) are written only when they are not the default, so genomes of the
    paper's reading stay as they were.
    """
    document = {
        'format': FORMAT, 'version': VERSION, 'nodes': [],
        'judgement_sets': copy.deepcopy(judgement_sets or DEFAULT_JUDGEMENT_SETS),
        'speed_levels': list(speed_levels), 'speed_thresholds': list(speed_thresholds),
        'steering_gain': steering_gain, 'fuzzy_rl': {'model': model},
    }
    if idle != KEEP_COMMAND:
        document['idle'] = idle
    if idle_wait is not None:
        document['idle_wait'] = idle_wait
    if idle_after_wait != KEEP_COMMAND:
        document['idle_after_wait'] = idle_after_wait
    if online_learning != LEARN_EVERYWHERE:
        document['online_learning'] = online_learning
    if behaviour_models:
        document['behaviour_models'] = dict(behaviour_models)
    if stop_at_goal:
        document['stop_at_goal'] = list(stop_at_goal)
    return document


def random_genome(instances, rng, time_range=(1, 5), **settings):
    """
    Return a random valid genome: `instances` maps node type to count, times uniform.

    Node ids are 0 (start) then 1.. in the order of `instances`; every connection goes to a
    uniformly drawn non-start node; execution times are drawn from `time_range` (inclusive).
    A judgement type without sets in `settings` gets its type's `default_sets`.
    `settings` are passed to `empty_genome`. Draws come from the numpy Generator `rng` only.
    """
    document = empty_genome(**settings)
    low, high = int(time_range[0]), int(time_range[1])
    if not 1 <= low <= high:
        raise ValueError(f'time_range must satisfy 1 <= low <= high, got {time_range}')
    kinds = [kind for kind, count in instances.items() for _ in range(int(count))]
    if not kinds:
        raise ValueError('instances must name at least one node')
    count = len(kinds) + 1
    nodes = [{'id': 0, 'type': node_types.START, 'next': int(rng.integers(1, count))}]
    for node_id, kind in enumerate(kinds, start=1):
        cls = node_types.node_class(kind)
        node = {'id': node_id, 'type': kind}
        if issubclass(cls, node_types.JudgementNode):
            sets = document['judgement_sets']
            if kind not in sets and getattr(cls, 'default_sets', None):
                sets[kind] = [{'name': name, 'points': list(points)}
                              for name, points in cls.default_sets]
            branches = cls.branch_count(sets)
            node['branches'] = rng.integers(1, count, size=branches).tolist()
        else:
            node['time'] = int(rng.integers(low, high + 1))
            node['next'] = int(rng.integers(1, count))
        nodes.append(node)
    document['nodes'] = nodes
    return validate(document)


def connection_genes(document):
    """Return [(node index, key, branch index or None)] of every connection, in order."""
    genes = []
    for index, node in enumerate(document['nodes']):
        if 'branches' in node:
            genes.extend((index, 'branches', k) for k in range(len(node['branches'])))
        else:
            genes.append((index, 'next', None))
    return genes
