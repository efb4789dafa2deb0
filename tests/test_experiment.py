"""The experiment pipeline on the tiny config: every file, consistent tables, resume, identity."""

import csv
import hashlib
import json
import os
import signal
import subprocess

from conftest import interrupt_when
from fgnp_controller import genome as genomes
import numpy as np
import pytest


EVOLVING = ('gnp_fuzzy_rl', 'gnp_no_fuzzy_rl', 'gnp_orbit', 'cmaes_network', 'gnp_learned',
            'gnp_learned_field', 'gnp_learned_judged', 'gnp_learned_resampled',
            'gnp_learned_stop', 'gnp_learned_wait', 'gnp_learned_standoff', 'gnp_learned_core',
            'gnp_learned_restarts', 'gnp_learned_stop_at_goal')


def tiny_config():
    from ament_index_python.packages import get_package_share_directory
    return os.path.join(get_package_share_directory('fgnp_evolver'), 'config', 'experiments',
                        'tiny.yaml')


def experiment(out, work, cwd):
    return subprocess.run(['ros2', 'run', 'fgnp_evolver', 'experiment', '--config',
                           tiny_config(), '--out', str(out), '--work', str(work)],
                          capture_output=True, text=True, cwd=cwd, timeout=600)


def digests(directory):
    return {os.path.relpath(os.path.join(root, name), directory):
            hashlib.sha256(open(os.path.join(root, name), 'rb').read()).hexdigest()
            for root, _, names in os.walk(directory) for name in names}


@pytest.fixture(scope='module')
def results(tmp_path_factory):
    where = tmp_path_factory.mktemp('experiment')
    result = experiment(where / 'results', where / 'work', where)
    assert result.returncode == 0, result.stderr
    return where, result.stdout


def test_every_output_file_is_produced(results):
    where, stdout = results
    out = where / 'results'
    for name in ('summary.json', 'summary.md', 'curves.png', 'best_trajectory.png',
                 'best_graph.png', 'best.json', 'experiment.yaml',
                 'showcase_bag/metadata.yaml'):
        assert (out / name).is_file(), name
    for arm in EVOLVING:
        for seed in (0, 1):
            for name in ('history.csv', 'best.json', 'held_out.json'):
                assert (out / arm / f'seed_{seed}' / name).is_file()
            assert 'elapsed' not in (out / arm / f'seed_{seed}' / 'history.csv').read_text()
    genomes.load(out / 'best.json')
    assert '| gnp_fuzzy_rl |' in stdout


def test_best_json_is_the_best_held_out_run_of_the_showcase_arm_without_contact(results):
    where, _ = results
    out = where / 'results'
    runs = {seed: json.loads((out / 'gnp_orbit' / f'seed_{seed}' / 'held_out.json').read_text())
            for seed in (0, 1)}
    clean = [s for s in runs if runs[s]['held_out']['wall_contacts'] == 0] or list(runs)
    seed = max(clean, key=lambda s: runs[s]['held_out']['fitness'])
    assert (out / 'best.json').read_bytes() == \
        (out / 'gnp_orbit' / f'seed_{seed}' / 'best.json').read_bytes()


def test_the_tables_equal_what_the_per_run_files_give(results):
    where, _ = results
    out = where / 'results'
    summary = json.loads((out / 'summary.json').read_text())
    markdown = (out / 'summary.md').read_text()
    for arm in EVOLVING:
        runs = [json.loads((out / arm / f'seed_{s}' / 'held_out.json').read_text())
                for s in (0, 1)]
        fitness = [r['held_out']['fitness'] for r in runs]
        stats = summary['arms'][arm]['held_out_fitness']
        assert stats['mean'] == pytest.approx(np.mean(fitness))
        assert stats['std'] == pytest.approx(np.std(fitness))
        assert (stats['min'], stats['max']) == (min(fitness), max(fitness))
        assert f'{np.mean(fitness):.1f} ({np.std(fitness):.1f})' in markdown
        for figure in ('wall_contacts', 'wall_share', 'mean_distance', 'near_share',
                       'speed_share'):
            values = [r['held_out'][figure] for r in runs]
            assert summary['arms'][arm][f'held_out_{figure}']['mean'] == \
                pytest.approx(np.mean(values))
        share = np.mean([r['held_out']['speed_share'] for r in runs])
        assert f'| {100 * share:.1f} % |' in markdown.split(f'| {arm} |')[1].split('\n')[0]
    from scipy.stats import mannwhitneyu
    a = [json.loads((out / 'gnp_fuzzy_rl' / f'seed_{s}' / 'held_out.json').read_text())
         ['held_out']['fitness'] for s in (0, 1)]
    b = [json.loads((out / 'gnp_no_fuzzy_rl' / f'seed_{s}' / 'held_out.json').read_text())
         ['held_out']['fitness'] for s in (0, 1)]
    test = summary['tests']['gnp_fuzzy_rl vs gnp_no_fuzzy_rl']
    assert test['p_value'] == pytest.approx(mannwhitneyu(a, b).pvalue)

    def generation_best(arm, seed):
        with open(out / arm / f'seed_{seed}' / 'history.csv') as stream:
            return np.mean([float(row['best_fitness']) for row in csv.DictReader(stream)])
    a_training = [generation_best('gnp_fuzzy_rl', s) for s in (0, 1)]
    stats = summary['arms']['gnp_fuzzy_rl']['training_mean_generation_best']
    assert stats['mean'] == pytest.approx(np.mean(a_training))
    assert f'{np.mean(a_training):.1f} ({np.std(a_training):.1f})' in markdown
    b_training = [generation_best('gnp_no_fuzzy_rl', s) for s in (0, 1)]
    assert summary['training_tests']['gnp_fuzzy_rl vs gnp_no_fuzzy_rl']['p_value'] == \
        pytest.approx(mannwhitneyu(a_training, b_training).pvalue)
    best = max(a)
    assert summary['claims']['best_held_out_fitness'] == best
    assert summary['claims']['claim_1_fitness_4000'] == (best >= 4000)


def test_the_orbit_variant_evolves_the_paper_nodes_with_its_own_added(results):
    where, _ = results
    out = where / 'results'
    for seed in (0, 1):
        variant = genomes.load(out / 'gnp_orbit' / f'seed_{seed}' / 'best.json')
        paper = genomes.load(out / 'gnp_fuzzy_rl' / f'seed_{seed}' / 'best.json')
        variant_types = {node['type'] for node in variant['nodes']}
        paper_types = {node['type'] for node in paper['nodes']}
        assert paper_types | {'orbit', 'ball_distance'} == variant_types
        assert 'ball_distance' in variant['judgement_sets']
        assert 'ball_distance' not in paper['judgement_sets']


def test_the_learned_arm_evolves_the_paper_nodes_with_the_learned_ones(results):
    where, _ = results
    for seed in (0, 1):
        best = genomes.load(where / 'results' / 'gnp_learned' / f'seed_{seed}' / 'best.json')
        assert {'approach_ball', 'hold_ball', 'escape_wall', 'shadow_ball', 'wall_distance',
                'fuzzy_rl'} <= \
            {node['type'] for node in best['nodes']}
        assert 'orbit' not in {node['type'] for node in best['nodes']}
        # The arm's own fuzzy sets of the ball distance (config/evolve_learned.yaml).
        assert best['judgement_sets']['ball_distance'][0]['points'] == [0.30, 0.30, 0.31]


def test_the_field_arm_approaches_with_the_node_that_sees_the_walls(results):
    where, _ = results
    for seed in (0, 1):
        best = genomes.load(
            where / 'results' / 'gnp_learned_field' / f'seed_{seed}' / 'best.json')
        types = {node['type'] for node in best['nodes']}
        assert {'approach_field', 'hold_ball', 'escape_wall', 'ball_distance',
                'wall_distance'} <= types
        assert not types & {'approach_ball', 'shadow_ball', 'orbit'}


def test_the_judged_arm_has_its_own_instances_of_each_type(results):
    import collections
    import yaml
    from ament_index_python.packages import get_package_share_directory
    where, _ = results
    config = os.path.join(get_package_share_directory('fgnp_evolver'), 'config',
                          'evolve_learned_judged.yaml')
    with open(config) as stream:
        wanted = yaml.safe_load(stream)['genome']['instances']
    assert wanted['wall_distance'] == 8 and wanted['fuzzy_rl'] == 2
    for seed in (0, 1):
        best = genomes.load(
            where / 'results' / 'gnp_learned_judged' / f'seed_{seed}' / 'best.json')
        counts = collections.Counter(node['type'] for node in best['nodes'])
        assert counts.pop('start') == 1
        assert dict(counts) == wanted


def test_the_resampled_arm_plays_its_top_on_more_episodes_every_generation(results):
    import csv
    where, _ = results
    # Arm (i)'s node set and seed, so the same first population; the tiny population of 8 is
    # all within the top 10, each on 10 more episodes a generation.
    rows = {}
    for arm in ('gnp_learned_judged', 'gnp_learned_resampled'):
        with open(where / 'results' / arm / 'seed_0' / 'history.csv') as stream:
            rows[arm] = [int(row['evaluations']) for row in csv.DictReader(stream)]
    more = [b - a for a, b in zip(rows['gnp_learned_judged'], rows['gnp_learned_resampled'])]
    assert more == [80 * (g + 1) for g in range(3)]


def test_the_standoff_arm_has_the_learned_stand_off_and_the_judgement_that_chooses_it(results):
    where, _ = results
    for seed in (0, 1):
        best = genomes.load(
            where / 'results' / 'gnp_learned_standoff' / f'seed_{seed}' / 'best.json')
        types = {node['type'] for node in best['nodes']}
        assert {'stand_off', 'ball_wall_distance', 'hold_ball', 'escape_wall',
                'approach_field'} <= types
        assert [s['points'] for s in best['judgement_sets']['ball_wall_distance']] == [
            [0.25, 0.25, 0.26], [0.25, 0.26, 0.35], [0.26, 0.35, 0.35]]


def test_the_stopping_arm_writes_its_idle_setting_into_best_json(results):
    where, _ = results
    # Its genomes stop the robot on a step no node commands; arm (j)'s keep the command.
    # Arm (l)'s standstills end after 30 steps.
    for arm, idle, wait in (('gnp_learned_resampled', None, None),
                            ('gnp_learned_stop', 'stop', None),
                            ('gnp_learned_wait', 'stop', 30),
                            ('gnp_learned_standoff', 'stop', 30)):
        for seed in (0, 1):
            best = genomes.load(where / 'results' / arm / f'seed_{seed}' / 'best.json')
            assert (best.get('idle'), best.get('idle_wait')) == (idle, wait)


def test_the_restarts_arm_evolves_again_until_its_pick_meets_the_bar(results):
    where, _ = results
    for seed in (0, 1):
        out = where / 'results' / 'gnp_learned_restarts' / f'seed_{seed}'
        work = where / 'work' / 'gnp_learned_restarts' / f'seed_{seed}'
        rows = list(csv.DictReader((out / 'restarts.csv').open()))
        # 60-step episodes cannot reach 4,000: every one of the 4 evolutions runs.
        assert [int(row['evolution']) for row in rows] == [0, 1, 2, 3]
        assert rows[0]['seed'] == str(seed) and len({row['seed'] for row in rows}) == 4
        assert [row['chosen'] for row in rows].count('True') == 1
        chosen = next(row for row in rows if row['chosen'] == 'True')
        assert (out / 'best.json').read_text() == \
            (work / f"evolution_{chosen['evolution']}" / 'best.json').read_text()
        summary = json.loads((out / 'held_out.json').read_text())
        assert summary['evaluations'] == sum(int(row['evaluations']) for row in rows)
        assert summary['pick']['pick_fitness'] == float(chosen['pick_fitness'])
        # Evolution 0 is arm (n)'s run of the seed, file for file.
        core = where / 'work' / 'gnp_learned_core' / f'seed_{seed}'
        for name in ('best.json', 'pick.csv', 'elites/elite_1.json'):
            assert (work / 'evolution_0' / name).read_text() == (core / name).read_text()


def test_the_main_jobs_arm_composes_only_its_learned_nodes_and_stops_at_the_goal(results):
    where, _ = results
    for seed in (0, 1):
        out = where / 'results' / 'gnp_learned_stop_at_goal' / f'seed_{seed}'
        best = genomes.load(out / 'best.json')
        assert {node['type'] for node in best['nodes']} <= {
            'start', 'ball_distance', 'wall_distance', 'approach_field', 'hold_ball',
            'escape_wall', 'fuzzy_rl'}
        assert best['stop_at_goal'] == ['approach_field']
        assert best['behaviour_models'] == {'hold_ball': 'hold_ball_narrow'}
        assert (best['idle'], best['idle_wait'], best['idle_after_wait']) == (
            'stop', 30, 'repeat')
        # 60-step episodes cannot reach 4,000: all 8 of its evolutions run.
        rows = list(csv.DictReader((out / 'restarts.csv').open()))
        assert [int(row['evolution']) for row in rows] == list(range(8))


def test_a_run_of_an_older_protocol_is_run_again(results, tmp_path):
    import shutil
    where, _ = results
    out, work = tmp_path / 'results', tmp_path / 'work'
    shutil.copytree(where / 'results', out)
    shutil.copytree(where / 'work', work)
    old = out / 'gnp_orbit' / 'seed_1' / 'held_out.json'
    document = json.loads(old.read_text())
    del document['pick']
    old.write_text(json.dumps(document))
    # Seed 0 as a run picked before the pick had a mode (in training mode) left it.
    greedy = out / 'gnp_orbit' / 'seed_0' / 'held_out.json'
    document = json.loads(greedy.read_text())
    del document['pick_mode']
    greedy.write_text(json.dumps(document))
    checkpoint = work / 'gnp_orbit' / 'seed_0' / 'checkpoint.json'
    document = json.loads(checkpoint.read_text())
    del document['state']['pick_mode']
    checkpoint.write_text(json.dumps(document))
    history = (out / 'gnp_orbit' / 'seed_0' / 'history.csv').read_text()
    before = digests(out / 'gnp_fuzzy_rl')
    result = experiment(out, work, tmp_path)
    assert result.returncode == 0, result.stderr
    assert 'gnp_orbit seed 1: done under an older protocol (no pick)' in result.stdout
    assert 'pick' in json.loads(old.read_text())
    assert 'gnp_orbit seed 0: done under an older protocol (picked in training mode)' in \
        result.stdout
    assert json.loads(greedy.read_text())['pick_mode'] == 'test'
    assert (out / 'gnp_orbit' / 'seed_0' / 'history.csv').read_text() == history
    assert digests(out / 'gnp_fuzzy_rl') == before


def test_arm_e_evolves_networks_and_is_tested_against_arm_a(results):
    where, _ = results
    out = where / 'results'
    for seed in (0, 1):
        best = genomes.load(out / 'cmaes_network' / f'seed_{seed}' / 'best.json')
        assert [n['type'] for n in best['nodes']] == ['start', 'network']
    summary = json.loads((out / 'summary.json').read_text())
    test = summary['tests']['gnp_fuzzy_rl vs cmaes_network']
    assert 0.0 <= test['p_value'] <= 1.0 and test['n'] == [2, 2]


def test_rerunning_skips_finished_runs_and_the_same_seeds_give_the_same_files(results):
    where, _ = results
    before = digests(where / 'results')
    again = experiment(where / 'results', where / 'work', where)
    assert again.returncode == 0, again.stderr
    assert again.stdout.count('done before') == 2 * len(EVOLVING)
    assert digests(where / 'results') == before
    fresh = experiment(where / 'fresh', where / 'fresh_work', where)
    assert fresh.returncode == 0, fresh.stderr
    assert digests(where / 'fresh') == before


def test_sigterm_stops_the_experiment_and_the_same_command_resumes_it(results):
    where, _ = results
    command = ['ros2', 'run', 'fgnp_evolver', 'experiment', '--config', tiny_config(),
               '--out', str(where / 'stopped'), '--work', str(where / 'stopped_work')]
    run = subprocess.Popen(command, cwd=where, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
    checkpoints = (where / 'stopped_work').glob
    err = interrupt_when(run, lambda: list(checkpoints('*/seed_*/checkpoint.json')),
                         'the first checkpoint', signal.SIGTERM)
    assert run.returncode == 130, err
    assert 'run the same command again to resume' in err and 'Traceback' not in err
    again = subprocess.run(command, cwd=where, capture_output=True, text=True, timeout=600)
    assert again.returncode == 0, again.stderr
    assert digests(where / 'stopped') == digests(where / 'results')


def test_a_bad_experiment_config_is_one_line(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('name: x\nseeds: [-1]\nheld_out: {seed: 1, episodes: 1, steps: 1}\n'
                   'arms: {a: {kind: evolve, genome: genome.yaml}}\n')
    result = subprocess.run(['ros2', 'run', 'fgnp_evolver', 'experiment', '--config',
                             str(bad)], capture_output=True, text=True, cwd=tmp_path,
                            timeout=120)
    assert result.returncode == 2
    assert 'seeds' in result.stderr and 'Traceback' not in result.stderr


def test_a_showcase_that_is_not_an_evolving_arm_is_one_line(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('name: x\nseeds: [0]\nheld_out: {seed: 1, episodes: 1, steps: 1}\n'
                   'showcase: rules\narms: {a: {kind: evolve, genome: genome.yaml}, '
                   'rules: {kind: rules}}\n')
    result = subprocess.run(['ros2', 'run', 'fgnp_evolver', 'experiment', '--config',
                             str(bad), '--out', str(tmp_path / 'out')], capture_output=True,
                            text=True, cwd=tmp_path, timeout=120)
    assert result.returncode == 2, result.stderr
    assert 'showcase must name an evolving arm (a)' in result.stderr
    assert 'Traceback' not in result.stderr


@pytest.mark.parametrize('name, message', [('nope.yaml', 'no shipped evolve config'),
                                           ('../evolve.yaml', 'arms.a.config')])
def test_an_arm_naming_a_config_that_is_not_shipped_is_one_line(tmp_path, name, message):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('name: x\nseeds: [0]\nheld_out: {seed: 1, episodes: 1, steps: 1}\n'
                   f'arms: {{a: {{kind: evolve, genome: genome.yaml, config: {name!r}}}}}\n')
    result = subprocess.run(['ros2', 'run', 'fgnp_evolver', 'experiment', '--config',
                             str(bad), '--out', str(tmp_path / 'out')], capture_output=True,
                            text=True, cwd=tmp_path, timeout=120)
    assert result.returncode == 2, result.stderr
    assert message in result.stderr and 'Traceback' not in result.stderr
