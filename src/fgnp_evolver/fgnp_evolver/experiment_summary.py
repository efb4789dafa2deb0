"""
The experiment's summary: statistics over seeds, the tests between arms, the paper's claims.

`aggregate` turns the per-run summaries (`Experiment.run_arm_seed`) and the fixed arms'
held-out scores into `summary.json`; `summary_markdown` writes it as `summary.md`.
"""

import csv

import numpy as np

from .fitness import BEHAVIOUR_FIGURES
from .settings import shared_settings


def mean_generation_best(path):
    """Return the mean over generations of each generation's best training fitness."""
    with open(path, newline='') as stream:
        return float(np.mean([float(row['best_fitness']) for row in csv.DictReader(stream)]))


def convergence_generation(best_ever):
    """Return the first generation whose best-so-far reaches 95 % of the final best."""
    final = best_ever[-1]
    target = 0.95 * final if final >= 0 else final * 1.05
    return next(g for g, value in enumerate(best_ever) if value >= target)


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


def showcase_seed(runs):
    """
    Return the seed of the run to show: no wall contact on the held-out episodes first.

    Among the runs that never touched a wall the best held-out fitness wins, else the best
    fitness of all: a fitness bought with wall contacts is not the behaviour to show.
    """
    best = max(runs, key=lambda run: (run['held_out']['wall_contacts'] == 0,
                                      run['held_out']['fitness']))
    return best['seed']


BAR_FITNESS = 4000.0  # the paper's result, by Algorithm 1
BAR_DISTANCE = 0.25  # m: a mean distance to the ball that is following it


def meets_bar(held_out):
    """Tell whether a held-out score does the job: >= 4,000, no wall contact, <= 0.25 m."""
    return held_out['fitness'] >= BAR_FITNESS and held_out['wall_contacts'] == 0 and \
        held_out['mean_distance'] <= BAR_DISTANCE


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
            'seeds_meeting_the_bar': [r['seed'] for r in results if meets_bar(r['held_out'])],
        }
    for name, result in fixed.items():
        held = result['held_out']
        arms[name] = {'kind': config['arms'][name]['kind'], **held_out_stats([held]),
                      'meets_the_bar': meets_bar(held)}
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
        generations = shared_settings(config).generations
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
             '| speed matched | meets the bar |',
             '| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |']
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
                     f"| {share('held_out_near_share')} | {share('held_out_speed_share')} "
                     f'| {_bar(arm)} |')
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
    lines += ['', f'The bar: held-out fitness {BAR_FITNESS:,.0f} or more, no wall contact, a '
              f'mean distance to the ball of {BAR_DISTANCE} m at most.']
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


def _bar(arm):
    # Seeds meeting the bar of an evolving arm, or yes / no for a fixed one; '-' when the
    # summary was written before the bar was.
    if 'seeds_meeting_the_bar' in arm:
        seeds = arm['seeds_meeting_the_bar']
        return f"{len(seeds)} of {len(arm['seeds'])}" + (f' (seeds {seeds})' if seeds else '')
    if 'meets_the_bar' in arm:
        return 'yes' if arm['meets_the_bar'] else 'no'
    return '-'
