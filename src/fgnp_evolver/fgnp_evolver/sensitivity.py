"""
How the claims depend on the world: fixed controllers scored across world variants.

`ros2 run fgnp_evolver sensitivity --config sensitivity.yaml` plays every controller of the
config on the same episodes in every world variant (the default world, then one setting
changed at a time, then any combined variants) and writes, into the results directory:

    sensitivity.json   every (variant, controller): the mean EpisodeScore (fitness and the
                       behaviour figures), episodes, the variant's world settings
    sensitivity.md     one table per figure: variants down, controllers across

Controllers are the paper's example genome (`example`), the Fuzzy-RL pursuit system alone
with the speed rule (`fuzzy_rl_only`), the shadowing rules of arm (d) (`rules`), and any
genome file (`genome: <path>`), such as an arm's best.json; `arm: <name>` takes the arm's
best held-out run without a wall contact from an experiment's results directory. GNP
controllers play in the test mode of the config's `episodes` (epsilon-greedy, learning
online), as the experiment's held-out test does; a variant may set the test mode's `learn`
or `epsilon` too (the controller's setting, not the world's), so one table also shows what
exploration and online learning do, and `online_learning`, `frozen_types` and
`stop_at_goal` (genome keys, set in every GNP controller's genome for that variant: where its
learned nodes learn online, which learned node types stay greedy and frozen, so what each
one's exploration costs shows, and which stand still past their goal). No file holds a
wall-clock time.
"""

import copy
import math
import os

from fgnp_controller import genome as genomes
from fgnp_controller.jsonio import read_json, write_json_atomic, write_text_atomic

from . import baselines
from .config import ConfigError, read_yaml_mapping, world_problem
from .evaluation import episodes_for, EvaluationSettings, play_controller, TEST_STREAM
from .evolution import score_dict
from .experiment_summary import showcase_seed
from .fitness import mean_score
from .settings import TestMode

KINDS = ('example', 'fuzzy_rl_only', 'rules', 'genome', 'arm')
FIGURES = (('fitness', 'fitness', '{:.0f}'), ('wall_contacts', 'wall-contact steps', '{:.0f}'),
           ('wall_share', 'share of steps within 15 cm of a wall', '{:.1%}'),
           ('mean_distance', 'mean distance to the ball (m)', '{:.3f}'))
MAX_EPISODES = 10000
MAX_VARIANTS = 200
# A variant's test-mode settings (online_learning, frozen_types, stop_at_goal: the GNP
# genomes'); the rest is its world.
GENOME_KEYS = ('online_learning', 'frozen_types', 'stop_at_goal')
# The genome keys that name learned node types, and the test each of those types passes.
TYPE_LIST_KEYS = {'frozen_types': ('learned node types', genomes.is_learned_type),
                  'stop_at_goal': ('learned node types with a goal',
                                   lambda kind: genomes.goal_problem(kind) is None)}
MODE_KEYS = ('learn', 'epsilon') + GENOME_KEYS


def _positive_int(value, limit):
    return isinstance(value, int) and not isinstance(value, bool) and 1 <= value <= limit


def load_sensitivity(path):
    """Read and check a sensitivity config (safe YAML); raise ConfigError naming the key."""
    config = read_yaml_mapping(path)
    for key in ('name', 'episodes', 'controllers', 'variants'):
        if key not in config:
            raise ConfigError(f'{path}: missing {key}')
    episodes = config['episodes']
    if not isinstance(episodes, dict):
        raise ConfigError(f'{path}: episodes must be a mapping of seed, count, steps')
    if not (isinstance(episodes.get('seed'), int) and not isinstance(episodes['seed'], bool)
            and 0 <= episodes['seed'] < 2 ** 63):
        raise ConfigError(f'{path}: episodes.seed must be an integer in [0, 2^63)')
    for key, limit in (('count', MAX_EPISODES), ('steps', 100000)):
        if not _positive_int(episodes.get(key), limit):
            raise ConfigError(f'{path}: episodes.{key} must be an integer in [1, {limit}]')
    problem = _mode_problem(episodes)
    if problem:
        raise ConfigError(f'{path}: episodes.{problem}')
    for key in GENOME_KEYS:
        if key in episodes:
            raise ConfigError(f'{path}: episodes.{key}: a genome key, set in a variant (the '
                              "episodes' test mode is learn and epsilon)")
    controllers = config['controllers']
    if not isinstance(controllers, dict) or not controllers:
        raise ConfigError(f'{path}: controllers must name at least one controller')
    for name, controller in controllers.items():
        where = f'{path}: controllers.{name}'
        if not isinstance(controller, dict) or controller.get('kind') not in KINDS:
            raise ConfigError(f"{where}.kind must be one of {', '.join(KINDS)}")
        if controller['kind'] == 'genome' and not isinstance(controller.get('path'), str):
            raise ConfigError(f'{where}.path must name a genome file')
        if controller['kind'] == 'arm' and not (
                isinstance(controller.get('arm'), str) and
                isinstance(controller.get('results'), str)):
            raise ConfigError(f'{where}: an arm controller names its arm and results')
    variants = config['variants']
    if not isinstance(variants, dict) or not 0 < len(variants) <= MAX_VARIANTS:
        raise ConfigError(f'{path}: variants must name 1 to {MAX_VARIANTS} world variants')
    for name, world in variants.items():
        if not isinstance(world, dict):
            raise ConfigError(f'{path}: variants.{name} must be a mapping of world settings '
                              'and test-mode settings (learn, epsilon)')
        problem = _mode_problem(world)
        if problem:
            raise ConfigError(f'{path}: variants.{name}.{problem}')
        problem = world_problem(_split_variant(world)[1])
        if problem:
            raise ConfigError(f'{path}: variants.{name}: {problem}')
    return config


def _mode_problem(mapping):
    # Why a mapping's test-mode settings (learn, epsilon) are not valid, or None.
    epsilon = mapping.get('epsilon', TestMode.epsilon)
    if isinstance(epsilon, bool) or not isinstance(epsilon, (int, float)) or \
            not 0.0 <= epsilon <= 1.0:
        return 'epsilon must be a number in [0, 1]'
    if not isinstance(mapping.get('learn', TestMode.learn), bool):
        return 'learn must be true or false'
    if mapping.get('online_learning', genomes.LEARN_EVERYWHERE) not in \
            genomes.ONLINE_LEARNING_MODES:
        return 'online_learning must be one of ' + ', '.join(genomes.ONLINE_LEARNING_MODES)
    for key, (what, fits) in TYPE_LIST_KEYS.items():
        kinds = mapping.get(key, [])
        if not isinstance(kinds, list) or len(set(map(str, kinds))) != len(kinds) or \
                not all(isinstance(kind, str) and fits(kind) for kind in kinds):
            return f'{key} must be a list of distinct {what}'
    return None


def _learning_where(genome, mode):
    # The genome with `online_learning: mode` (a copy; the default is not written).
    document = {key: value for key, value in genome.items() if key != 'online_learning'}
    if mode != genomes.LEARN_EVERYWHERE:
        document['online_learning'] = mode
    return document


def _with_genome_keys(genome, keys):
    # The genome with a variant's genome keys (a copy; a default is not written).
    document = genome
    if 'online_learning' in keys:
        document = _learning_where(document, keys['online_learning'])
    for list_key in TYPE_LIST_KEYS:
        if list_key in keys:
            document = {key: value for key, value in document.items() if key != list_key}
            if keys[list_key]:
                document[list_key] = list(keys[list_key])
    return document


def _split_variant(variant):
    # A variant's (test-mode settings, world settings).
    return ({key: value for key, value in variant.items() if key in MODE_KEYS},
            {key: value for key, value in variant.items() if key not in MODE_KEYS})


def _arm_genome(results, arm):
    # The arm's best held-out run without a wall contact (the experiment's showcase rule).
    directory = os.path.join(results, arm)
    runs = []
    for entry in sorted(os.listdir(directory)) if os.path.isdir(directory) else ():
        summary = os.path.join(directory, entry, 'held_out.json')
        if entry.startswith('seed_') and os.path.isfile(summary):
            runs.append(read_json(summary))
    if not runs:
        raise ConfigError(f'{directory}: no finished run of arm {arm!r} to take best.json from')
    seed = showcase_seed(runs)
    return read_json(os.path.join(directory, f'seed_{seed}', 'best.json')), seed


def resolve_controllers(config, base=None):
    """Return {name: (genome or None for the rules, a description)}; paths from `base`."""
    resolved = {}
    for name, controller in config['controllers'].items():
        kind = controller['kind']
        if kind == 'rules':
            resolved[name] = (None, 'arm (d): the shadowing rules')
        elif kind == 'fuzzy_rl_only':
            resolved[name] = (baselines.fuzzy_rl_only_genome(),
                              'arm (c): the Fuzzy-RL pursuit system alone, speed rule')
        elif kind == 'arm':
            document, seed = _arm_genome(os.path.join(base or '', controller['results']),
                                         controller['arm'])
            resolved[name] = (genomes.validate(genomes.without_provenance(document)),
                              f"{controller['arm']} seed {seed}: its best.json")
        else:
            path = example_genome_path() if kind == 'example' else \
                os.path.join(base or '', controller['path'])
            description = "the paper's example genome (pursuit and wall avoidance)" \
                if kind == 'example' else controller['path']
            resolved[name] = (genomes.without_provenance(genomes.load(path)), description)
    return resolved


def example_genome_path():
    """Return the shipped example genome (pursuit with wall avoidance, the paper's nodes)."""
    from ament_index_python.packages import get_package_share_directory
    return os.path.join(get_package_share_directory('fgnp_controller'), 'examples',
                        'example_pursuit_avoid.json')


def run(config, evaluator, results, base=None, progress=print):
    """Play every controller in every variant; write the files; return the document."""
    episodes_config = config['episodes']
    episodes = episodes_for(episodes_config['seed'], TEST_STREAM, 0, episodes_config['count'],
                            episodes_config['steps'])
    controllers = resolve_controllers(config, base)
    rows = []
    for index, (variant, settings_of_variant) in enumerate(config['variants'].items(), start=1):
        test_mode, world = _split_variant(settings_of_variant)
        keys = {key: test_mode.pop(key) for key in GENOME_KEYS if key in test_mode}
        mode = TestMode.from_mapping({**episodes_config, **test_mode})
        settings = EvaluationSettings(world=dict(world), learn=mode.learn,
                                      epsilon=float(mode.epsilon))
        names = [name for name, (genome, _) in controllers.items() if genome is not None]
        played = [_with_genome_keys(controllers[n][0], keys) for n in names]
        scores = dict(zip(names, evaluator.evaluate(played, episodes, settings)))
        for name, (genome, _) in controllers.items():
            if genome is None:
                scores[name] = mean_score(play_controller(baselines.RuleController(),
                                                          episodes, settings))
        for name in controllers:
            rows.append({'variant': variant, 'controller': name, **score_dict(scores[name])})
        progress(f"[{index}/{len(config['variants'])}] {variant}: " + ', '.join(
            f'{name} {scores[name].fitness:.0f}' for name in controllers))
    document = {'name': config['name'], 'episodes': dict(episodes_config),
                'controllers': {name: description
                                for name, (_, description) in controllers.items()},
                'variants': copy.deepcopy(config['variants']), 'rows': rows}
    os.makedirs(results, exist_ok=True)
    write_json_atomic(os.path.join(results, 'sensitivity.json'), document)
    write_text_atomic(os.path.join(results, 'sensitivity.md'), markdown(document))
    return document


def _setting(variant):
    test_mode, world = _split_variant(variant)
    text = ', '.join(f'{key} = {value}' for key, value in world.items()) or 'the default world'
    if test_mode:
        text += '; test mode ' + ', '.join(
            f"{key} = {'[' + ', '.join(value) + ']' if isinstance(value, list) else value}"
            for key, value in test_mode.items())
    return text


def markdown(document):
    """Return the tables of a sensitivity document as Markdown."""
    names = list(document['controllers'])
    cells = {(row['variant'], row['controller']): row for row in document['rows']}
    episodes = document['episodes']
    mode = TestMode.from_mapping(episodes)
    lines = [f"# Sensitivity to the world: {document['name']}", '',
             f"{episodes['count']} episodes of {episodes['steps']} steps per cell (seed "
             f"{episodes['seed']}), the same in every variant; GNP controllers in test mode "
             f'(learning online: {mode.learn}, epsilon {mode.epsilon}) unless a variant sets '
             'learn, epsilon, online_learning, frozen_types or stop_at_goal. Wall-contact '
             'steps are summed over the episodes, the other figures are means per episode.',
             '',
             '## Controllers', '']
    lines += [f'- `{name}`: {description}' for name, description in
              document['controllers'].items()]
    for key, title, fmt in FIGURES:
        lines += ['', f'## {title[0].upper()}{title[1:]}', '',
                  '| variant | setting | ' + ' | '.join(f'`{n}`' for n in names) + ' |',
                  '| --- | --- | ' + ' | '.join('---:' for _ in names) + ' |']
        for variant, world in document['variants'].items():
            values = []
            for name in names:
                value = cells[(variant, name)][key]
                values.append(fmt.format(value) if math.isfinite(value) else '-')
            lines.append(f'| {variant} | {_setting(world)} | ' + ' | '.join(values) + ' |')
    return '\n'.join(lines) + '\n'
