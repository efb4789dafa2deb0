"""The evolution loop: determinism, resume equivalence, run directory files, bad input."""

import csv
import itertools
import json
import os
import subprocess
import sys

from fgnp_controller import genome as genomes
from fgnp_evolver.config import ConfigError, load_config, merge, validate
from fgnp_evolver.evaluation.local import LocalEvaluator
from fgnp_evolver.evolution import chosen, evolve, final_pick, held_out_test, pick_key
from fgnp_evolver.run_directory import (load_checkpoint, prepare, RunDirectoryError,
                                        RunDirectoryReporter)
from fgnp_evolver.settings import RunSettings
import pytest
import yaml

SMALL = {'generations': 4, 'population': 10, 'episodes': 2, 'steps': 60, 'seed': 11,
         'validation': {'top': 3, 'episodes': 3, 'finalists': 3, 'pick_episodes': 6},
         'hill_climbing': {'top': 2, 'every': 2, 'stagnation': 2, 'budget': 4},
         'test': {'elites': 3, 'episodes': 2, 'learn': True, 'epsilon': 0.1}, 'workers': 1}


# A node set with the learned approach (which has a goal) and the pursuit node (which has none).
APPROACHING = {'ball_distance': 2, 'approach_field': 2, 'fuzzy_rl': 1}


def small_config(**changes):
    return RunSettings.from_config(merge(merge(load_config(), SMALL), changes))


def ticking_clock():
    counter = itertools.count()
    return lambda: float(next(counter))  # a made-up clock, so the history is reproducible


def run(directory, config, generations=None):
    prepare(directory, force=True)
    if generations is not None:
        config = config.changed({'generations': generations})
    with LocalEvaluator(1) as evaluator:
        return evolve(config, evaluator, reporters=[RunDirectoryReporter(directory)],
                      clock=ticking_clock())


def test_the_same_seed_gives_an_identical_history(tmp_path):
    config = small_config()
    run(tmp_path / 'a', config)
    run(tmp_path / 'b', config)
    assert (tmp_path / 'a' / 'history.csv').read_text() == \
        (tmp_path / 'b' / 'history.csv').read_text()
    assert (tmp_path / 'a' / 'best.json').read_text() == \
        (tmp_path / 'b' / 'best.json').read_text()
    run(tmp_path / 'c', small_config(seed=12))
    assert (tmp_path / 'c' / 'history.csv').read_text() != \
        (tmp_path / 'a' / 'history.csv').read_text()


@pytest.mark.parametrize('selection', [{}, {'resample_top': 3, 'resample_episodes': 2}])
def test_a_resumed_run_ends_with_the_same_best(tmp_path, selection):
    config = small_config(selection=selection)
    whole = run(tmp_path / 'whole', config)
    run(tmp_path / 'part', config, generations=2)
    saved_config, state = load_checkpoint(tmp_path / 'part')
    assert state.generation == 2  # the resume starts with generation 2 (0-based)
    with LocalEvaluator(1) as evaluator:
        resumed = evolve(saved_config.changed({'generations': 4}), evaluator, state,
                         [RunDirectoryReporter(tmp_path / 'part')], clock=ticking_clock())
    assert resumed.best == whole.best
    strip = [{k: v for k, v in row.items() if k != 'elapsed_s'} for row in whole.history]
    assert [{k: v for k, v in row.items() if k != 'elapsed_s'} for row in resumed.history] \
        == strip
    assert resumed.population == whole.population


def test_the_run_directory_holds_every_file(tmp_path):
    config = small_config()
    state = run(tmp_path, config)
    best = genomes.load(tmp_path / 'best.json')
    assert best['provenance']['fitness'] == chosen(state)['fitness']
    assert best['provenance']['pick']['picked'] and best['provenance']['pick_episodes'] == 6
    assert set(best['provenance']['breakdown']) == {
        'wall_bonus', 'pursuit_reward', 'speed_match', 'wall_penalty', 'moving_away_penalty',
        'final_distance'}
    assert best['provenance']['seed'] == 11 and len(best['provenance']['config_hash']) == 16
    rows = list(csv.DictReader((tmp_path / 'history.csv').open()))
    assert [int(r['generation']) for r in rows] == [0, 1, 2, 3]
    assert set(rows[0]) == {'generation', 'best_fitness', 'mean_fitness', 'std_fitness',
                            'best_ever_fitness', 'validation_fitness',
                            'validation_wall_contacts', 'best_validation_fitness',
                            'best_validation_wall_contacts', 'evaluations', 'elapsed_s'}
    picks = list(csv.DictReader((tmp_path / 'pick.csv').open()))
    assert [int(r['finalist']) for r in picks] == list(range(1, len(state.finalists) + 1))
    assert [r['picked'] for r in picks].count('True') == 1
    picked = next(r for r in picks if r['picked'] == 'True')
    assert float(picked['validation_fitness']) == pytest.approx(
        best['provenance']['validation_fitness'])
    assert float(rows[-1]['best_ever_fitness']) == pytest.approx(
        max(float(r['best_fitness']) for r in rows))
    elites = sorted(os.listdir(tmp_path / 'elites'))
    assert elites == [f'elite_{k}.json' for k in range(1, 6)]
    fitnesses = [genomes.load(tmp_path / 'elites' / name)['provenance']['fitness']
                 for name in elites]
    assert fitnesses == sorted(fitnesses, reverse=True)
    assert yaml.safe_load((tmp_path / 'config.yaml').read_text()) == config.config


def test_held_out_elites_are_tested_on_seeds_never_used_in_training(tmp_path):
    config = small_config()
    state = run(tmp_path, config)
    with LocalEvaluator(1) as evaluator:
        rows = held_out_test(config, state, evaluator)
    assert [r['rank'] for r in rows] == ['best', 1, 2, 3]
    assert rows[0]['validation_fitness'] == chosen(state)['validation']
    for row in rows:
        assert set(row) >= {'fitness', 'wall_contacts', 'mean_distance', 'near_share',
                            'wall_share', 'speed_share', 'training_fitness'}
        for share in ('near_share', 'wall_share', 'speed_share'):
            assert 0.0 <= row[share] <= 1.0
    from fgnp_evolver.evaluation import (episodes_for, TEST_STREAM, TRAIN_STREAM,
                                         VALIDATION_STREAM)
    test_seeds = {e.world_seed for e in episodes_for(11, TEST_STREAM, 0, 2, 60)}
    validation_seeds = {e.world_seed for e in episodes_for(11, VALIDATION_STREAM, 0, 10, 60)}
    pick_seeds = {e.world_seed for e in episodes_for(11, VALIDATION_STREAM, 1, 6, 60)}
    train_seeds = {e.world_seed for g in range(4)
                   for e in episodes_for(11, TRAIN_STREAM, g, 2, 60)}
    assert not test_seeds & train_seeds
    assert not validation_seeds & (train_seeds | test_seeds)
    assert not pick_seeds & (validation_seeds | train_seeds | test_seeds)


def test_best_json_is_the_best_validation_mean(tmp_path):
    from fgnp_evolver.evaluation import evaluate_genome
    from fgnp_evolver.evolution import validation_episodes
    config = small_config(validation={'top': 3, 'episodes': 3})
    state = run(tmp_path, config)
    episodes = validation_episodes(config)
    assert len(episodes) == 3
    settings = config.evaluation()
    # The recorded validation score is the genome's mean on the validation episodes.
    assert evaluate_genome(state.best['genome'], episodes, settings).fitness == \
        pytest.approx(state.best['validation'])
    # Each generation's top candidates were checked: none of the last generation's top 3
    # scores better on validation than best.json.
    # The best so far is the first by pick_key: no wall contact on validation, then the
    # validation mean; no generation's pick comes before it.
    keys = [(row['validation_wall_contacts'] == 0, row['validation_fitness'])
            for row in state.history]
    assert pick_key(state.best) == max(keys)
    assert state.history[-1]['best_validation_fitness'] == pytest.approx(max(keys)[1])
    # Validation episodes count in the budget: 10 x 2 training + 3 x 3 per generation.
    assert state.history[0]['evaluations'] == 10 * 2 + 3 * 3


@pytest.mark.parametrize('validation', [{'top': 0}, {'episodes': 0}])
def test_a_run_without_validation_is_refused(validation):
    # Without validation no figure could honestly be called a validation fitness.
    with pytest.raises(ConfigError, match='validation'):
        small_config(validation=validation)


class ScriptedEvaluator:
    # Scores each genome by its `provenance.script`: (fitness, wall contacts) per call.
    def __init__(self):
        self.modes = []

    def evaluate(self, genomes_played, episodes, settings):
        from fgnp_evolver.fitness import EpisodeScore
        self.modes.append((settings.learn, settings.epsilon))
        return [EpisodeScore(g['script'][0], {}, g['script'][1], 0.1, 0.5) for g in
                genomes_played]


def test_the_pick_puts_an_elite_that_touched_a_wall_after_one_that_did_not():
    from fgnp_evolver.evolution import EvolutionState
    config = small_config()
    # Finalists in pick_key order: the first scored better on validation but touched a
    # wall there; the pick episodes show it again, and the second is picked.
    finalists = [{'genome': {'script': (900.0, 3)}, 'generation': 3, 'validation': 950.0,
                  'validation_wall_contacts': 0, 'fitness': 1.0, 'breakdown': {},
                  'wall_contacts': 0},
                 {'genome': {'script': (500.0, 0)}, 'generation': 2, 'validation': 600.0,
                  'validation_wall_contacts': 0, 'fitness': 1.0, 'breakdown': {},
                  'wall_contacts': 0},
                 {'genome': {'script': (700.0, 0)}, 'generation': 1, 'validation': 990.0,
                  'validation_wall_contacts': 2, 'fitness': 1.0, 'breakdown': {},
                  'wall_contacts': 0}]
    state = EvolutionState(4, [], {}, best=finalists[0], finalists=finalists)
    evaluator = ScriptedEvaluator()
    final_pick(config, state, evaluator)
    # Played as the held-out episodes are: the controller's test mode.
    assert evaluator.modes == [(True, 0.1)] and state.pick_mode == 'test'
    assert state.picked['genome'] == {'script': (700.0, 0)}
    assert [row['picked'] for row in state.pick] == [False, False, True]
    assert state.pick[0]['pick_wall_contacts'] == 3
    # And on validation in the loop: contacts first, then the mean.
    assert sorted(finalists, key=pick_key, reverse=True)[0]['validation'] == 950.0
    assert pick_key(finalists[2]) < pick_key(finalists[1])


def connections_into_node_1(genome):
    return sum(target == 1 for node in genome['nodes']
               for target in node.get('branches', [node.get('next')]))


class ConnectionCountEvaluator:
    # A made-up score per genome: the fitness is the number of connections into node 1, and
    # two or more touch a wall, so the fitter individuals are the ones that touched.
    def evaluate(self, genomes_played, episodes, settings):
        from fgnp_evolver.fitness import EpisodeScore
        counts = [connections_into_node_1(genome) for genome in genomes_played]
        return [EpisodeScore(float(count), {}, int(count >= 2), 0.1, 0.5) for count in counts]


@pytest.mark.parametrize('contacts_first', [False, True])
def test_contacts_first_ranks_every_contact_free_individual_above_one_that_touched(
        contacts_first):
    # One generation of random genomes, all of it in the order, and the elite bred on.
    config = small_config(generations=1, population=20, test={'elites': 20},
                          selection={'contacts_first': contacts_first})
    state = evolve(config, ConnectionCountEvaluator())
    ranked = [(e['wall_contacts'] == 0, e['fitness']) for e in state.elites]
    fitness = [f for _, f in ranked]
    by_order = ranked == sorted(ranked, reverse=True)
    by_fitness = fitness == sorted(fitness, reverse=True)
    # The made-up scores make the two orders differ: a fitter individual touched a wall.
    assert (by_order, by_fitness) == ((True, False) if contacts_first else (False, True))
    assert len(ranked) == 20 and ranked[0][0] == contacts_first
    assert state.population[0] == state.elites[0]['genome']


class SpreadEvaluator:
    # A made-up score per genome: the fitness is the number of connections into node 1 and
    # the spread over the episodes 1.5 times it, so the fitter an individual the less steady.
    def evaluate(self, genomes_played, episodes, settings):
        from fgnp_evolver.fitness import EpisodeScore
        counts = [connections_into_node_1(genome) for genome in genomes_played]
        return [EpisodeScore(float(count), {}, 0, 0.1, 0.5, fitness_spread=1.5 * count)
                for count in counts]


@pytest.mark.parametrize('penalty', [0.0, 1.0])
def test_spread_penalty_ranks_a_steady_individual_above_a_fitter_unsteady_one(penalty):
    # One generation of random genomes in the order; the mean less one spread reverses it.
    config = small_config(generations=1, population=20, test={'elites': 20},
                          selection={'spread_penalty': penalty})
    state = evolve(config, SpreadEvaluator())
    fitness = [e['fitness'] for e in state.elites]
    assert len(set(fitness)) > 1  # the made-up scores differ, so the two orders differ
    expected = sorted(fitness, reverse=not penalty)
    assert fitness == expected
    assert state.population[0] == state.elites[0]['genome']


class ResampleEvaluator:
    # The fitness is the number of connections into node 1 on the generation's episodes; on
    # the resample episodes every individual played there fails (fitness -10 times it, a wall
    # contact), so the resampled top falls below all the others.
    def __init__(self, resample_seeds):
        self.resample_seeds = resample_seeds
        self.calls = []

    def evaluate(self, genomes_played, episodes, settings):
        from fgnp_evolver.fitness import EpisodeScore
        resampled = {e.world_seed for e in episodes} <= self.resample_seeds
        self.calls.append((len(genomes_played), len(episodes), resampled))
        counts = [connections_into_node_1(genome) for genome in genomes_played]
        # A mean score: wall-contact steps summed over the episodes (one in each here).
        return [EpisodeScore(-10.0 * count, {}, len(episodes), 0.1, 0.5) if resampled else
                EpisodeScore(float(count), {}, 0, 0.1, 0.5) for count in counts]


def test_resampling_ranks_the_top_again_on_all_their_episodes():
    from fgnp_evolver.evaluation import episodes_for, RESAMPLE_STREAM
    changes = {'generations': 1, 'population': 20, 'test': {'elites': 20}}
    plain = evolve(small_config(**changes), ResampleEvaluator(set()))
    config = small_config(selection={'resample_top': 5, 'resample_episodes': 4}, **changes)
    seeds = {e.world_seed for e in episodes_for(11, RESAMPLE_STREAM, 0, 4, 60)}
    evaluator = ResampleEvaluator(seeds)
    resampled = evolve(config, evaluator)
    # The top 5 played the 4 more episodes of their stream, once (then validation and the
    # pick); then the rest ranks first.
    assert evaluator.calls[:2] == [(20, 2, False), (5, 4, True)]
    assert not any(extra for _, _, extra in evaluator.calls[2:])
    assert resampled.evaluations == plain.evaluations + 5 * 4
    genomes_of = [[e['genome'] for e in state.elites] for state in (plain, resampled)]
    assert genomes_of[1][:15] == genomes_of[0][5:]
    tails = (genomes_of[1][15:], genomes_of[0][:5])
    last = [sorted(json.dumps(g) for g in genomes) for genomes in tails]
    assert last[0] == last[1]
    # Their pooled scores: 2 episodes at the count, 4 failed at -10 times it, 4 contacts.
    first = plain.elites[0]
    pooled = next(e for e in resampled.elites if e['genome'] == first['genome'])
    assert pooled['fitness'] == pytest.approx((2 - 40) * first['fitness'] / 6)
    assert pooled['wall_contacts'] == 4 and first['fitness'] > 0


@pytest.mark.parametrize('idle', ['keep', 'stop'])
def test_every_genome_of_a_run_carries_its_idle_setting(idle):
    from fgnp_evolver.optimizer import optimizer_class
    config = small_config(genome={'idle': idle})
    population, _ = optimizer_class(config).initial_population(config)
    # The default (keep, the paper's reading) is not written: genomes stay as they were.
    assert {g.get('idle', 'keep') for g in population} == {idle}
    assert all(('idle' in g) == (idle == 'stop') for g in population)
    children = evolve(config.changed({'generations': 1}), ConnectionCountEvaluator()).population
    assert {g.get('idle', 'keep') for g in children} == {idle}


def test_every_genome_of_a_run_carries_its_idle_wait():
    from fgnp_evolver.optimizer import optimizer_class
    config = small_config(genome={'idle': 'stop', 'idle_wait': 30})
    population, _ = optimizer_class(config).initial_population(config)
    assert {g['idle_wait'] for g in population} == {30}
    children = evolve(config.changed({'generations': 1}), ConnectionCountEvaluator()).population
    assert {g['idle_wait'] for g in children} == {30}
    plain, _ = optimizer_class(small_config()).initial_population(small_config())
    assert not any('idle_wait' in g for g in plain)  # not written when there is no wait
    assert not any('idle_after_wait' in g for g in population + plain)  # nor the default
    config = small_config(genome={'idle': 'stop', 'idle_wait': 30, 'idle_after_wait': 'repeat'})
    children = evolve(config.changed({'generations': 1}), ConnectionCountEvaluator()).population
    assert {(g['idle_wait'], g['idle_after_wait']) for g in children} == {(30, 'repeat')}


def test_every_genome_of_a_run_carries_where_it_learns_online():
    from fgnp_evolver.optimizer import optimizer_class
    config = small_config(genome={'online_learning': 'where_seen'})
    population, _ = optimizer_class(config).initial_population(config)
    assert {g['online_learning'] for g in population} == {'where_seen'}
    children = evolve(config.changed({'generations': 1}), ConnectionCountEvaluator()).population
    assert {g['online_learning'] for g in children} == {'where_seen'}
    plain, _ = optimizer_class(small_config()).initial_population(small_config())
    assert not any('online_learning' in g for g in plain)  # the default is not written


def test_every_genome_of_a_run_carries_its_behaviour_models():
    from fgnp_controller.interpreter import Program
    from fgnp_evolver.optimizer import optimizer_class
    named = {'hold_ball': 'hold_ball_narrow'}
    config = small_config(genome={'behaviour_models': named,
                                  'instances': {'ball_distance': 2, 'hold_ball': 2}})
    population, _ = optimizer_class(config).initial_population(config)
    assert all(g['behaviour_models'] == named for g in population)
    children = evolve(config.changed({'generations': 1}), ConnectionCountEvaluator()).population
    assert all(g['behaviour_models'] == named for g in children)
    program = Program(children[0])
    assert program.models['hold_ball'] is genomes.installed_model('hold_ball_narrow')
    assert program.models['hold_ball'] is not genomes.installed_model('hold_ball_default')
    plain, _ = optimizer_class(small_config()).initial_population(small_config())
    assert not any('behaviour_models' in g for g in plain)  # none named: not written


def test_every_genome_of_a_run_carries_its_types_that_stop_at_their_goal():
    from fgnp_evolver.optimizer import optimizer_class
    config = small_config(genome={'stop_at_goal': ['approach_field'],
                                  'instances': APPROACHING})
    population, _ = optimizer_class(config).initial_population(config)
    assert all(g['stop_at_goal'] == ['approach_field'] for g in population)
    children = evolve(config.changed({'generations': 1}), ConnectionCountEvaluator()).population
    assert all(g['stop_at_goal'] == ['approach_field'] for g in children)
    plain, _ = optimizer_class(small_config()).initial_population(small_config())
    assert not any('stop_at_goal' in g for g in plain)  # none named: not written


@pytest.mark.parametrize('key, value', [('contacts_first', True), ('spread_penalty', 1.0),
                                        ('resample_top', 3)])
def test_cmaes_refuses_the_selection_orders(key, value):
    with pytest.raises(ConfigError, match=f'selection.{key}'):
        validate(merge(load_config(), {'optimizer': 'cmaes', 'selection': {key: value}}))


@pytest.mark.parametrize('change, words', [
    ({'population': 1}, 'population'), ({'generations': 'many'}, 'generations'),
    ({'mutation_probability': 1.5}, 'mutation_probability'), ({'colour': 'red'}, 'colour'),
    ({'fitness': {'adjustments': [1, 2]}}, 'adjustments'),
    ({'genome': {'time_range': [5, 1]}}, 'time_range'),
    ({'backend': 'gpu'}, 'backend'),
    ({'selection': {'resample_top': 3}}, 'resample_top and resample_episodes'),
    ({'genome': {'idle': 'coast'}}, 'genome.idle'),
    ({'genome': {'idle_wait': 30}}, 'genome.idle_wait: a wait needs genome.idle: stop'),
    ({'genome': {'idle': 'stop', 'idle_wait': 0}}, 'genome.idle_wait'),
    ({'genome': {'idle': 'stop', 'idle_wait': 30.0}}, 'genome.idle_wait: a whole number'),
    ({'validation': {'mode': 'greedy'}}, 'validation.mode'),
    ({'genome': {'idle': 'stop', 'idle_after_wait': 'repeat'}},
     'genome.idle_after_wait: what drives after a wait needs genome.idle_wait'),
    ({'genome': {'idle': 'stop', 'idle_wait': 30, 'idle_after_wait': 'stop'}},
     'genome.idle_after_wait'),
    ({'genome': {'online_learning': 'nowhere'}}, 'genome.online_learning'),
    ({'genome': {'behaviour_models': {'hold_ball': 'no_such_model'}}},
     "genome.behaviour_models.hold_ball: no installed Fuzzy-RL model 'no_such_model'"),
    ({'genome': {'behaviour_models': {'hold_ball': 'approach_field_default'}}},
     'genome.behaviour_models.hold_ball: a hold_ball model reads'),
    ({'genome': {'behaviour_models': {'fuzzy_rl': 'pursuit_default'}}},
     "behaviour_models.fuzzy_rl: 'fuzzy_rl' is not a learned node type other than fuzzy_rl"),
    ({'genome': {'behaviour_models': {'ball_angle': 'hold_ball_default'}}},
     "'ball_angle' is not a learned node type"),
    ({'genome': {'behaviour_models': {'warp_drive': 'hold_ball_default'}}},
     'genome.behaviour_models.warp_drive: .*warp_drive'),
    ({'genome': {'behaviour_models': {'hold_ball': '../../etc/passwd'}}},
     'genome.behaviour_models.hold_ball'),
    ({'genome': {'instances': {'ball_distance': 2, 'escape_wall': 1},
                 'behaviour_models': {'hold_ball': 'hold_ball_narrow'}}},
     'genome.behaviour_models.hold_ball: no hold_ball node in genome.instances'),
    ({'optimizer': 'cmaes', 'genome': {'behaviour_models': {'hold_ball': 'hold_ball_narrow'}}},
     "genome.behaviour_models: CMA-ES's network node has no learned nodes"),
    ({'genome': {'instances': APPROACHING, 'stop_at_goal': ['fuzzy_rl']}},
     "genome.stop_at_goal.0: 'fuzzy_rl' has no goal"),
    ({'genome': {'instances': APPROACHING, 'stop_at_goal': ['approach_field', 'ball_angle']}},
     "genome.stop_at_goal.1: 'ball_angle' is not a learned node type"),
    ({'genome': {'instances': APPROACHING,
                 'stop_at_goal': ['approach_field', 'approach_field']}},
     'genome.stop_at_goal'),
    ({'genome': {'instances': {'ball_distance': 2, 'hold_ball': 1},
                 'stop_at_goal': ['approach_field']}},
     'genome.stop_at_goal.0: no approach_field node in genome.instances'),
    ({'optimizer': 'cmaes', 'genome': {'stop_at_goal': ['approach_field']}},
     "genome.stop_at_goal: CMA-ES's network node has no learned nodes"),
    ({'optimizer': 'cmaes', 'genome': {'idle': 'stop'}}, "genome.idle: CMA-ES's network"),
    ({'selection': {'resample_episodes': 10}}, 'resample_top and resample_episodes'),
    ({'cmaes': {'sigma': float('nan')}}, 'cmaes.sigma: every number of a config is finite'),
    ({'fitness': {'adjustments': [20, 6, 50, 15, float('inf'), 10]}},
     'fitness.adjustments.4: every number'),
    ({'ros': {'episode_timeout': float('-inf')}}, 'ros.episode_timeout: every number'),
    ({'world': {'friction': float('nan')}}, 'world.friction: every number'),
])
def test_bad_configs_name_the_key(change, words):
    with pytest.raises(ConfigError, match=words):
        validate(merge(load_config(), change))


def test_a_config_file_need_only_name_what_it_changes(tmp_path):
    path = tmp_path / 'short.yaml'
    path.write_text('generations: 7\nfitness:\n  pursuit_every_step: true\n')
    config = load_config(path)
    assert config['generations'] == 7 and config['population'] == 200
    assert config['fitness']['pursuit_every_step'] is True
    assert config['fitness']['adjustments'] == [20, 6, 50, 15, 500, 10]


@pytest.mark.parametrize('text, words', [('[1, 2', 'not valid YAML'), ('- a\n- b\n', 'mapping'),
                                         ('!!python/object:os.system {}', 'not valid YAML')])
def test_unsafe_or_broken_yaml_is_refused(tmp_path, text, words):
    path = tmp_path / 'bad.yaml'
    path.write_text(text)
    with pytest.raises(ConfigError, match=words):
        load_config(path)


BOMB = ('a: &a ["x","x","x","x","x","x","x","x","x"]\n'
        'b: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a]\nc: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b]\n'
        'd: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c]\ngenerations: [*d,*d,*d,*d,*d,*d,*d,*d,*d]\n')


@pytest.mark.parametrize('path, words', [
    ('/dev/zero', 'not a regular file'), ('/dev/stdin', 'not a regular file'),
    ('.', 'cannot read'), ('bomb.yaml', 'aliases are not accepted'),
    ('big.yaml', 'larger than'), ('latin1.yaml', 'not UTF-8'),
])
def test_configs_that_never_end_or_explode_are_refused(tmp_path, path, words):
    (tmp_path / 'bomb.yaml').write_text(BOMB)
    (tmp_path / 'big.yaml').write_text('seed: 1\n' + '#' * (1024 * 1024) + '\n')
    (tmp_path / 'latin1.yaml').write_bytes('seed: 1 # caf\xe9\n'.encode('latin-1'))
    target = path if path.startswith('/') else str(tmp_path / path)
    with pytest.raises(ConfigError, match=words) as caught:
        load_config(target)
    assert len(str(caught.value)) < 300


def test_an_existing_run_directory_is_never_overwritten_without_force(tmp_path):
    (tmp_path / 'keep.txt').write_text('mine')
    with pytest.raises(RunDirectoryError, match='--force'):
        prepare(tmp_path)
    assert (tmp_path / 'keep.txt').read_text() == 'mine'


def test_a_damaged_checkpoint_is_refused(tmp_path):
    with pytest.raises(RunDirectoryError, match='no checkpoint'):
        load_checkpoint(tmp_path)
    (tmp_path / 'checkpoint.json').write_text('{"format": "fgnp-checkpoint", "version": 1')
    with pytest.raises(RunDirectoryError, match='not valid JSON'):
        load_checkpoint(tmp_path)
    (tmp_path / 'checkpoint.json').write_text(json.dumps({'format': 'other'}))
    with pytest.raises(RunDirectoryError, match='not an FGNP checkpoint'):
        load_checkpoint(tmp_path)


def evolve_command(*args, cwd):
    return subprocess.run([sys.executable, '-m', 'fgnp_evolver.commands.evolve', '--no-ros',
                           *args], capture_output=True, text=True, cwd=cwd, timeout=300)


@pytest.mark.parametrize('args, words', [
    (['--population', '1'], 'population'),
    (['--config', 'missing.yaml'], 'cannot read'),
    (['--resume', 'nowhere'], 'no checkpoint'),
    (['--cluster-address', 'not-an-address'], 'not a Dask scheduler address'),
    (['--config', 'no_processing.yaml'], 'at least one processing node'),
    (['--config', 'unknown_type.yaml'], "unknown node type 'teleport'"),
    (['--restarts', '0'], 'restarts.runs'),
    (['--resume', 'nowhere', '--restarts', '2'], 'keeps the restarts'),
])
def test_the_command_refuses_bad_input_with_one_line(tmp_path, args, words):
    (tmp_path / 'no_processing.yaml').write_text(
        'genome:\n  instances: {ball_angle: 2, speed: 0, fuzzy_rl: 0, avoid_north: 0,\n'
        '    avoid_east: 0, avoid_south: 0, avoid_west: 0, nearest_wall: 0}\n')
    (tmp_path / 'unknown_type.yaml').write_text('genome:\n  instances: {teleport: 2}\n')
    result = evolve_command(*args, '--out', str(tmp_path / 'run'), cwd=tmp_path)
    assert result.returncode == 2
    assert words in result.stderr and 'Traceback' not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize('where', ['file', 'below_a_file'])
def test_an_out_directory_that_cannot_be_made_is_one_line(tmp_path, where):
    (tmp_path / 'a_file').write_text('mine')
    out = tmp_path / 'a_file' if where == 'file' else tmp_path / 'a_file' / 'run'
    result = evolve_command('--out', str(out), cwd=tmp_path)
    assert result.returncode == 2
    assert 'Traceback' not in result.stderr and len(result.stderr.strip().splitlines()) == 1
    assert (tmp_path / 'a_file').read_text() == 'mine'


def test_the_command_runs_and_refuses_to_overwrite(tmp_path):
    # The main job's config, evolved once (its restarts would evolve a run this small 8 times).
    args = ['--generations', '2', '--population', '6', '--steps', '30', '--workers', '2',
            '--restarts', '1', '--out', str(tmp_path / 'run')]
    result = evolve_command(*args, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert 'best.json' in result.stdout and 'ros2 run fgnp_controller run' in result.stdout
    for name in ('best.json', 'history.csv', 'checkpoint.json', 'test_report.json',
                 'test_report.md', 'config.yaml'):
        assert (tmp_path / 'run' / name).is_file(), name
    report = json.loads((tmp_path / 'run' / 'test_report.json').read_text())
    assert [row['rank'] for row in report['elites']] == ['best', 1, 2, 3, 4, 5]
    assert 'validation' in result.stdout and '| best.json |' in result.stdout
    again = evolve_command(*args, cwd=tmp_path)
    assert again.returncode == 2 and '--force' in again.stderr
    resumed = evolve_command('--resume', str(tmp_path / 'run'), '--generations', '3',
                             cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    rows = list(csv.DictReader((tmp_path / 'run' / 'history.csv').open()))
    assert len(rows) == 3


def test_local_workers_are_capped_at_the_cores():
    with LocalEvaluator(1000) as evaluator:
        assert evaluator.workers == (os.cpu_count() or 1)


def _damage(state, case):
    if case == 'rng_state missing':
        del state['rng_state']
    elif case == 'rng_state of another generator':
        state['rng_state']['bit_generator'] = 'MT19937'
    elif case == 'rng_state negative':
        state['rng_state']['state']['inc'] = -1
    elif case == 'generation a string':
        state['generation'] = 'two'
    elif case == 'population an object':
        state['population'] = {'a': 1}
    elif case == 'history shorter':
        state['history'] = state['history'][:-1]
    elif case == 'best a list':
        state['best'] = [1, 2]
    elif case == 'evaluations negative':
        state['evaluations'] = -5
    elif case == 'elite without genome':
        del state['elites'][0]['genome']
    elif case == 'individual not a genome':
        state['population'][3] = {'format': 'fgnp-genome', 'version': 1, 'nodes': []}
    elif case == 'unknown key':
        state['colour'] = 'red'
    elif case == 'population of two layouts':
        state['population'][2]['nodes'][1], state['population'][2]['nodes'][2] = \
            state['population'][2]['nodes'][2], state['population'][2]['nodes'][1]
    elif case == 'tells of CMA-ES':
        state['tells'] = [[1.0] * 10, [2.0] * 10]


@pytest.mark.parametrize('case', [
    'rng_state missing', 'rng_state of another generator', 'rng_state negative',
    'generation a string', 'population an object', 'history shorter', 'best a list',
    'evaluations negative', 'elite without genome', 'individual not a genome', 'unknown key',
    'population of two layouts', 'tells of CMA-ES'])
def test_a_checkpoint_of_the_wrong_shape_is_refused_with_its_json_path(tmp_path, case):
    run(tmp_path, small_config(generations=2))
    path = tmp_path / 'checkpoint.json'
    document = json.loads(path.read_text())
    _damage(document['state'], case)
    path.write_text(json.dumps(document))
    with pytest.raises(RunDirectoryError, match=r'damaged: \$\.state') as caught:
        load_checkpoint(tmp_path)
    assert len(str(caught.value)) < 600
    if case == 'rng_state negative':
        result = evolve_command('--resume', str(tmp_path), cwd=tmp_path)
        assert result.returncode == 2 and 'Traceback' not in result.stderr
        assert len(result.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize('world, message', [
    ({'field_lenght': 2.0}, "unknown setting 'field_lenght'"),
    ({'field_length': 50.0}, 'field_length must be in'),
    ({'field_length': True}, 'a number'),
    ({'corner_triangles': 'yes'}, 'a bool'),
    ({'substeps': 2.5}, 'whole number')])
def test_a_bad_world_in_the_config_is_one_clear_error(world, message):
    with pytest.raises(ConfigError, match=f'world: .*{message}'):
        small_config(world=world)


def test_the_configs_world_is_what_every_episode_is_played_and_scored_in(tmp_path):
    config = small_config(world={'field_length': 2.2, 'corner_triangles': True})
    for test in (False, True):
        assert config.evaluation(test).world == \
            {'field_length': 2.2, 'corner_triangles': True}
    assert small_config().evaluation().world == {}
    long_field = run(tmp_path / 'long', config.changed({'generations': 1}))
    default = run(tmp_path / 'default', small_config(generations=1))
    assert long_field.history[0]['best_fitness'] != default.history[0]['best_fitness']


def test_a_checkpoint_whose_config_was_edited_or_does_not_fit_is_refused(tmp_path):
    run(tmp_path, small_config(generations=2))
    path = tmp_path / 'checkpoint.json'
    document = json.loads(path.read_text())
    edited = json.loads(json.dumps(document))
    edited['config']['mutation_probability'] = 0.3
    path.write_text(json.dumps(edited))
    with pytest.raises(RunDirectoryError, match="config is not the run's"):
        load_checkpoint(tmp_path)
    # Edited in both places alike: the population no longer fits the node set.
    edited = json.loads(json.dumps(document))
    edited['config']['genome']['instances']['speed'] += 1
    path.write_text(json.dumps(edited))
    (tmp_path / 'config.yaml').write_text(yaml.safe_dump(edited['config'], sort_keys=False))
    with pytest.raises(RunDirectoryError, match='node set'):
        load_checkpoint(tmp_path)
    result = evolve_command('--resume', str(tmp_path), cwd=tmp_path)
    assert result.returncode == 2 and 'Traceback' not in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_validation_in_test_mode_plays_only_the_validation_episodes_in_test_mode(tmp_path):
    class Recording(LocalEvaluator):
        def evaluate(self, genomes_played, episodes, settings):
            played.append((len(episodes), settings.learn, settings.epsilon))
            return super().evaluate(genomes_played, episodes, settings)
    config = small_config(generations=1)
    tested = small_config(generations=1, validation=dict(SMALL['validation'], mode='test'))
    assert (config.validation.mode, tested.validation.mode) == ('training', 'test')
    runs, calls = [], []
    for settings in (config, tested):
        played = []
        with Recording(1) as evaluator:
            runs.append(evolve(settings, evaluator))
        calls.append(set(played))
    # Training (2 episodes) and hill climbing stay greedy and frozen; validation (3) and the
    # pick (6) are played as the held-out episodes are in the test mode.
    assert calls[0] == {(2, False, 0.0), (3, False, 0.0), (6, True, 0.1)}
    assert calls[1] == {(2, False, 0.0), (3, True, 0.1), (6, True, 0.1)}
    greedy, explored = (state.history[0] for state in runs)
    assert greedy['best_fitness'] == explored['best_fitness']  # the same population
    assert greedy['validation_fitness'] != explored['validation_fitness']


def test_the_pick_plays_in_the_configured_mode_and_a_finished_run_is_picked_again(tmp_path):
    training = small_config(validation=dict(SMALL['validation'], pick_mode='training'))
    state = run(tmp_path, training)
    assert state.pick_mode == 'training'
    history, finalists = list(state.history), list(state.finalists)
    greedy = [row['pick_fitness'] for row in state.pick]

    class Recording(LocalEvaluator):
        def evaluate(self, genomes_played, episodes, settings):
            played.append((len(genomes_played), len(episodes), settings.learn))
            return super().evaluate(genomes_played, episodes, settings)
    played = []
    saved, state = load_checkpoint(tmp_path)
    with Recording(1) as evaluator:
        state = evolve(small_config(), evaluator, state, [RunDirectoryReporter(tmp_path)],
                       clock=ticking_clock())
    # Only the pick, in test mode: the same finalists on the same 6 episodes.
    assert played == [(len(finalists), 6, True)]
    assert state.pick_mode == 'test' and state.history == history
    assert state.finalists == finalists
    assert [row['pick_fitness'] for row in state.pick] != greedy
    best = genomes.load(tmp_path / 'best.json')
    assert best['provenance']['pick_mode'] == 'test'
    assert load_checkpoint(tmp_path)[1].pick_mode == 'test'
    # Picked in its own mode already: nothing is played again.
    played.clear()
    with Recording(1) as evaluator:
        evolve(small_config(), evaluator, state)
    assert played == []
