"""
`ros2 run fgnp_evolver experiment --config paper.yaml`: several arms, several seeds, one table.

For every evolving arm and seed: an evolution (the local backend), then its best individual
on the experiment's held-out episodes; the fixed arms (the Fuzzy-RL pursuit system alone, the
hand-written rules) play the same episodes. Writes a results directory of small files:

    <arm>/seed_<k>/history.csv, best.json, held_out.json     per run
    <arm>/held_out.json                                       fixed arms
    summary.json, summary.md     per arm: mean, std, min, max over seeds; the claims; tests
    curves.png                   per arm, the mean over seeds of each generation's best and mean
    best_trajectory.png, best_graph.png, best.json, showcase_bag/   the best run of arm (a)

The work directories (checkpoints) live under `runs/experiments/<name>`; rerunning the
command skips finished runs and resumes unfinished ones. No file in the results directory
holds a wall-clock time, so the same seeds regenerate it identically.
"""

import argparse
import copy
import csv
import io
import os
import shutil
import sys
import time

from fgnp_controller import genome as genomes
from fgnp_controller.jsonio import read_json, write_json_atomic, write_text_atomic
import numpy as np
import yaml

from . import baselines
from .config import (ConfigError, default_config_path, load_config, merge, read_yaml_mapping,
                     shipped_config_path, validate)
from .evaluation import episodes_for, EvaluationSettings, play_controller, TEST_STREAM
from .evaluation.local import LocalEvaluator
from .fitness import BEHAVIOUR_FIGURES, FitnessConfig, mean_score
from .outputs import load_checkpoint, prepare, RunDirectoryReporter
from .run import evolve, Reporter, score_dict
from .signals import interrupt_on_sigterm, INTERRUPTED

KINDS = ('evolve', 'fuzzy_rl_only', 'rules')


def load_experiment(path):
    """Read and check an experiment config (safe YAML); raise ConfigError."""
    config = read_yaml_mapping(path)
    for key in ('name', 'seeds', 'held_out', 'arms'):
        if key not in config:
            raise ConfigError(f'{path}: missing {key}')
    seeds = config['seeds']
    if not isinstance(seeds, list) or not seeds or not all(
            isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in seeds):
        raise ConfigError(f'{path}: seeds must be a list of non-negative integers')
    if not isinstance(config['arms'], dict) or not config['arms']:
        raise ConfigError(f'{path}: arms must name at least one arm')
    for name, arm in config['arms'].items():
        if not isinstance(arm, dict) or arm.get('kind') not in KINDS:
            raise ConfigError(f'{path}: arms.{name}.kind must be one of {", ".join(KINDS)}')
        if 'config' in arm and not os.path.isfile(shipped_config_path(arm['config'])):
            raise ConfigError(f'{path}: arms.{name}.config: no shipped evolve config '
                              f"{arm['config']!r} in {os.path.dirname(default_config_path())}")
    held = config['held_out']
    for key in ('seed', 'episodes', 'steps'):
        if not isinstance(held.get(key), int) or held[key] < (0 if key == 'seed' else 1):
            raise ConfigError(f'{path}: held_out.{key} must be a positive integer')
    if not isinstance(config.get('evolve', {}), dict):
        raise ConfigError(f'{path}: evolve must be a mapping of evolve.yaml keys')
    return config


def _genome_config(name):
    from ament_index_python.packages import get_package_share_directory
    path = os.path.join(get_package_share_directory('fgnp_controller'), 'config', name)
    with open(path) as stream:
        return yaml.safe_load(stream)


def run_config(experiment, arm, seed):
    """Return the evolve config of one run of an evolving arm."""
    genome = _genome_config(arm['genome'])
    config = merge(load_config(), experiment.get('evolve', {}))
    config = merge(config, {'seed': seed, 'genome': {
        'instances': genome['instances'], 'time_range': genome['time_range'],
        'fuzzy_rl_model': genome.get('fuzzy_rl_model', genomes.DEFAULT_MODEL)}})
    config['genome']['instances'] = genome['instances']  # replace, do not merge the types
    if 'config' in arm:
        # A variant: a shipped partial evolve config on top (its node types are added).
        config = merge(config, read_yaml_mapping(shipped_config_path(arm['config'])))
    return validate(config, f"arm {arm['genome']}, seed {seed}")


def held_out_settings(experiment, fitness=None):
    """Return (episodes, settings) of the experiment's held-out test."""
    held = experiment['held_out']
    episodes = episodes_for(held['seed'], TEST_STREAM, 0, held['episodes'], held['steps'])
    settings = EvaluationSettings(fitness=fitness or FitnessConfig(),
                                  learn=held.get('learn', True),
                                  epsilon=held.get('epsilon', 0.05))
    return episodes, settings


def history_without_time(path):
    """Return a history.csv's text without its wall-clock column."""
    with open(path) as stream:
        rows = list(csv.DictReader(stream))
    fields = [f for f in rows[0] if f != 'elapsed_s']
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=fields, lineterminator='\n',
                            extrasaction='ignore')
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def mean_generation_best(path):
    """Return the mean over generations of each generation's best training fitness."""
    with open(path, newline='') as stream:
        return float(np.mean([float(row['best_fitness']) for row in csv.DictReader(stream)]))


def convergence_generation(best_ever):
    """Return the first generation whose best-so-far reaches 95 % of the final best."""
    final = best_ever[-1]
    target = 0.95 * final if final >= 0 else final * 1.05
    return next(g for g, value in enumerate(best_ever) if value >= target)


class RunProgress(Reporter):
    """One line per generation of one run, placed in the whole experiment."""

    def __init__(self, progress, index, total):
        """Print through `progress`; the run is `index` of `total`."""
        self.progress = progress
        self.prefix = f'[{index}/{total}]'
        self.done_runs = index - 1
        self.total = total

    def generation(self, config, state, row):
        """Say the generation, its best, and how much of the experiment is done."""
        generations = config['generations']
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
        if os.path.isfile(summary_path):
            self.progress(f'[{index}/{total}] {name} seed {seed}: done before')
            return read_json(summary_path)
        config = run_config(self.config, arm, seed)
        work = os.path.join(self.work, name, f'seed_{seed}')
        state = None
        if os.path.isfile(os.path.join(work, 'checkpoint.json')):
            saved, state = load_checkpoint(work)
            if saved != config:
                raise ConfigError(f'{work} was started with another config; remove it')
        else:
            prepare(work, force=True)
        self.progress(f'[{index}/{total}] {name} seed {seed}: evolving '
                      f"{config['generations'] - (state.generation if state else 0)} "
                      'generations')
        state = evolve(config, self.evaluator, state,
                       [RunDirectoryReporter(work), RunProgress(self.progress, index, total)])
        best = read_json(os.path.join(work, 'best.json'))
        genome = genomes.without_provenance(best)
        episodes, settings = held_out_settings(self.config, FitnessConfig(**config['fitness']))
        score = self.evaluator.evaluate([genome], episodes, settings)[0]
        history = [row['best_ever_fitness'] for row in state.history]
        summary = {'arm': name, 'seed': seed, 'training_best_fitness': state.best['fitness'],
                   'training_best_generation': state.best['generation'],
                   'convergence_generation': convergence_generation(history),
                   'held_out': score_dict(score), 'held_out_episodes': len(episodes),
                   'evaluations': state.evaluations}
        os.makedirs(out, exist_ok=True)
        write_text_atomic(os.path.join(out, 'history.csv'),
                          history_without_time(os.path.join(work, 'history.csv')))
        write_json_atomic(os.path.join(out, 'best.json'), best)
        write_json_atomic(summary_path, summary)  # last: it marks the run as done
        return summary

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
        from .plots import arms_figure
        import matplotlib.pyplot as plt
        if not runs:
            return
        fig = arms_figure({name: [os.path.join(self.results, name, f'seed_{s}', 'history.csv')
                                  for s in self.config['seeds']] for name in runs})
        fig.savefig(os.path.join(self.results, 'curves.png'), dpi=110)
        plt.close(fig)
        first = next(iter(runs))
        best = max(runs[first], key=lambda r: r['held_out']['fitness'])
        self.showcase(first, best['seed'])

    def showcase(self, arm, seed):
        """Copy the best genome and draw and record its first held-out episode."""
        from fgnp_sim.bag import BagWriter, write_episode

        from .evaluation import play_episodes
        from .plots import genome_figure, node_entries, trajectory_figure
        import matplotlib.pyplot as plt
        best = read_json(os.path.join(self.results, arm, f'seed_{seed}', 'best.json'))
        write_json_atomic(os.path.join(self.results, 'best.json'), best)
        genome = genomes.without_provenance(best)
        episodes, settings = held_out_settings(self.config)
        states, score, active = play_episodes(genome, episodes[:1], settings, trace=True)[0]
        fig = trajectory_figure(states, score, title=f'{arm}, seed {seed}: held-out episode 0')
        fig.savefig(os.path.join(self.results, 'best_trajectory.png'), dpi=110)
        plt.close(fig)
        visits = node_entries([node_id for node_id, _ in active])
        fig = genome_figure(genome, visits, title=f'{arm}, seed {seed}: nodes that ran in '
                            'held-out episode 0')
        fig.savefig(os.path.join(self.results, 'best_graph.png'), dpi=110)
        plt.close(fig)
        bag = os.path.join(self.results, 'showcase_bag')
        if os.path.exists(bag):
            shutil.rmtree(bag)
        with BagWriter(bag) as writer:
            write_episode(writer, states, 1.0 / 60.0, active)


def _stats(values):
    values = [float(v) for v in values]
    return {'mean': float(np.mean(values)), 'std': float(np.std(values)),
            'min': min(values), 'max': max(values), 'n': len(values)}


def compare(first, second):
    """Return a two-sided Mann-Whitney U test of two samples, with Cliff's delta."""
    from scipy.stats import mannwhitneyu
    result = mannwhitneyu(first, second, alternative='two-sided')
    delta = 2.0 * result.statistic / (len(first) * len(second)) - 1.0
    return {'u': float(result.statistic), 'p_value': float(result.pvalue),
            'cliffs_delta': float(delta), 'n': [len(first), len(second)]}


def held_out_stats(scores):
    """Return {held_out_<figure>: statistics over runs} of fitness and every behaviour figure."""
    return {f'held_out_{key}': _stats([score[key] for score in scores])
            for key in ('fitness',) + BEHAVIOUR_FIGURES if all(key in s for s in scores)}


def aggregate(config, runs, fixed):
    """Return the summary: per arm statistics, the tests between arms, the claims."""
    arms = {}
    for name, results in runs.items():
        held = [r['held_out'] for r in results]
        arms[name] = {
            'kind': 'evolve', 'seeds': [r['seed'] for r in results],
            **held_out_stats(held),
            'training_best_fitness': _stats([r['training_best_fitness'] for r in results]),
            'convergence_generation': _stats([r['convergence_generation'] for r in results]),
            'training_mean_generation_best': _stats(
                [r['training_mean_generation_best'] for r in results]),
        }
    for name, result in fixed.items():
        held = result['held_out']
        arms[name] = {'kind': config['arms'][name]['kind'], **held_out_stats([held])}
    names = list(runs)
    tests, training_tests = {}, {}
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            tests[f'{a} vs {b}'] = compare(
                [r['held_out']['fitness'] for r in runs[a]],
                [r['held_out']['fitness'] for r in runs[b]])
            # The same comparison on the training episodes: do the arms differ where they
            # were selected, even where the held-out episodes show no difference?
            training_tests[f'{a} vs {b}'] = compare(
                [r['training_mean_generation_best'] for r in runs[a]],
                [r['training_mean_generation_best'] for r in runs[b]])
    claims = {}
    if names:
        first = runs[names[0]]
        best = max(first, key=lambda r: r['held_out']['fitness'])
        claims = {
            'best_training_fitness': max(r['training_best_fitness'] for r in first),
            'best_held_out_fitness': best['held_out']['fitness'],
            'best_held_out_seed': best['seed'],
            'best_held_out_wall_contacts': best['held_out']['wall_contacts'],
            'held_out_episodes': best['held_out_episodes'],
            'convergence_generations': [r['convergence_generation'] for r in first],
        }
        claims['claim_1_fitness_4000'] = claims['best_held_out_fitness'] >= 4000
        claims['claim_2_zero_wall_contacts'] = claims['best_held_out_wall_contacts'] == 0
        if len(names) > 1:
            test = tests[f'{names[0]} vs {names[1]}']
            mean_a = arms[names[0]]['held_out_fitness']['mean']
            mean_b = arms[names[1]]['held_out_fitness']['mean']
            claims['claim_3_p_value'] = test['p_value']
            claims['claim_3_a_beats_b'] = bool(mean_a > mean_b and test['p_value'] < 0.05)
        generations = config.get('evolve', {}).get('generations', load_config()['generations'])
        claims['claim_4_converges_within_50'] = all(
            g < 50 for g in claims['convergence_generations']) and generations >= 1
    return {'name': config['name'], 'seeds': config['seeds'],
            'held_out': config['held_out'], 'arms': arms, 'tests': tests,
            'training_tests': training_tests, 'claims': claims}


def summary_markdown(summary):
    """Return the summary as Markdown tables."""
    lines = [f"# Experiment `{summary['name']}`", '',
             f"Seeds {summary['seeds']}; every arm on the same "
             f"{summary['held_out']['episodes']} held-out episodes of "
             f"{summary['held_out']['steps']} steps (Algorithm 1; mean per episode).", '',
             '| arm | runs | held-out fitness mean (std) [min, max] | wall contacts per run '
             '| steps within 15 cm of a wall | mean distance (m) | steps within 10 cm '
             '| speed matched |',
             '| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |']
    for name, arm in summary['arms'].items():
        f = arm['held_out_fitness']

        def share(key):
            # Summaries written before the figure existed lack it.
            return f"{100 * arm[key]['mean']:.1f} %" if key in arm else '-'
        lines.append(f"| {name} | {f['n']} | {f['mean']:.1f} ({f['std']:.1f}) "
                     f"[{f['min']:.1f}, {f['max']:.1f}] "
                     f"| {arm['held_out_wall_contacts']['mean']:.1f} "
                     f"| {share('held_out_wall_share')} "
                     f"| {arm['held_out_mean_distance']['mean']:.3f} "
                     f"| {share('held_out_near_share')} | {share('held_out_speed_share')} |")
    training = {name: arm['training_mean_generation_best']
                for name, arm in summary['arms'].items() if arm['kind'] == 'evolve'}
    if training:
        lines += ['', "| arm | training: mean over generations of the generation's best, "
                  'mean (std) [min, max] over seeds |', '| --- | ---: |']
        lines += [f"| {name} | {f['mean']:.1f} ({f['std']:.1f}) [{f['min']:.1f}, "
                  f"{f['max']:.1f}] |" for name, f in training.items()]
    if summary['tests']:
        lines += ['', '| Mann-Whitney U test, per seed | U | p (two-sided) '
                  "| Cliff's delta |", '| --- | ---: | ---: | ---: |']
        for label, key in (('held-out fitness', 'tests'),
                           ("training generation's best", 'training_tests')):
            for name, test in summary[key].items():
                lines.append(f"| {label}: {name} | {test['u']:.1f} | {test['p_value']:.4f} "
                             f"| {test['cliffs_delta']:+.2f} |")
    claims = summary['claims']
    if claims:
        lines += ['', '| claim | measured | holds |', '| --- | --- | --- |',
                  '| 1. the best individual of (a) scores 4,000 or more | held-out '
                  f"{claims['best_held_out_fitness']:.1f} (seed {claims['best_held_out_seed']}"
                  f"); training {claims['best_training_fitness']:.1f} "
                  f"| {'yes' if claims['claim_1_fitness_4000'] else 'no'} |",
                  f"| 2. zero wall contacts over {claims['held_out_episodes']} held-out "
                  f"episodes | {claims['best_held_out_wall_contacts']} contact steps "
                  f"| {'yes' if claims['claim_2_zero_wall_contacts'] else 'no'} |"]
        if 'claim_3_a_beats_b' in claims:
            lines.append('| 3. (a) beats (b) significantly (held-out) | p = '
                         f"{claims['claim_3_p_value']:.4f} "
                         f"| {'yes' if claims['claim_3_a_beats_b'] else 'no'} |")
        lines.append('| 4. converges within 50 generations (95 % of the final best) '
                     f"| generations {claims['convergence_generations']} "
                     f"| {'yes' if claims['claim_4_converges_within_50'] else 'no'} |")
    return '\n'.join(lines) + '\n'


def main(argv=None):
    """Run an experiment; exit status 2 with one line for bad input."""
    p = argparse.ArgumentParser(prog='ros2 run fgnp_evolver experiment', description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--config', required=True, help='experiment YAML (e.g. paper.yaml)')
    p.add_argument('--out', help='results directory (default results/<name>)')
    p.add_argument('--work', help='work directory (default runs/experiments/<name>)')
    p.add_argument('--workers', type=int, default=0, help='local processes (0: every core)')
    args = p.parse_args(sys.argv[1:] if argv is None else argv)
    interrupt_on_sigterm()
    started = time.monotonic()
    try:
        config = load_experiment(args.config)
        results = args.out or os.path.join('results', config['name'])
        work = args.work or os.path.join('runs', 'experiments', config['name'])
        os.makedirs(results, exist_ok=True)
        write_text_atomic(os.path.join(results, 'experiment.yaml'),
                          yaml.safe_dump(copy.deepcopy(config), sort_keys=False))
        workers = args.workers or config.get('evolve', {}).get('workers', 0)
        with LocalEvaluator(workers) as evaluator:
            summary = Experiment(config, results, work, evaluator,
                                 progress=lambda line: print(line, flush=True)).run()
    except (ConfigError, genomes.GenomeError, OSError) as error:
        print(f'error: {error}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print('\ninterrupted: run the same command again to resume', file=sys.stderr)
        return INTERRUPTED
    print(summary_markdown(summary))
    print(f'results in {results} ({(time.monotonic() - started) / 60:.1f} min)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
