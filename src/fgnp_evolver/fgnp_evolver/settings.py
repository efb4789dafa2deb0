"""
The typed settings of an evolution run, read once from its validated config.

`RunSettings.from_config(config)` reads a mapping that `fgnp_evolver.config.validate`
accepted; a setting the mapping lacks takes the schema's `default`
(`fgnp_evolver.config.SCHEMA`), the one place a default is written; Algorithm 1's thresholds
take `FitnessConfig`'s, the world `WorldConfig`'s. The loop, the optimizers, the run
directory and the backends read these, never the mapping. The mapping itself is kept as given
(`RunSettings.config`): it is what config.yaml, the checkpoint and the provenance hash record,
so a default that is written nowhere in a config never changes its hash.
"""

import copy
from dataclasses import dataclass, field, fields

from fgnp_controller.genome import DEFAULT_JUDGEMENT_SETS

from .config import config_hash, load_config, merge, SCHEMA, TEST_MODE_PROPERTIES, validate
from .evaluation import EvaluationSettings
from .fitness import FitnessConfig


def _schema_node(path):
    node = SCHEMA
    for key in path:
        node = node['properties'][key]
    return node


def _default(*path, schema=None):
    # The dataclass field of a setting whose default is the schema's.
    node = _schema_node(path) if schema is None else schema
    value = node['default']
    if isinstance(value, (dict, list)):
        return field(default_factory=lambda: copy.deepcopy(value))
    return field(default=value)


def _read(cls, mapping):
    # A section's dataclass from its mapping: a given value, else the field's default.
    return cls(**{item.name: mapping[item.name] for item in fields(cls)
                  if item.name in mapping})


@dataclass(frozen=True)
class TestMode:
    """The controller's test mode: epsilon-greedy with online learning, as in the paper."""

    learn: bool = _default(schema=TEST_MODE_PROPERTIES['learn'])
    epsilon: float = _default(schema=TEST_MODE_PROPERTIES['epsilon'])  # per fired rule

    @classmethod
    def from_mapping(cls, mapping):
        """Read `learn` and `epsilon` of a mapping (a test or held-out section)."""
        return _read(cls, mapping)


@dataclass(frozen=True)
class Selection:
    """Algorithm 2's parent selection, and the order of a generation's individuals."""

    tournament_size: int = _default('selection', 'tournament_size')
    contacts_first: bool = _default('selection', 'contacts_first')  # the pick's order
    # Standard deviations of the episodes' fitnesses taken off their mean.
    spread_penalty: float = _default('selection', 'spread_penalty')
    # The top that play more episodes every generation, and how many (0: none).
    resample_top: int = _default('selection', 'resample_top')
    resample_episodes: int = _default('selection', 'resample_episodes')

    def key(self, score):
        """Return what ranks a scored individual (an EpisodeScore): larger is better."""
        fitness = score.fitness
        if self.spread_penalty:
            fitness -= self.spread_penalty * score.fitness_spread
        if self.contacts_first:
            return (score.wall_contacts == 0, fitness)
        return fitness


@dataclass(frozen=True)
class HillClimbing:
    """Algorithm 2's hill climbing of the top elites (counts of generations, evaluations)."""

    top: int = _default('hill_climbing', 'top')  # elites it improves
    every: int = _default('hill_climbing', 'every')  # generations between two rounds
    stagnation: int = _default('hill_climbing', 'stagnation')  # generations without progress
    budget: int = _default('hill_climbing', 'budget')  # evaluations per elite per round

    def due(self, generation, stagnant):
        """Return whether generation `generation` (from 0) climbs, `stagnant` after a best."""
        return bool(self.top and self.budget and (
            (self.every and (generation + 1) % self.every == 0) or
            (self.stagnation and stagnant >= self.stagnation)))


@dataclass(frozen=True)
class GenomeSettings:
    """The node set of random genomes and the settings every genome of the run carries."""

    instances: dict = _default('genome', 'instances')  # node type -> count
    time_range: tuple = _default('genome', 'time_range')  # processing times, control steps
    fuzzy_rl_model: str = _default('genome', 'fuzzy_rl_model')
    judgement_sets: dict = _default('genome', 'judgement_sets')  # type -> fuzzy sets (m, rad)
    steering_gain: float = _default('genome', 'steering_gain')  # 1/s
    idle: str = _default('genome', 'idle')  # keep, stop or repeat: a step no node commands
    idle_wait: int | None = _default('genome', 'idle_wait')  # steps a standstill lasts at most
    idle_after_wait: str = _default('genome', 'idle_after_wait')  # keep or repeat, after it
    online_learning: str = _default('genome', 'online_learning')  # everywhere or where_seen
    behaviour_models: dict = _default('genome', 'behaviour_models')  # type -> installed model
    stop_at_goal: tuple = _default('genome', 'stop_at_goal')  # types standing still past it

    def __post_init__(self):
        """Keep the time range as a pair and the stopping types as a tuple."""
        object.__setattr__(self, 'time_range', tuple(self.time_range))
        object.__setattr__(self, 'stop_at_goal', tuple(self.stop_at_goal))


@dataclass(frozen=True)
class Validation:
    """Fixed episodes that pick best.json (fgnp_evolver.evolution)."""

    top: int = _default('validation', 'top')  # individuals that play them every generation
    episodes: int = _default('validation', 'episodes')
    finalists: int = _default('validation', 'finalists')  # kept for the final pick
    pick_episodes: int = _default('validation', 'pick_episodes')  # the final pick's
    pick_mode: str = _default('validation', 'pick_mode')  # test or training
    mode: str = _default('validation', 'mode')  # the validation episodes': training or test


@dataclass(frozen=True)
class TestSettings:
    """The held-out test after the run: best.json and the top elites."""

    elites: int = _default('test', 'elites')
    episodes: int = _default('test', 'episodes')
    mode: TestMode = field(default_factory=TestMode)


@dataclass(frozen=True)
class Restarts:
    """Evolutions of a run until one's final pick meets the bar (fgnp_evolver.restarts)."""

    runs: int = _default('restarts', 'runs')  # at most this many; 1: one evolution


@dataclass(frozen=True)
class RosSettings:
    """The ros backend's worker pairs and time-outs (s)."""

    workers: int = _default('ros', 'workers')
    episode_timeout: float = _default('ros', 'episode_timeout')  # s without the last state
    stall_timeout: float = _default('ros', 'stall_timeout')  # s without a step mid-episode
    # Re-runs of an episode before the run fails (learning online: of a genome's episodes,
    # which a failure replays from the first).
    max_reruns: int = _default('ros', 'max_reruns')


@dataclass(frozen=True)
class ClusterSettings:
    """The cluster backend: a Dask scheduler, or a local cluster of `workers`."""

    address: str = _default('cluster', 'address')  # empty: a local cluster
    workers: int = _default('cluster', 'workers')


@dataclass(frozen=True)
class CmaesSettings:
    """Arm (e)'s CMA-ES."""

    sigma: float = _default('cmaes', 'sigma')  # initial step size of the weights


@dataclass(frozen=True)
class RunSettings:
    """Every setting of one evolution run; `config` is the mapping they were read from."""

    config: dict
    seed: int
    generations: int
    population: int
    episodes: int  # per individual per generation
    steps: int  # control steps per episode
    selection: Selection
    mutation_probability: float  # per connection gene
    crossover_probability: float  # per node
    hill_climbing: HillClimbing
    genome: GenomeSettings
    world: dict  # WorldConfig settings that differ from its defaults
    fitness: FitnessConfig
    validation: Validation | None  # None: no validation
    test: TestSettings
    backend: str
    workers: int  # local processes; 0: one per core
    ros: RosSettings
    cluster: ClusterSettings
    optimizer: str
    cmaes: CmaesSettings
    restarts: Restarts

    @classmethod
    def from_config(cls, config, source='config'):
        """Validate a config mapping (ConfigError naming `source`) and read its settings."""
        config = validate(config, source)
        test = config.get('test', {})
        return cls(
            config=config, **{key: config[key] for key in SCHEMA['required']},
            **{key: config.get(key, _top_default(key)) for key in _SCALARS},
            **{key: _read(kind, config.get(key, {})) for key, kind in _SECTIONS.items()},
            world=dict(config.get('world', _top_default('world'))),
            fitness=FitnessConfig(**config.get('fitness', {})),
            validation=_read(Validation, config['validation'])
            if 'validation' in config else None,
            test=TestSettings(**{k: test[k] for k in ('elites', 'episodes') if k in test},
                              mode=TestMode.from_mapping(test)))

    def restart(self, index, seed):
        """
        Return the settings of evolution `index` of this run: one evolution with `seed`.

        Its config is this one without `restarts` and with that seed, so evolution 0 of a run
        whose seed is `seed` is the same run, file for file, as that run without restarts.
        """
        config = {key: value for key, value in self.config.items() if key != 'restarts'}
        return RunSettings.from_config(dict(config, seed=seed),
                                       f'evolution {index} of the run of seed {self.seed}')

    def changed(self, changes, source='config'):
        """Return the settings of this config with `changes` merged in (validated again)."""
        return RunSettings.from_config(merge(self.config, changes), source)

    @property
    def config_hash(self):
        """Return the short sha256 of the config mapping (provenance)."""
        return config_hash(self.config)

    def evaluation(self, test=False):
        """Return the EvaluationSettings of training, or of the held-out test."""
        if test:
            return EvaluationSettings(fitness=self.fitness, world=dict(self.world),
                                      learn=self.test.mode.learn,
                                      epsilon=self.test.mode.epsilon)
        return EvaluationSettings(fitness=self.fitness, world=dict(self.world))

    def genome_settings(self):
        """Return the keyword settings every random genome of the run carries."""
        return {'model': self.genome.fuzzy_rl_model,
                'steering_gain': self.genome.steering_gain, 'idle': self.genome.idle,
                'idle_wait': self.genome.idle_wait,
                'idle_after_wait': self.genome.idle_after_wait,
                'online_learning': self.genome.online_learning,
                'behaviour_models': dict(self.genome.behaviour_models),
                'stop_at_goal': tuple(self.genome.stop_at_goal),
                'speed_levels': self.fitness.speed_levels,
                'speed_thresholds': self.fitness.ball_distances,
                'judgement_sets': dict(DEFAULT_JUDGEMENT_SETS, **self.genome.judgement_sets)}


def shared_settings(experiment):
    """
    Return the RunSettings the runs of an experiment share.

    The shipped config under the experiment's `evolve` overrides, which every arm's runs
    take last (an arm's node set or optimizer, and the seed, aside).
    """
    return RunSettings.from_config(merge(load_config(), experiment.get('evolve', {})),
                                   "the experiment's evolve settings")


# The top-level settings of one value, and the sections read into their dataclass.
_SCALARS = ('mutation_probability', 'crossover_probability', 'backend', 'workers',
            'optimizer')
_SECTIONS = {'selection': Selection, 'hill_climbing': HillClimbing, 'genome': GenomeSettings,
             'ros': RosSettings, 'cluster': ClusterSettings, 'cmaes': CmaesSettings,
             'restarts': Restarts}


def _top_default(key):
    return copy.deepcopy(_schema_node((key,))['default'])
