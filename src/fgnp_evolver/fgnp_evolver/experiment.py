"""
An experiment (`ros2 run fgnp_evolver experiment --config paper.yaml`): arms x seeds, one table.

For every evolving arm and seed: an evolution (the local backend), then its best individual
on the experiment's held-out episodes; the fixed arms (the Fuzzy-RL pursuit system alone, the
hand-written rules) play the same episodes. Writes a results directory of small files:

    <arm>/seed_<k>/history.csv, best.json, held_out.json     per run
    <arm>/held_out.json                                       fixed arms
    summary.json, summary.md     per arm: mean, std, min, max over seeds; the claims; tests
    curves.png                   per arm, the mean over seeds of each generation's best and mean
    best_trajectory.png, best_graph.png, best.json, showcase_bag/   the best run (held out,
                                 no wall contact first) of the `showcase` arm (default: the
                                 first evolving arm)

The work directories (checkpoints) live under `runs/experiments/<name>`; rerunning the
command skips finished runs and resumes unfinished ones (a run finished under an older
protocol, whose held_out.json has no `pick`, is run again). No file in the results directory
holds a wall-clock time, so the same seeds regenerate it identically.
"""

import os
import shutil

from fgnp_controller import genome as genomes
from fgnp_controller.jsonio import read_json, write_json_atomic, write_text_atomic

from . import baselines
from .config import (ConfigError, default_config_path, FILE_NAME_PATTERN, load_config, merge,
                     overlay, path_text, read_config_document, read_yaml_mapping,
                     shipped_config_path)
from .evaluation import episodes_for, EvaluationSettings, play_controller, TEST_STREAM
from .evolution import chosen, evolve, expected_pick_mode, Reporter, score_dict
from .experiment_summary import (aggregate, convergence_generation, mean_generation_best,
                                 showcase_seed, summary_markdown)
from .fitness import FitnessConfig, mean_score
from .restarts import (chosen_row, evolution_directory, evolve_until_bar,
                       remove_later_evolutions, write_restarts)
from .run_directory import history_without_time, RunDirectoryReporter, start_or_resume
from .settings import RunSettings, TestMode

KINDS = ('evolve', 'fuzzy_rl_only', 'rules')


_NAME = {'type': 'string', 'pattern': '^[A-Za-z0-9][A-Za-z0-9_-]{0,63}$'}
_FILE = {'type': 'string', 'pattern': FILE_NAME_PATTERN}
_SEED = {'type': 'integer', 'minimum': 0, 'maximum': 2 ** 63 - 1}
EXPERIMENT_SCHEMA = {
    'type': 'object', 'additionalProperties': False,
    'required': ['name', 'seeds', 'held_out', 'arms'],
    'properties': {
        'name': _NAME,
        'seeds': {'type': 'array', 'items': _SEED, 'minItems': 1, 'maxItems': 1000,
                  'uniqueItems': True},
        'evolve': {'type': 'object'},
        'held_out': {'type': 'object', 'additionalProperties': False,
                     'required': ['seed', 'episodes', 'steps'], 'properties': {
                         'seed': _SEED,
                         'episodes': {'type': 'integer', 'minimum': 1, 'maximum': 10000},
                         'steps': {'type': 'integer', 'minimum': 1, 'maximum': 100000},
                         'learn': {'type': 'boolean'},
                         'epsilon': {'type': 'number', 'minimum': 0, 'maximum': 1}}},
        'showcase': _NAME,
        'arms': {'type': 'object', 'minProperties': 1, 'maxProperties': 100,
                 'propertyNames': _NAME, 'additionalProperties': {
                     'type': 'object', 'additionalProperties': False, 'required': ['kind'],
                     'properties': {'kind': {'enum': list(KINDS)}, 'genome': _FILE,
                                    'config': _FILE}}},
    },
}


def load_experiment(path):
    """
    Read and check an experiment config and every file it names; raise ConfigError.

    Safe, bounded, alias-free YAML without duplicate keys, a schema (names that are plain
    file names, unique seeds, bounded episode counts), then every evolving arm's run config
    for every seed is built and checked, before any arm runs.
    """
    import jsonschema
    from fgnp_controller.jsonio import schema_message
    config = read_yaml_mapping(path)
    error = jsonschema.exceptions.best_match(
        jsonschema.Draft202012Validator(EXPERIMENT_SCHEMA).iter_errors(config))
    if error is not None:
        raise ConfigError(f'{path}: {path_text(error.absolute_path)}: '
                          f'{schema_message(error)}')
    for name, arm in config['arms'].items():
        if arm['kind'] == 'evolve' and 'genome' not in arm and 'config' not in arm:
            raise ConfigError(f'{path}: arms.{name}: an evolving arm names a genome or a '
                              'config')
        if arm['kind'] != 'evolve' and ('genome' in arm or 'config' in arm):
            raise ConfigError(f"{path}: arms.{name}: a {arm['kind']} arm takes no genome "
                              'or config')
        if 'config' in arm and not os.path.isfile(shipped_config_path(arm['config'])):
            raise ConfigError(f'{path}: arms.{name}.config: no shipped evolve config '
                              f"{arm['config']!r} in {os.path.dirname(default_config_path())}")
    evolving = [name for name, arm in config['arms'].items() if arm['kind'] == 'evolve']
    if 'showcase' in config and config['showcase'] not in evolving:
        raise ConfigError(f'{path}: showcase must name an evolving arm '
                          f"({', '.join(evolving) or 'there is none'})")
    for name in evolving:
        for seed in config['seeds']:
            try:
                run_config(config, config['arms'][name], seed)
            except ConfigError as error:
                raise ConfigError(f'{path}: arms.{name}: {error}') from None
    return config


GENOME_CONFIG_SCHEMA = {
    'type': 'object', 'additionalProperties': False, 'required': ['instances'],
    'properties': {'instances': {'type': 'object'}, 'time_range': {'type': 'array'},
                   'fuzzy_rl_model': {'type': 'string'}},
}


def _genome_config(name):
    # A shipped genome config of fgnp_controller (config/<name>), read like every config.
    import jsonschema
    from ament_index_python.packages import get_package_share_directory
    from fgnp_controller.jsonio import schema_message
    path = os.path.join(get_package_share_directory('fgnp_controller'), 'config', name)
    if not os.path.isfile(path):
        raise ConfigError(f'genome {name!r}: no shipped genome config in {os.path.dirname(path)}')
    document = read_yaml_mapping(path)
    error = jsonschema.exceptions.best_match(
        jsonschema.Draft202012Validator(GENOME_CONFIG_SCHEMA).iter_errors(document))
    if error is not None:
        raise ConfigError(f'{path}: {schema_message(error)}')
    return document


def run_config(experiment, arm, seed):
    """Return the RunSettings of one run of an evolving arm."""
    config = load_config()
    if 'genome' in arm:
        genome = _genome_config(arm['genome'])
        config = merge(config, {'genome': {
            'instances': genome['instances'], 'time_range': genome['time_range'],
            'fuzzy_rl_model': genome.get('fuzzy_rl_model', genomes.DEFAULT_MODEL)}})
        config['genome']['instances'] = genome['instances']  # replace, do not merge types
    if 'config' in arm:
        # A variant: a shipped partial evolve config on top (its node set, or another
        # optimizer).
        config = overlay(config, read_config_document(shipped_config_path(arm['config'])))
    # The experiment's overrides last: they hold for every arm (a tiny experiment's sizes).
    config = merge(merge(config, experiment.get('evolve', {})), {'seed': seed})
    return RunSettings.from_config(
        config, f"arm {arm.get('genome', arm.get('config'))}, seed {seed}")


def held_out_settings(experiment, fitness=None):
    """Return (episodes, settings) of the experiment's held-out test."""
    held = experiment['held_out']
    episodes = episodes_for(held['seed'], TEST_STREAM, 0, held['episodes'], held['steps'])
    mode = TestMode.from_mapping(held)
    settings = EvaluationSettings(fitness=fitness or FitnessConfig(), learn=mode.learn,
                                  epsilon=mode.epsilon)
    return episodes, settings


class RunProgress(Reporter):
    """One line per generation of one run, placed in the whole experiment."""

    def __init__(self, progress, index, total):
        """Print through `progress`; the run is `index` of `total`."""
        self.progress = progress
        self.prefix = f'[{index}/{total}]'
        self.done_runs = index - 1
        self.total = total

    def generation(self, settings, state, row):
        """Say the generation, its best, and how much of the experiment is done."""
        generations = settings.generations
        share = (self.done_runs + (row['generation'] + 1) / generations) / self.total
        self.progress(f"{self.prefix} generation {row['generation'] + 1}/{generations}: best "
                      f"{row['best_fitness']:.1f}, mean {row['mean_fitness']:.1f}; experiment "
                      f'{100 * share:.0f} % done')


class Experiment:
    """One experiment: its config, work and results directories, and an evaluator."""

    def __init__(self, config, results, work, evaluator, progress=print):
        """Keep where everything goes."""
        self.config = config
        self.results = results
        self.work = work
        self.evaluator = evaluator
        self.progress = progress

    def run_arm_seed(self, name, arm, seed, index, total):
        """Evolve one run (or resume it, or skip it when done); return its summary."""
        out = os.path.join(self.results, name, f'seed_{seed}')
        summary_path = os.path.join(out, 'held_out.json')
        settings = run_config(self.config, arm, seed)
        if os.path.isfile(summary_path):
            done = read_json(summary_path)
            # A summary written before the pick had a mode was picked in training mode.
            mode = done.get('pick_mode', 'training' if done.get('pick') else None)
            if 'pick' in done and mode == expected_pick_mode(settings):
                self.progress(f'[{index}/{total}] {name} seed {seed}: done before')
                return done
            # Finished before best.json was picked on its own episodes, or in this mode:
            # run it again (from a finished checkpoint, only the pick and the test).
            self.progress(f'[{index}/{total}] {name} seed {seed}: done under an older '
                          f"protocol ({'picked in training mode' if 'pick' in done else 'no pick'}"
                          '), running it again')
        work = os.path.join(self.work, name, f'seed_{seed}')
        label = f'[{index}/{total}] {name} seed {seed}'
        restarts = None
        if settings.restarts.runs == 1:
            # `restarts: {runs: 1}` written out is the run without restarts, config and all.
            settings = settings.restart(0, seed)
            state = self.evolve_in(work, settings, label, index, total)
        else:
            states = {}

            def evolve_one(k, evolution):
                states[k] = self.evolve_in(
                    evolution_directory(work, k), evolution,
                    f'{label}, evolution {k} ({k + 1} of at most {settings.restarts.runs})',
                    index, total)
                return states[k]
            restarts = evolve_until_bar(settings, evolve_one)
            remove_later_evolutions(work, len(restarts))
            k = chosen_row(restarts)['evolution']
            state, work = states[k], evolution_directory(work, k)
        best = read_json(os.path.join(work, 'best.json'))
        genome = genomes.without_provenance(best)
        episodes, held_out = held_out_settings(self.config, settings.fitness)
        score = self.evaluator.evaluate([genome], episodes, held_out)[0]
        history = [row['best_ever_fitness'] for row in state.history]
        picked = chosen(state)
        summary = {'arm': name, 'seed': seed, 'training_best_fitness': picked['fitness'],
                   'training_best_generation': picked['generation'],
                   'validation_fitness': picked.get('validation'),
                   'validation_wall_contacts': picked.get('validation_wall_contacts'),
                   'pick': picked.get('pick'), 'pick_mode': state.pick_mode,
                   'convergence_generation': convergence_generation(history),
                   'held_out': score_dict(score), 'held_out_episodes': len(episodes),
                   'evaluations': state.evaluations}
        os.makedirs(out, exist_ok=True)
        if restarts is not None:
            # The run's evaluations are every evolution's; restarts.csv says which it chose.
            summary.update(restarts=restarts,
                           evaluations=sum(row['evaluations'] for row in restarts))
            write_restarts(os.path.join(out, 'restarts.csv'), restarts)
        write_text_atomic(os.path.join(out, 'history.csv'),
                          history_without_time(os.path.join(work, 'history.csv')))
        write_json_atomic(os.path.join(out, 'best.json'), best)
        write_json_atomic(summary_path, summary)  # last: it marks the run as done
        return summary

    def evolve_in(self, work, settings, label, index, total):
        """Evolve one evolution in `work` (or resume it, or read it when finished)."""
        # An experiment's run goes on only with its own config, to the letter.
        state = start_or_resume(work, settings, may_change=())
        self.progress(f'{label}: evolving '
                      f'{settings.generations - (state.generation if state else 0)} '
                      'generations')
        return evolve(settings, self.evaluator, state,
                      [RunDirectoryReporter(work), RunProgress(self.progress, index, total)])

    def run_fixed_arm(self, name, arm):
        """Play a fixed arm on the held-out episodes; return its summary."""
        path = os.path.join(self.results, name, 'held_out.json')
        if os.path.isfile(path):
            return read_json(path)
        episodes, settings = held_out_settings(self.config)
        if arm['kind'] == 'fuzzy_rl_only':
            genome = baselines.fuzzy_rl_only_genome()
            score = self.evaluator.evaluate([genome], episodes, settings)[0]
            write_json_atomic(os.path.join(self.results, name, 'genome.json'), genome)
        else:
            score = mean_score(play_controller(baselines.RuleController(), episodes,
                                               settings))
        summary = {'arm': name, 'held_out': score_dict(score),
                   'held_out_episodes': len(episodes)}
        write_json_atomic(path, summary)
        return summary

    def run(self):
        """Run every arm; write the aggregate files; return the summary document."""
        arms = self.config['arms']
        evolving = [(n, a) for n, a in arms.items() if a['kind'] == 'evolve']
        total = len(evolving) * len(self.config['seeds'])
        runs = {name: [] for name, _ in evolving}
        index = 0
        # Seed by seed, every arm: an unfinished experiment has every arm at its first seeds.
        for seed in self.config['seeds']:
            for name, arm in evolving:
                index += 1
                summary = self.run_arm_seed(name, arm, seed, index, total)
                history = os.path.join(self.results, name, f'seed_{seed}', 'history.csv')
                summary['training_mean_generation_best'] = mean_generation_best(history)
                runs[name].append(summary)
        fixed = {name: self.run_fixed_arm(name, arm) for name, arm in arms.items()
                 if arm['kind'] != 'evolve'}
        summary = aggregate(self.config, runs, fixed)
        write_json_atomic(os.path.join(self.results, 'summary.json'), summary)
        write_text_atomic(os.path.join(self.results, 'summary.md'), summary_markdown(summary))
        self.pictures(runs)
        return summary

    def pictures(self, runs):
        """Write the curves, and the best run's trajectory, graph, genome and bag."""
        from .figures import arms_figure
        import matplotlib.pyplot as plt
        if not runs:
            return
        fig = arms_figure({name: [os.path.join(self.results, name, f'seed_{s}', 'history.csv')
                                  for s in self.config['seeds']] for name in runs})
        fig.savefig(os.path.join(self.results, 'curves.png'), dpi=110)
        plt.close(fig)
        arm = self.config.get('showcase', next(iter(runs)))
        self.showcase(arm, showcase_seed(runs[arm]))

    def showcase(self, arm, seed):
        """Copy the best genome and draw and record its first held-out episode."""
        from .figures import genome_figure, node_entries, trajectory_figure
        from .recording import record_episodes
        import matplotlib.pyplot as plt
        best = read_json(os.path.join(self.results, arm, f'seed_{seed}', 'best.json'))
        write_json_atomic(os.path.join(self.results, 'best.json'), best)
        genome = genomes.without_provenance(best)
        episodes, settings = held_out_settings(self.config)
        bag = os.path.join(self.results, 'showcase_bag')
        if os.path.exists(bag):
            shutil.rmtree(bag)
        states, score, active = record_episodes(bag, genome, episodes[:1], settings)[0]
        fig = trajectory_figure(states, score, title=f'{arm}, seed {seed}: held-out episode 0')
        fig.savefig(os.path.join(self.results, 'best_trajectory.png'), dpi=110)
        plt.close(fig)
        visits = node_entries([node_id for node_id, _ in active])
        fig = genome_figure(genome, visits, title=f'{arm}, seed {seed}: nodes that ran in '
                            'held-out episode 0')
        fig.savefig(os.path.join(self.results, 'best_graph.png'), dpi=110)
        plt.close(fig)
