"""
Algorithm 2's optimizer: random GNP genomes, hill climbing of the top, then breeding.

Every draw comes from one numpy Generator, seeded from the run seed's GA stream and kept in
the run's state after each generation (`rng_state`), so a resumed run draws what an
uninterrupted one would. The operators themselves are `fgnp_evolver.ga`'s.
"""

from fgnp_controller import genome as genomes
import numpy as np

from . import ga
from .evaluation import GA_STREAM
from .fitness import FitnessConfig
from .optimizer import Optimizer


class GnpOptimizer(Optimizer):
    """The paper's GA over GNP genomes, with hill climbing every few generations."""

    def __init__(self, config, state):
        """Take up the generator where the state left it."""
        super().__init__(config, state)
        self.rng = np.random.default_rng()
        self.rng.bit_generator.state = state.rng_state
        self.climbing = config.get('hill_climbing', {})
        self.tournament_size = config.get('selection', {}).get('tournament_size', 5)
        self.mutation_probability = config.get('mutation_probability', 0.1)
        self.crossover_probability = config.get('crossover_probability', 0.5)

    @classmethod
    def initial_population(cls, config):
        """Return random genomes of the config's node set, drawn from the run seed."""
        rng = np.random.default_rng(np.random.SeedSequence(config['seed'],
                                                           spawn_key=(GA_STREAM,)))
        genome_config = config.get('genome', {})
        settings = {'model': genome_config.get('fuzzy_rl_model', genomes.DEFAULT_MODEL),
                    'steering_gain': genome_config.get('steering_gain',
                                                       genomes.DEFAULT_STEERING_GAIN)}
        fitness = FitnessConfig(**config.get('fitness', {}))
        settings['speed_levels'] = fitness.speed_levels
        settings['speed_thresholds'] = fitness.ball_distances
        settings['judgement_sets'] = dict(genomes.DEFAULT_JUDGEMENT_SETS,
                                          **genome_config.get('judgement_sets', {}))
        population = [genomes.random_genome(genome_config['instances'], rng,
                                            tuple(genome_config.get('time_range', (1, 5))),
                                            **settings)
                      for _ in range(config['population'])]
        return population, rng.bit_generator.state

    def improve(self, generation, population, scores, evaluate, state):
        """Hill-climb the top every `every` generations and on stagnation (Algorithm 2)."""
        climbing = self.climbing
        every, stagnation = climbing.get('every', 0), climbing.get('stagnation', 0)
        if not (climbing.get('top', 0) and climbing.get('budget', 0) and (
                (every and (generation + 1) % every == 0) or
                (stagnation and state.stagnant >= stagnation))):
            return population, scores, 0
        used_in_all = 0
        for index in ga.ranking([s.fitness for s in scores])[:climbing['top']]:
            population[index], scores[index], used = ga.hill_climb(
                population[index], scores[index], evaluate, climbing['budget'], self.rng)
            used_in_all += used
        state.stagnant = 0
        return population, scores, used_in_all

    def tell(self, population, fitnesses, state):
        """Breed the next generation: elites, tournament selection, mutation, crossover."""
        children = ga.next_population(population, fitnesses, self.rng, self.tournament_size,
                                      self.mutation_probability, self.crossover_probability)
        state.rng_state = self.rng.bit_generator.state
        return children
