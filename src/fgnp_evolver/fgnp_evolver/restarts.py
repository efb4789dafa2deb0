"""
Restarts: evolve a run again, from a new population, until its final pick meets the bar.

A run with `restarts.runs` N is up to N evolutions. Evolution 0 has the run's seed and is the
run without restarts, file for file; evolution k > 0 has `restart_seed(seed, k)`, so its
population, its training, validation and pick episodes and its GA's draws are its own. After
each evolution its final pick (`evolution.final_pick`: the finalists on the pick episodes) is
judged by the bar the held-out test is judged by (`experiment_summary.meets_bar`: at least
4,000 by Algorithm 1, no wall contact, a mean distance to the ball of at most 0.25 m), on the
pick episodes. The first evolution whose pick meets it is the run's, and no more are
evolved; if none does, the run's is the one whose pick is best by the pick's own order (no
wall contact first, then the pick fitness; the earlier on a tie). The held-out episodes play
no part in the choice.

Why: with a node set where one evolution composes the learned behaviours and another loops
(arm (n): 2 of 4 seeds at the bar), the 200 pick episodes tell which one a run got (arm (n):
the two picks at the bar were the two held-out runs at it), so a run that missed can be
evolved again, as restart strategies do, instead of handing on a controller known to fail.
"""

import csv
import io
import os
import re
import shutil

from fgnp_controller.jsonio import write_text_atomic
import numpy as np

from .evaluation import RESTART_STREAM
from .evolution import chosen
from .experiment_summary import meets_bar

_EVOLUTION = re.compile(r'evolution_([0-9]+)')
RESTART_FIELDS = ('evolution', 'seed', 'pick_fitness', 'pick_wall_contacts',
                  'pick_mean_distance', 'meets_bar', 'evaluations', 'chosen')


def restart_seed(seed, index):
    """Return the seed of evolution `index` of the run of `seed` (0: the run's own)."""
    if index == 0:
        return seed
    word = np.random.SeedSequence(seed, spawn_key=(RESTART_STREAM, index)).generate_state(
        1, np.uint64)[0]
    return int(word >> np.uint64(1))  # a config's seed is below 2**63


def pick_meets_bar(pick):
    """Tell whether a final pick's figures (a pick.csv row) meet the bar."""
    return meets_bar({'fitness': pick['pick_fitness'], 'wall_contacts': pick['pick_wall_contacts'],
                      'mean_distance': pick['pick_mean_distance']})


def _order(row):
    return (row['pick_wall_contacts'] == 0, row['pick_fitness'])


def evolve_until_bar(settings, evolve_one):
    """
    Evolve up to `settings.restarts.runs` times; return one row per evolution.

    `evolve_one(index, settings)` evolves (or resumes, or reads a finished) evolution `index`
    with its own settings and returns its final state. A row: the evolution, its seed, its
    pick's figures, whether they meet the bar, its evaluations, and whether it is the run's
    (`chosen`, true on exactly one row).
    """
    rows = []
    for index in range(settings.restarts.runs):
        seed = restart_seed(settings.seed, index)
        state = evolve_one(index, settings.restart(index, seed))
        pick = chosen(state).get('pick')
        if pick is None:  # unreachable for a valid config: restarts need pick episodes
            raise ValueError(f'evolution {index} of seed {settings.seed} made no final pick')
        rows.append({'evolution': index, 'seed': seed,
                     'pick_fitness': pick['pick_fitness'],
                     'pick_wall_contacts': pick['pick_wall_contacts'],
                     'pick_mean_distance': pick['pick_mean_distance'],
                     'meets_bar': pick_meets_bar(pick), 'evaluations': state.evaluations,
                     'chosen': False})
        if rows[-1]['meets_bar']:
            break
    best = max(range(len(rows)), key=lambda k: (_order(rows[k]), -k))
    rows[best]['chosen'] = True
    return rows


def chosen_row(rows):
    """Return the row of the evolution a run chose."""
    return next(row for row in rows if row['chosen'])


def restarts_csv(rows):
    """Return the rows as CSV text (restarts.csv of a run)."""
    text = io.StringIO()
    writer = csv.DictWriter(text, RESTART_FIELDS, lineterminator='\n')
    writer.writeheader()
    writer.writerows(rows)
    return text.getvalue()


def write_restarts(path, rows):
    """Write restarts.csv atomically."""
    write_text_atomic(path, restarts_csv(rows))


def evolution_directory(directory, index):
    """Return the run directory of evolution `index` of the run in `directory`."""
    return os.path.join(directory, f'evolution_{index}')


def remove_later_evolutions(directory, count):
    """
    Remove the directories of evolutions `count` and later of the run in `directory`.

    A run resumed with more generations can meet the bar in an earlier evolution than
    before, and a run started again with --force starts from evolution 0: the directories
    of evolutions it no longer has would be taken for its own.
    """
    if not os.path.isdir(directory):
        return
    for name in os.listdir(directory):
        match = _EVOLUTION.fullmatch(name)
        if match and int(match.group(1)) >= count:
            shutil.rmtree(os.path.join(directory, name))
