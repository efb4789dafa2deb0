"""Restarts: evolution 0 is the run itself, the first pick at the bar ends it, the command."""

import csv
import json
import subprocess
import sys

from fgnp_evolver.config import ConfigError, load_config, merge
from fgnp_evolver.evolution import EvolutionState
from fgnp_evolver.restarts import chosen_row, evolve_until_bar, pick_meets_bar, restart_seed
from fgnp_evolver.settings import RunSettings
import pytest

SMALL = {'generations': 2, 'population': 8, 'episodes': 1, 'steps': 60, 'seed': 11,
         'validation': {'top': 2, 'episodes': 2, 'finalists': 2, 'pick_episodes': 2},
         'test': {'elites': 2, 'episodes': 2}, 'workers': 1}


def settings(**changes):
    return RunSettings.from_config(merge(merge(load_config(), SMALL), changes))


def pick(fitness, contacts=0, distance=0.1):
    return {'pick_fitness': fitness, 'pick_wall_contacts': contacts,
            'pick_mean_distance': distance}


def finished(figures, evaluations=100):
    # A finished evolution's state as evolve() leaves it: its final pick and its count.
    return EvolutionState(2, [], {}, picked={'genome': {}, 'fitness': 0.0, 'generation': 1,
                                             'pick': figures}, evaluations=evaluations)


def test_evolution_0_has_the_run_seed_and_the_others_seeds_of_their_own():
    assert restart_seed(11, 0) == 11
    seeds = [restart_seed(11, k) for k in range(1, 6)]
    assert seeds == [restart_seed(11, k) for k in range(1, 6)]  # derived, not drawn
    assert len(set(seeds + [11])) == 6
    assert all(0 <= seed < 2 ** 63 for seed in seeds)
    assert restart_seed(12, 1) not in seeds


def test_evolution_0_is_the_run_without_restarts_config_for_config():
    plain = settings()
    with_restarts = settings(restarts={'runs': 3})
    assert with_restarts.restarts.runs == 3 and plain.restarts.runs == 1
    first = with_restarts.restart(0, 11)
    assert first.config == plain.config and first.restarts.runs == 1
    # `restarts: {runs: 1}` written out is the run without restarts too.
    assert settings(restarts={'runs': 1}).restart(0, 11).config == plain.config
    later = with_restarts.restart(2, restart_seed(11, 2))
    assert later.seed == restart_seed(11, 2)
    assert dict(later.config, seed=11) == plain.config


@pytest.mark.parametrize('figures, meets', [
    (pick(4000.0, 0, 0.25), True), (pick(3999.9), False), (pick(9000.0, contacts=1), False),
    (pick(9000.0, distance=0.26), False)])
def test_a_pick_meets_the_bar_of_the_held_out_test(figures, meets):
    assert pick_meets_bar(figures) is meets


def test_the_first_pick_at_the_bar_ends_the_run():
    figures = [pick(6000.0, contacts=12), pick(4500.0), pick(9000.0)]
    seen = []

    def evolve_one(k, evolution):
        seen.append((k, evolution.seed))
        return finished(figures[k], evaluations=100 + k)
    rows = evolve_until_bar(settings(restarts={'runs': 3}), evolve_one)
    assert seen == [(0, 11), (1, restart_seed(11, 1))]
    assert [row['meets_bar'] for row in rows] == [False, True]
    assert chosen_row(rows)['evolution'] == 1
    assert [row['evaluations'] for row in rows] == [100, 101]


def test_without_a_pick_at_the_bar_the_best_pick_is_chosen_no_contact_first():
    figures = [pick(3000.0, contacts=5), pick(2500.0), pick(3500.0, contacts=1), pick(2500.0)]
    rows = evolve_until_bar(settings(restarts={'runs': 4}),
                            lambda k, evolution: finished(figures[k]))
    assert len(rows) == 4 and not any(row['meets_bar'] for row in rows)
    assert [row['chosen'] for row in rows] == [False, True, False, False]  # the earlier tie


def test_restarts_without_pick_episodes_are_refused():
    with pytest.raises(ConfigError, match='restarts.runs: .*validation.pick_episodes'):
        settings(restarts={'runs': 2}, validation={'pick_episodes': 0})
    with pytest.raises(ConfigError, match='restarts.runs'):
        settings(restarts={'runs': 0})


def evolve(*args, cwd):
    return subprocess.run([sys.executable, '-m', 'fgnp_evolver.commands.evolve', '--no-ros',
                           *args], cwd=cwd, capture_output=True, text=True, timeout=600)


def test_the_command_evolves_again_in_directories_of_their_own_and_resumes(tmp_path):
    import yaml
    config = tmp_path / 'small.yaml'
    # Seed 12: evolution 1 is chosen, so the held-out episodes of the run seed and of the
    # chosen evolution differ.
    config.write_text(yaml.safe_dump(dict(SMALL, seed=12, restarts={'runs': 2})))
    run = tmp_path / 'run'
    done = evolve('--config', str(config), '--generations', '1', '--out', str(run),
                  cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert 'evolution 1 (2 of at most 2' in done.stderr  # 60 steps cannot reach the bar
    resumed = evolve('--resume', str(run), '--generations', '2', cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    whole = tmp_path / 'whole'
    done = evolve('--config', str(config), '--out', str(whole), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    rows = list(csv.DictReader((whole / 'restarts.csv').open()))
    assert [row['seed'] for row in rows] == ['12', str(restart_seed(12, 1))]
    assert [row['chosen'] for row in rows] == ['False', 'True']
    chosen = 1
    assert (whole / 'best.json').read_text() == \
        (whole / f'evolution_{chosen}' / 'best.json').read_text()
    # The test report plays the run seed's held-out episodes, whichever evolution won.
    from fgnp_controller.genome import without_provenance
    from fgnp_evolver.evaluation.local import LocalEvaluator
    from fgnp_evolver.evolution import held_out_episodes
    report = json.loads((whole / 'test_report.json').read_text())['elites']
    tested = settings(seed=12, restarts={'runs': 2})
    with LocalEvaluator(1) as evaluator:
        score = evaluator.evaluate(
            [without_provenance(json.loads((whole / 'best.json').read_text()))],
            held_out_episodes(tested), tested.evaluation(test=True))[0]
    assert report[0]['rank'] == 'best' and report[0]['fitness'] == score.fitness
    # Resumed to 2 generations, the run is the one that ran 2 at once.
    assert (run / 'restarts.csv').read_text() == (whole / 'restarts.csv').read_text()
    assert (run / 'best.json').read_text() == (whole / 'best.json').read_text()
    # Evolution 0 is the run without restarts, file for file.
    plain_config = tmp_path / 'plain.yaml'
    plain_config.write_text(yaml.safe_dump(dict(SMALL, seed=12)))
    plain = tmp_path / 'plain'
    done = evolve('--config', str(plain_config), '--out', str(plain), cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert (plain / 'best.json').read_text() == (whole / 'evolution_0' / 'best.json').read_text()
    # --force starts the run again from evolution 0: nothing of the old run is resumed.
    (whole / 'evolution_7').mkdir()
    again = evolve('--config', str(config), '--seed', '13', '--out', str(whole), '--force',
                   cwd=tmp_path)
    assert again.returncode == 0, again.stderr
    assert 'resuming' not in again.stderr
    rows = list(csv.DictReader((whole / 'restarts.csv').open()))
    assert [row['seed'] for row in rows] == ['13', str(restart_seed(13, 1))]
    assert sorted(p.name for p in whole.glob('evolution_*')) == ['evolution_0', 'evolution_1']
