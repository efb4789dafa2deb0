"""
The evolution config: one YAML file, validated, with command-line overrides applied.

YAML is read with `yaml.safe_load` only; the document is checked against a JSON Schema so a
wrong type or range gets a message that names the key.
"""

import copy
import hashlib
import json
import math
import os
import re

from fgnp_controller.genome import (
    AFTER_WAIT_MODES, DEFAULT_MODEL, DEFAULT_STEERING_GAIN, IDLE_MODES, KEEP_COMMAND,
    LEARN_EVERYWHERE, ONLINE_LEARNING_MODES, STOP)
from fgnp_controller.jsonio import read_limited, schema_message
import jsonschema
import yaml

_INT = {'type': 'integer'}
# A Dask scheduler address: [tcp|tls|ws|wss://]host:port (empty: a local cluster).
CLUSTER_ADDRESS = re.compile(
    r'((tcp|tls|ws|wss)://)?(\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.-]+):[0-9]{1,5}')
_NUM = {'type': 'number'}


def _numbers(count, minimum=None):
    item = dict(_NUM, **({'minimum': minimum} if minimum is not None else {}))
    return {'type': 'array', 'items': item, 'minItems': count, 'maxItems': count}


PICK_MODES = ('test', 'training')

# The controller's test mode (held-out episodes): epsilon-greedy with online learning, as
# the paper's; shared by the evolve config's `test`, an experiment's `held_out` and a
# sensitivity run's `episodes`.
TEST_MODE_PROPERTIES = {
    'learn': {'type': 'boolean', 'default': True},
    'epsilon': dict(_NUM, minimum=0, maximum=1, default=0.05)}

# The evolve config. `default` is what a key that is absent means, the one place a default
# is written (fgnp_evolver.settings reads the config with them).
SCHEMA = {
    'type': 'object',
    'additionalProperties': False,
    'required': ['seed', 'generations', 'population', 'episodes', 'steps'],
    'properties': {
        'seed': dict(_INT, minimum=0, maximum=2 ** 63 - 1),
        'generations': dict(_INT, minimum=1, maximum=100000),
        'population': dict(_INT, minimum=2, maximum=100000),
        'episodes': dict(_INT, minimum=1, maximum=1000),
        'steps': dict(_INT, minimum=1, maximum=1000000),
        'selection': {'type': 'object', 'additionalProperties': False, 'properties': {
            'tournament_size': dict(_INT, minimum=1, maximum=1000, default=5),
            # true: no wall contact on the generation's episodes ranks first, then the
            # fitness (the pick's order); false: the fitness alone (Algorithm 2).
            'contacts_first': {'type': 'boolean', 'default': False},
            # The fitness that ranks is the mean over the generation's episodes less this many
            # standard deviations of them (0: the mean, Algorithm 2): a controller that does
            # well on one episode and fails on the next ranks below a steady one.
            'spread_penalty': dict(_NUM, minimum=0, maximum=100, default=0.0),
            # The top `resample_top` by that order play `resample_episodes` more episodes
            # (new every generation) before the order is made again on all their episodes,
            # so a failure in a few episodes in a hundred shows where breeding draws from
            # (0: none, Algorithm 2).
            'resample_top': dict(_INT, minimum=0, maximum=100000, default=0),
            'resample_episodes': dict(_INT, minimum=0, maximum=100000, default=0)}},
        'mutation_probability': dict(_NUM, minimum=0, maximum=1, default=0.1),
        'crossover_probability': dict(_NUM, minimum=0, maximum=1, default=0.5),
        # Absent: no hill climbing (a 0 in top or budget, or in both every and stagnation).
        'hill_climbing': {'type': 'object', 'additionalProperties': False, 'properties': {
            'top': dict(_INT, minimum=0, maximum=1000, default=0),
            'every': dict(_INT, minimum=0, maximum=100000, default=0),
            'stagnation': dict(_INT, minimum=0, maximum=100000, default=0),
            'budget': dict(_INT, minimum=0, maximum=100000, default=0)}},
        'genome': {'type': 'object', 'additionalProperties': False, 'properties': {
            # Absent: no node set (CMA-ES needs none; Algorithm 2 refuses to start).
            'instances': {'type': 'object', 'minProperties': 1, 'default': {},
                          'additionalProperties': dict(_INT, minimum=0, maximum=1000)},
            'time_range': {'type': 'array', 'items': dict(_INT, minimum=1, maximum=100000),
                           'minItems': 2, 'maxItems': 2, 'default': [1, 5]},
            'fuzzy_rl_model': {'type': 'string', 'pattern': '^[A-Za-z0-9_.-]{1,100}$',
                               'default': DEFAULT_MODEL},
            # Fuzzy sets of judgement types, in the judged unit (m, rad), replacing the
            # type's default: a list of {name, points: [a, b, c]}, one branch each.
            'judgement_sets': {'type': 'object', 'maxProperties': 100, 'default': {},
                               'additionalProperties': {
                'type': 'array', 'minItems': 1, 'maxItems': 64, 'items': {
                    'type': 'object', 'additionalProperties': False,
                    'required': ['name', 'points'], 'properties': {
                        'name': {'type': 'string', 'pattern': '^[A-Za-z0-9_.-]{1,64}$'},
                        'points': _numbers(3)}}}},
            'steering_gain': dict(_NUM, exclusiveMinimum=0, maximum=1000,
                                  default=DEFAULT_STEERING_GAIN),
            # A step in which no node gives a command: keep the last one (the paper's
            # reading), stop the robot for that step, or run the last processing node
            # again in a judgement-only cycle (fgnp_controller.interpreter).
            'idle': {'enum': list(IDLE_MODES), 'default': KEEP_COMMAND},
            # With idle stop: control steps a standstill lasts at most (null: no limit).
            'idle_wait': {'type': ['integer', 'null'], 'minimum': 1, 'maximum': 1000000,
                          'default': None},
            # With a wait: what drives a judgement-only cycle once it is over, the kept
            # command or the last processing node acting again.
            'idle_after_wait': {'enum': list(AFTER_WAIT_MODES), 'default': KEEP_COMMAND},
            # Where learned nodes learn online in test mode: everywhere, or only where their
            # reward depends on nothing their inputs do not see (the pick and the test only:
            # evolution plays frozen).
            'online_learning': {'enum': list(ONLINE_LEARNING_MODES),
                                'default': LEARN_EVERYWHERE},
            # Installed models of learned node types other than fuzzy_rl, by type name,
            # written into every genome (`behaviour_models`); a type not named: its shipped
            # `<type>_default`. Checked in validate(): a learned type, a model that fits it.
            'behaviour_models': {'type': 'object', 'maxProperties': 100, 'default': {},
                                 'propertyNames': {'pattern': '^[a-z][a-z0-9_]{0,63}$'},
                                 'additionalProperties': {
                                     'type': 'string',
                                     'pattern': '^[A-Za-z0-9_.-]{1,100}$'}},
            # Learned node types that stand still past their goal (`stop_at_goal`), in every
            # genome. Checked in validate(): learned types with a goal and instances.
            'stop_at_goal': {'type': 'array', 'maxItems': 100, 'uniqueItems': True,
                             'default': [],
                             'items': {'type': 'string',
                                       'pattern': '^[a-z][a-z0-9_]{0,63}$'}}}},
        # The simulator's settings (fgnp_sim WorldConfig) every backend plays and scores
        # in; absent or empty: its defaults. Checked against WorldConfig in validate().
        'world': {'type': 'object', 'default': {}},
        # Algorithm 1's thresholds; absent ones: fgnp_evolver.fitness.FitnessConfig's.
        'fitness': {'type': 'object', 'additionalProperties': False, 'properties': {
            'speed_levels': _numbers(4),
            'ball_distances_cm': _numbers(3, 0),
            'wall_distances_cm': _numbers(2, 0),
            'adjustments': _numbers(6),
            'pursuit_every_step': {'type': 'boolean'},
            'moving_away_tolerance_cm': dict(_NUM, minimum=0, maximum=100)}},
        # Absent: no validation (best.json is the best training score). Top and episodes
        # are at least 1: without validation no figure could be called one.
        'validation': {'type': 'object', 'additionalProperties': False, 'properties': {
            'top': dict(_INT, minimum=1, maximum=100000, default=10),
            'episodes': dict(_INT, minimum=1, maximum=100000, default=10),
            'finalists': dict(_INT, minimum=1, maximum=1000, default=5),
            'pick_episodes': dict(_INT, minimum=0, maximum=100000, default=0),
            # The mode the top play the validation episodes in every generation: training
            # (greedy, not learning, as the population is played) or test (the
            # controller's test mode). It orders the finalists and the best so far; the
            # population is still played, ranked and bred in training mode.
            'mode': {'enum': list(PICK_MODES), 'default': 'training'},
            # The mode the finalists play the pick episodes in: test, as held-out episodes
            # are played (the controller's test mode), or training (greedy, not learning).
            'pick_mode': {'enum': list(PICK_MODES), 'default': 'test'}}},
        'test': {'type': 'object', 'additionalProperties': False, 'properties': {
            'elites': dict(_INT, minimum=0, maximum=1000, default=5),
            'episodes': dict(_INT, minimum=0, maximum=100000, default=10),
            **TEST_MODE_PROPERTIES}},
        'backend': {'enum': ['local', 'ros', 'cluster'], 'default': 'local'},
        'workers': dict(_INT, minimum=0, maximum=1024, default=0),
        'ros': {'type': 'object', 'additionalProperties': False, 'properties': {
            'workers': dict(_INT, minimum=1, maximum=256, default=2),
            'episode_timeout': dict(_NUM, exclusiveMinimum=0, maximum=86400, default=60.0),
            'stall_timeout': dict(_NUM, exclusiveMinimum=0, maximum=86400, default=5.0),
            'max_reruns': dict(_INT, minimum=0, maximum=1000, default=5)}},
        'cluster': {'type': 'object', 'additionalProperties': False, 'properties': {
            'address': {'type': 'string', 'maxLength': 1000, 'default': ''},
            'workers': dict(_INT, minimum=1, maximum=1024, default=2)}},
        # At most `runs` evolutions of the run, each from a new population and episodes of a
        # restart seed derived from the run seed, until one's final pick meets the bar on its
        # pick episodes (fgnp_evolver.restarts; 1: one evolution, Algorithm 2).
        'restarts': {'type': 'object', 'additionalProperties': False, 'properties': {
            'runs': dict(_INT, minimum=1, maximum=100, default=1)}},
        # gnp: Algorithm 2's operators on GNP genomes; cmaes: arm (e), CMA-ES over the
        # weights of a fixed network (fgnp_evolver.neuroevolution).
        'optimizer': {'enum': ['gnp', 'cmaes'], 'default': 'gnp'},
        'cmaes': {'type': 'object', 'additionalProperties': False, 'properties': {
            # The initial step size of the weights (they start at 0).
            'sigma': dict(_NUM, exclusiveMinimum=0, maximum=100, default=0.5)}},
    },
}


class ConfigError(ValueError):
    """A config that cannot be used; the message names the key."""


def default_config_path():
    """Return the shipped config/evolve.yaml (installed share, else the source tree)."""
    try:
        from ament_index_python.packages import get_package_share_directory
        path = os.path.join(get_package_share_directory('fgnp_evolver'), 'config',
                            'evolve.yaml')
        if os.path.isfile(path):
            return path
    except (ImportError, LookupError, ValueError):
        pass
    return os.path.join(os.path.dirname(os.path.dirname(__file__)), 'config', 'evolve.yaml')


# The main job's config (`make evolve`, `ros2 run fgnp_evolver evolve` without --config): arm
# (x), GNP of pre-trained Fuzzy-RL behaviours, the learned arm at the bar on 5 of 5 seeds
# (docs/results.md). Every other shipped config, and a file given with --config, is partial
# over config/evolve.yaml (the paper's settings, the orbit variant's node set).
MAIN_CONFIG = 'evolve_learned_stop_at_goal.yaml'


def main_config_path():
    """Return the path of the main job's shipped config (MAIN_CONFIG)."""
    return shipped_config_path(MAIN_CONFIG)


def shipped_config_path(name):
    """Return the path of a shipped evolve config by file name (beside config/evolve.yaml)."""
    if os.path.basename(name) != name:
        raise ConfigError(f'{name!r}: name a shipped config by its file name only')
    return os.path.join(os.path.dirname(default_config_path()), name)


def load_config(path=None):
    """Read a config file (default: the shipped one); raise ConfigError."""
    path = path or default_config_path()
    document = read_config_document(path)
    merged = overlay(base_defaults(), document) if path != default_config_path() else document
    return validate(merged, path)


# The name of a shipped config file (an arm's `config`, `genome`, a config's `extends`).
FILE_NAME_PATTERN = r'^[A-Za-z0-9][A-Za-z0-9_.-]{0,99}\.yaml$'
_CONFIG_NAME = re.compile(FILE_NAME_PATTERN)


def read_config_document(path, _chain=()):
    """
    Read a partial config with its `extends` resolved: a mapping without that key.

    `extends: <file name>` names the shipped config (beside config/evolve.yaml) this one is a
    variant of: that config's values first (resolved the same way), this file's over them,
    its node set replacing the parent's, so an arm's config holds only what makes it that arm.
    """
    document = read_yaml_mapping(path)
    if 'extends' not in document:
        return document
    parent = document.pop('extends')
    if not isinstance(parent, str) or not _CONFIG_NAME.fullmatch(parent):
        raise ConfigError(f'{path}: extends: the file name of a shipped evolve config, got '
                          f'{parent!r:.60}')
    parent_path = shipped_config_path(parent)
    if not os.path.isfile(parent_path):
        raise ConfigError(f'{path}: extends: no shipped evolve config {parent!r} in '
                          f'{os.path.dirname(parent_path)}')
    chain = _chain + (os.path.realpath(path),)
    if os.path.realpath(parent_path) in chain:
        raise ConfigError(f'{path}: extends: {parent!r} leads back to this config (a cycle)')
    try:
        base = read_config_document(parent_path, chain)
    except ConfigError as error:
        raise ConfigError(f'{path}: extends: {error}') from None
    return overlay(base, document)


def overlay(base, partial):
    """
    Return a partial config over a full one, its node set in place of the base's.

    As `merge`, except that the partial config's `genome.instances` replaces the base's
    instead of adding node types to it.
    """
    result = merge(base, partial)
    instances = partial.get('genome', {}).get('instances') \
        if isinstance(partial.get('genome'), dict) else None
    if instances is not None:
        result['genome']['instances'] = copy.deepcopy(instances)
    return result


class _NoAliasLoader(yaml.SafeLoader):
    """
    safe_load that refuses aliases.

    A config never needs them, and a few hundred bytes of nested aliases expand into
    gigabytes (the billion laughs).
    """

    def compose_node(self, parent, index):
        """Refuse an alias before anything is built from it."""
        if self.check_event(yaml.AliasEvent):
            event = self.peek_event()
            raise yaml.composer.ComposerError(
                None, None, 'anchors and aliases are not accepted in a config',
                event.start_mark)
        return super().compose_node(parent, index)

    def construct_mapping(self, node, deep=False):
        """Refuse a key given twice (YAML would keep the last one silently)."""
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if not isinstance(key, (str, int, float, bool)):
                continue  # an unhashable key: the schema refuses it with a clear message
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f'the key {key!r:.60} is given twice', key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def read_yaml_mapping(path, limit=1024 * 1024):
    """Read a YAML file of at most `limit` bytes, safely and without aliases; a mapping."""
    data = read_limited(path, limit, ConfigError)
    try:
        document = yaml.load(data.decode('utf-8'), Loader=_NoAliasLoader)
    except UnicodeDecodeError as error:
        raise ConfigError(f'{path}: not UTF-8 text: {error}') from None
    except yaml.YAMLError as error:
        raise ConfigError(f'{path}: not valid YAML: {_yaml_problem(error)}') from None
    if not isinstance(document, dict):
        raise ConfigError(f'{path}: a config is a mapping of keys to values')
    return document


def _yaml_problem(error):
    # One line: the problem and where (PyYAML's own message quotes the text over lines).
    problem = getattr(error, 'problem', None) or str(error).splitlines()[0]
    mark = getattr(error, 'problem_mark', None)
    where = f' (line {mark.line + 1}, column {mark.column + 1})' if mark is not None else ''
    return f'{problem}{where}'


def base_defaults():
    """Return the shipped config's values (what a partial config file falls back to)."""
    with open(default_config_path()) as stream:
        return yaml.safe_load(stream)


def merge(base, override):
    """Return base updated by override, recursively for mappings."""
    result = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(result.get(key), dict):
            result[key] = merge(result[key], value)
        else:
            result[key] = copy.deepcopy(value)
    return result


_PLAIN_KEY = re.compile(r'^[A-Za-z0-9_-]+$')


def path_text(parts):
    """Return a config path as `a.b.0`, a key that is not a plain name quoted (one line)."""
    return '.'.join(str(p) if isinstance(p, int) or _PLAIN_KEY.match(str(p)) else repr(p)
                    for p in parts) or '(top level)'


def _not_finite(value, path=()):
    # The path of the first number that is NaN or infinite (JSON Schema's ranges let NaN
    # through: every comparison with it is false), or None.
    if isinstance(value, float) and not math.isfinite(value):
        return path
    items = value.items() if isinstance(value, dict) else \
        enumerate(value) if isinstance(value, list) else ()
    for key, item in items:
        found = _not_finite(item, path + (key,))
        if found is not None:
            return found
    return None


def validate(config, source='config'):
    """Check a config mapping against the schema and its cross-field rules."""
    where = _not_finite(config)
    if where is not None:
        raise ConfigError(f'{source}: {path_text(where)}: every number of a config is '
                          'finite, got a NaN or an infinity')
    error = jsonschema.exceptions.best_match(
        jsonschema.Draft202012Validator(SCHEMA).iter_errors(config))
    if error is not None:
        raise ConfigError(f'{source}: {path_text(error.absolute_path)}: '
                          f'{schema_message(error)}')
    genome = config.get('genome', {})
    if config.get('optimizer') == 'cmaes':
        for key in ('contacts_first', 'spread_penalty', 'resample_top'):
            if config.get('selection', {}).get(key):
                raise ConfigError(f'{source}: selection.{key}: CMA-ES ranks by the fitness '
                                  'alone; it needs Algorithm 2 (optimizer gnp)')
        for key in ('behaviour_models', 'stop_at_goal'):
            if genome.get(key):
                raise ConfigError(f"{source}: genome.{key}: CMA-ES's network node has no "
                                  'learned nodes; it needs optimizer gnp')
        if genome.get('idle', KEEP_COMMAND) != KEEP_COMMAND or genome.get('idle_wait'):
            raise ConfigError(f"{source}: genome.idle: CMA-ES's network node gives a command "
                              'every step, so it has no idle step; it needs optimizer gnp')
    selection = config.get('selection', {})
    if bool(selection.get('resample_top')) != bool(selection.get('resample_episodes')):
        raise ConfigError(f'{source}: selection.resample_top and resample_episodes: both are '
                          'above 0 (resampling) or neither is')
    if config.get('restarts', {}).get('runs', 1) > 1 and \
            not config.get('validation', {}).get('pick_episodes'):
        raise ConfigError(f'{source}: restarts.runs: a restart follows a final pick that '
                          'misses the bar, so it needs validation.pick_episodes above 0')
    wait = genome.get('idle_wait')
    if wait is not None and type(wait) is not int:  # the schema lets 30.0 through
        raise ConfigError(f'{source}: genome.idle_wait: a whole number of control steps, '
                          f'got {wait!r}')
    if wait is not None and genome.get('idle', KEEP_COMMAND) != STOP:
        raise ConfigError(f'{source}: genome.idle_wait: a wait needs genome.idle: {STOP}')
    if genome.get('idle_after_wait', KEEP_COMMAND) != KEEP_COMMAND and wait is None:
        raise ConfigError(f'{source}: genome.idle_after_wait: what drives after a wait '
                          'needs genome.idle_wait')
    low, high = genome.get('time_range', [1, 1])
    if low > high:
        raise ConfigError(f'{source}: genome.time_range: the low end {low} is above {high}')
    address = config.get('cluster', {}).get('address', '')
    if address and not CLUSTER_ADDRESS.fullmatch(address):
        raise ConfigError(f'{source}: cluster.address: {address!r} is not a Dask scheduler '
                          'address (host:port, or tcp://host:port)')
    instances = genome.get('instances')
    if instances is not None:
        problem = instances_problem(instances)
        if problem:
            raise ConfigError(f'{source}: genome.instances: {problem}')
    for kind, name in genome.get('behaviour_models', {}).items():
        problem = behaviour_model_problem(kind, name)
        if not problem and instances is not None and not instances.get(kind):
            problem = f'no {kind} node in genome.instances to run it'
        if problem:
            raise ConfigError(f"{source}: {path_text(('genome', 'behaviour_models', kind))}: "
                              f'{problem}')
    for k, kind in enumerate(genome.get('stop_at_goal', ())):
        problem = stop_at_goal_problem(kind, instances)
        if problem:
            raise ConfigError(f"{source}: {path_text(('genome', 'stop_at_goal', k))}: "
                              f'{problem}')
    for kind, sets in config.get('genome', {}).get('judgement_sets', {}).items():
        problem = judgement_sets_problem(kind, sets)
        if problem:
            raise ConfigError(f"{source}: {path_text(('genome', 'judgement_sets', kind))}: "
                              f'{problem}')
    problem = world_problem(config.get('world', {}))
    if problem:
        raise ConfigError(f'{source}: world: {problem}')
    from .fitness import FitnessConfig
    try:
        FitnessConfig(**config.get('fitness', {}))
    except (TypeError, ValueError) as error:
        raise ConfigError(f'{source}: {error}') from None
    return config


def world_problem(world):
    """Say why a `world` mapping is not a valid WorldConfig, or None."""
    from dataclasses import fields
    from fgnp_sim.parameters import WorldConfig
    types = {item.name: item.type for item in fields(WorldConfig)}
    unknown = sorted(set(world) - set(types))
    if unknown:
        return f"unknown setting {unknown[0]!r} (known: {', '.join(sorted(types))})"
    for name, value in world.items():
        wanted = types[name]
        if wanted in (float, int):
            # YAML gives 2 for 2.0: a whole number is a fine float, a bool never a number.
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                return f'{name}: a number, got {value!r:.60}'
        elif not isinstance(value, wanted):
            return f'{name}: a {wanted.__name__}, got {value!r:.60}'
    try:
        WorldConfig.from_mapping(world)
    except (TypeError, ValueError, OverflowError) as error:
        return str(error)
    return None


def judgement_sets_problem(kind, sets):
    """Say why fuzzy sets cannot serve judgement type `kind`, or None."""
    from fgnp_controller import nodes
    from fgnp_controller.nodes.judgement import FuzzyJudgement
    try:
        cls = nodes.node_class(kind)
    except nodes.UnknownNodeType as error:
        return str(error)
    if not issubclass(cls, FuzzyJudgement):
        return f"'{kind}' is not a judgement type with fuzzy sets"
    for k, fuzzy_set in enumerate(sets):
        a, b, c = fuzzy_set['points']
        if not all(map(math.isfinite, (a, b, c))) or not a <= b <= c:
            return f'[{k}].points: a fuzzy set needs finite a <= b <= c, got {[a, b, c]}'
    return None


def behaviour_model_problem(kind, name):
    """Say why installed model `name` cannot be learned node type `kind`'s, or None."""
    from fgnp_controller import genome as genomes, nodes
    try:
        behaviour = getattr(nodes.node_class(kind), 'behaviour', None)
    except nodes.UnknownNodeType as error:
        return str(error)
    if behaviour is None or kind == genomes.PURSUIT_TYPE:
        return f"'{kind}' is not a learned node type other than fuzzy_rl"
    try:
        genomes.check_model_fits(genomes.installed_model(name), behaviour)
    except (genomes.ModelError, genomes.JsonError) as error:
        return str(error)
    return None


def stop_at_goal_problem(kind, instances):
    """Say why node type `kind` cannot stand still past its goal in a run, or None."""
    from fgnp_controller import genome as genomes
    problem = genomes.goal_problem(kind)
    if problem:
        return problem
    if instances is not None and not instances.get(kind):
        return f'no {kind} node in genome.instances'
    return None


def instances_problem(instances):
    """Say why node-type counts cannot make a genome (unknown type, no processing), or None."""
    from fgnp_controller import nodes
    for name in instances:
        try:
            nodes.node_class(name)
        except nodes.UnknownNodeType as error:
            return f"{error} (known: {', '.join(sorted(nodes.registry()))})"
    processing = [name for name, count in instances.items()
                  if count > 0 and issubclass(nodes.node_class(name), nodes.ProcessingNode)]
    if not processing:
        return 'a genome needs at least one processing node: give one type instances > 0'
    return None


def config_hash(config):
    """Return a short sha256 of the config's canonical JSON (for provenance)."""
    text = json.dumps(config, sort_keys=True, separators=(',', ':'))
    return hashlib.sha256(text.encode()).hexdigest()[:16]
