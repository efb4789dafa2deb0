"""Arm (e): CMA-ES over the network node's weights, seeded, resumable, in the same loop."""

import json

from fgnp_controller import genome as genomes
from fgnp_evolver.config import load_config, merge, shipped_config_path, validate
from fgnp_evolver.evaluation.local import LocalEvaluator
from fgnp_evolver.evolution import evolve, held_out_test
from fgnp_evolver.neuroevolution import NetworkStrategy
from fgnp_evolver.run_directory import (load_checkpoint, prepare, RunDirectoryError,
                                        RunDirectoryReporter)
from fgnp_evolver.settings import RunSettings
import numpy as np
import pytest
import yaml

SMALL = {'generations': 4, 'population': 6, 'episodes': 1, 'steps': 60,
         'validation': {'top': 2, 'episodes': 1},
         'test': {'elites': 2, 'episodes': 1}, 'workers': 1}


def cmaes_config(**changes):
    with open(shipped_config_path('evolve_cmaes.yaml')) as stream:
        arm = yaml.safe_load(stream)
    return RunSettings.from_config(merge(merge(merge(load_config(), arm), SMALL), changes))


def run(directory, config):
    prepare(directory, force=True)
    with LocalEvaluator(1) as evaluator:
        return evolve(config, evaluator, reporters=[RunDirectoryReporter(directory)])


def asks(config, generations=3):
    strategy = NetworkStrategy(config)
    asked = []
    for g in range(generations):
        population = strategy.ask()
        asked.append(population)
        strategy.tell([float(g + k) for k in range(len(population))])
    return asked


def test_the_strategy_draws_only_from_the_run_seed():
    config = cmaes_config()
    np.random.seed(1)
    before = np.random.get_state()[1].copy()
    first = asks(config)
    assert np.array_equal(np.random.get_state()[1], before)  # numpy's global generator: untouched
    np.random.seed(99)
    assert asks(config) == first
    assert asks(cmaes_config(seed=5)) != first


def test_every_individual_is_a_valid_network_genome_of_the_population_size():
    config = cmaes_config()
    population = NetworkStrategy(config).ask()
    assert len(population) == config.population
    for document in population:
        genomes.validate(document)
        assert [n['type'] for n in document['nodes']] == ['start', 'network']


def test_the_arm_evolves_in_the_same_loop_and_a_resumed_run_ends_alike(tmp_path):
    config = cmaes_config()
    whole = run(tmp_path / 'whole', config)
    assert len(whole.tells) == 4 and whole.evaluations == 4 * (6 * 1 + 2 * 1)
    run(tmp_path / 'part', config.changed({'generations': 2}))
    saved, state = load_checkpoint(tmp_path / 'part')
    with LocalEvaluator(1) as evaluator:
        resumed = evolve(saved.changed({'generations': 4}), evaluator, state)
        rows = held_out_test(config, resumed, evaluator)
    assert resumed.best == whole.best and resumed.population == whole.population
    assert resumed.tells == whole.tells
    assert [r['rank'] for r in rows] == ['best', 1, 2]


def test_a_checkpoint_whose_fitness_lists_were_changed_is_refused(tmp_path):
    run(tmp_path / 'run', cmaes_config(generations=2))
    path = tmp_path / 'run' / 'checkpoint.json'
    document = json.loads(path.read_text())
    # CMA-ES uses the ranking only: reversed, the replay asks for other networks.
    document['state']['tells'][0].reverse()
    path.write_text(json.dumps(document))
    with pytest.raises(RunDirectoryError, match=r'\$\.state\.tells: .*not written by this run'):
        load_checkpoint(tmp_path / 'run')
    document['state']['tells'] = document['state']['tells'][:1]
    path.write_text(json.dumps(document))
    with pytest.raises(RunDirectoryError, match=r'\$\.state\.tells: 1 fitness lists'):
        load_checkpoint(tmp_path / 'run')


def test_the_shipped_arm_plays_about_the_gnp_budget_of_episodes():
    # Episodes per run: generations x (population x episodes + validation top x episodes).
    config = validate(merge(load_config(), yaml.safe_load(
        open(shipped_config_path('evolve_cmaes.yaml')))))
    gnp = load_config()

    def played(c):
        return c['generations'] * (c['population'] * c['episodes'] +
                                   c['validation']['top'] * c['validation']['episodes'])
    # The GNP's hill climbing adds about 2,000 episodes to its 35,000 (36,944 to 37,160).
    assert played(gnp) < played(config) <= played(gnp) * 1.07
    assert config['optimizer'] == 'cmaes' and config['hill_climbing']['top'] == 0
