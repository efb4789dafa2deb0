"""
The evolution loop (Algorithm 2) over an explicit state, with side effects in reporters.

A generation g: play every individual on the generation's common episodes, hill-climb the top
elites every `every` generations and on stagnation, score the top `validation.top` on the
fixed validation episodes, record, breed generation g + 1 (elites, mutants, crossover
children), write the checkpoint.

`best.json` is the individual with the best validation mean of the whole run, not the best
single training score: with few training episodes per individual, the best training score
of 10,000 individuals is mostly a lucky episode. The validation episodes are the same every
generation and come from a seed stream of their own, apart from training and test.

The checkpoint after generation g holds the bred population of generation g + 1 and the GA
generator's state, so `--resume` starts with generation g + 1 and ends exactly where an
uninterrupted run ends.
"""

from dataclasses import asdict, dataclass, field
import time

from fgnp_controller import genome as genomes
import numpy as np

from . import ga
from .evaluation import (episodes_for, EvaluationSettings, GA_STREAM, TEST_STREAM, TRAIN_STREAM,
                         VALIDATION_STREAM)
from .fitness import FitnessConfig
from .neuroevolution import NetworkStrategy, resumed_strategy

ELITES_KEPT = 5  # elite genome files written after every generation


@dataclass
class EvolutionState:
    """Everything a run needs to go on: population, generator, best, history."""

    generation: int  # the next generation to evaluate
    population: list
    rng_state: dict
    best: dict = None  # {'genome', 'fitness', 'breakdown', 'generation', 'validation'}
    history: list = field(default_factory=list)
    evaluations: int = 0
    stagnant: int = 0
    elapsed: float = 0.0  # s of evolution before this process
    elites: list = field(default_factory=list)  # best of the last generation, with scores
    tells: list = field(default_factory=list)  # optimizer cmaes: each generation's fitness

    def to_dict(self):
        """Return the state as plain JSON data."""
        return asdict(self)


def score_dict(score):
    """Return an EpisodeScore as plain data."""
    return {'fitness': score.fitness, 'breakdown': dict(score.breakdown),
            'wall_contacts': score.wall_contacts, 'wall_share': score.wall_share,
            'mean_distance': score.mean_distance, 'near_share': score.near_share,
            'speed_share': score.speed_share}


def settings_from_config(config, test=False):
    """Return the EvaluationSettings of training (or of the held-out test)."""
    fitness = FitnessConfig(**config.get('fitness', {}))
    world = dict(config.get('world', {}))
    if test:
        test_config = config.get('test', {})
        return EvaluationSettings(fitness=fitness, world=world,
                                  learn=test_config.get('learn', True),
                                  epsilon=test_config.get('epsilon', 0.05))
    return EvaluationSettings(fitness=fitness, world=world)


def initial_state(config):
    """Return generation 0: random genomes (or CMA-ES's first networks) from the run seed."""
    if config.get('optimizer', 'gnp') == 'cmaes':
        strategy = NetworkStrategy(config)
        return EvolutionState(0, strategy.ask(), strategy.rng.bit_generator.state)
    rng = np.random.default_rng(np.random.SeedSequence(config['seed'],
                                                       spawn_key=(GA_STREAM,)))
    genome_config = config.get('genome', {})
    settings = {'model': genome_config.get('fuzzy_rl_model', genomes.DEFAULT_MODEL),
                'steering_gain': genome_config.get('steering_gain',
                                                   genomes.DEFAULT_STEERING_GAIN)}
    fitness = FitnessConfig(**config.get('fitness', {}))
    settings['speed_levels'] = fitness.speed_levels
    settings['speed_thresholds'] = fitness.ball_distances
    population = [genomes.random_genome(genome_config['instances'], rng,
                                        tuple(genome_config.get('time_range', (1, 5))),
                                        **settings)
                  for _ in range(config['population'])]
    return EvolutionState(0, population, rng.bit_generator.state)


class Reporter:
    """Hooks around the loop; every method is optional."""

    def start(self, config, state):
        """Begin (or resume) at `state.generation`."""

    def generation(self, config, state, row):
        """Record a generation that was evaluated (the next is bred); `row` is its history."""

    def finish(self, config, state):
        """Close after the last generation."""


def best_validation(best):
    """Return the validation mean of a `state.best` (a run without validation: its fitness)."""
    return best.get('validation', best['fitness'])


def validation_episodes(config):
    """Return the run's validation episodes (the same every generation), maybe none."""
    validation = config.get('validation', {})
    if not validation.get('top', 0) or not validation.get('episodes', 0):
        return []
    return episodes_for(config['seed'], VALIDATION_STREAM, 0, validation['episodes'],
                        config['steps'])


def evolve(config, evaluator, state=None, reporters=(), clock=time.monotonic):
    """Run (or continue) an evolution to `config['generations']`; return the final state."""
    state = state or initial_state(config)
    # Arm (e): CMA-ES breeds instead of Algorithm 2's operators (no hill climbing either).
    strategy = resumed_strategy(config, state) \
        if config.get('optimizer', 'gnp') == 'cmaes' else None
    validation = validation_episodes(config)
    validation_top = config.get('validation', {}).get('top', 0) if validation else 0
    rng = np.random.default_rng()
    rng.bit_generator.state = state.rng_state
    settings = settings_from_config(config)
    selection = config.get('selection', {})
    climbing = config.get('hill_climbing', {})
    started = clock()
    for reporter in reporters:
        reporter.start(config, state)
    while state.generation < config['generations']:
        g = state.generation
        episodes = episodes_for(config['seed'], TRAIN_STREAM, g, config['episodes'],
                                config['steps'])
        population = state.population
        scores = list(evaluator.evaluate(population, episodes, settings))
        state.evaluations += len(population) * len(episodes)
        every, stagnation = climbing.get('every', 0), climbing.get('stagnation', 0)
        if strategy is None and climbing.get('top', 0) and climbing.get('budget', 0) and (
                (every and (g + 1) % every == 0) or (stagnation and state.stagnant >= stagnation)):
            for index in ga.ranking([s.fitness for s in scores])[:climbing['top']]:
                population[index], scores[index], used = ga.hill_climb(
                    population[index], scores[index],
                    lambda candidates: evaluator.evaluate(candidates, episodes, settings),
                    climbing['budget'], rng)
                state.evaluations += used * len(episodes)
            state.stagnant = 0
        fitnesses = [s.fitness for s in scores]
        order = ga.ranking(fitnesses)
        top = scores[order[0]]
        if validation:
            # The top by training fitness, scored on the validation episodes; the best of
            # them (the earlier rank on a tie) competes with the best so far.
            candidates = order[:validation_top]
            checked = evaluator.evaluate([population[i] for i in candidates], validation,
                                         settings)
            state.evaluations += len(candidates) * len(validation)
            pick = max(range(len(candidates)), key=lambda k: (checked[k].fitness, -k))
            chosen, chosen_validation = candidates[pick], checked[pick].fitness
        else:
            chosen, chosen_validation = order[0], top.fitness
        if state.best is None or chosen_validation > best_validation(state.best):
            state.best = {'genome': population[chosen], 'generation': g,
                          'validation': chosen_validation, **score_dict(scores[chosen])}
            state.stagnant = 0
        else:
            state.stagnant += 1
        elapsed = state.elapsed + clock() - started
        row = {'generation': g, 'best_fitness': top.fitness,
               'mean_fitness': float(np.mean(fitnesses)), 'std_fitness': float(np.std(fitnesses)),
               'best_ever_fitness': max(top.fitness, state.history[-1]['best_ever_fitness'])
               if state.history else top.fitness,
               'validation_fitness': chosen_validation,
               'best_validation_fitness': best_validation(state.best),
               'evaluations': state.evaluations,
               'elapsed_s': round(elapsed, 3)}
        state.history.append(row)
        keep = max(ELITES_KEPT, config.get('test', {}).get('elites', 0))
        state.elites = [{'genome': population[i], 'generation': g, **score_dict(scores[i])}
                        for i in order[:keep]]
        # Bred even after the last generation, so a resume with more generations goes on.
        if strategy is not None:
            strategy.tell(fitnesses)
            state.tells.append(fitnesses)
            state.population = strategy.ask()
            state.rng_state = strategy.rng.bit_generator.state
        else:
            state.population = ga.next_population(
                population, fitnesses, rng, selection.get('tournament_size', 5),
                config.get('mutation_probability', 0.1),
                config.get('crossover_probability', 0.5))
            state.rng_state = rng.bit_generator.state
        state.generation = g + 1
        for reporter in reporters:
            reporter.generation(config, state, row)
    for reporter in reporters:
        reporter.finish(config, state)
    return state


def held_out_test(config, state, evaluator):
    """
    Play `best.json` and the last generation's top elites on held-out episodes (test mode).

    Returns a list of rows: rank ('best' for best.json, then 1..K), training and validation
    fitness, and the test fitness with the behaviour figures (wall contacts, share of steps
    within 15 cm of a wall, mean distance to the ball, share within 10 cm, speed matched).
    """
    test = config.get('test', {})
    count = test.get('elites', 5)
    episodes_count = test.get('episodes', 10)
    elites = state.elites[:count]
    if not episodes_count or state.best is None:
        return []
    episodes = episodes_for(config['seed'], TEST_STREAM, 0, episodes_count, config['steps'])
    tested = [('best', state.best)] + list(enumerate(elites, start=1))
    scores = evaluator.evaluate([entry['genome'] for _, entry in tested], episodes,
                                settings_from_config(config, test=True))
    return [{'rank': rank, 'training_fitness': entry['fitness'],
             'validation_fitness': entry.get('validation'),
             'test_episodes': episodes_count, **score_dict(score)}
            for (rank, entry), score in zip(tested, scores)]
