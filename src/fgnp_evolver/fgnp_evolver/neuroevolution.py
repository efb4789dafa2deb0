"""
Arm (e): CMA-ES over the weights of a fixed neural controller, in the evolution's own loop.

With `optimizer: cmaes` the loop of `fgnp_evolver.evolution` is the same (the generation's
common training episodes, the validation that picks `best.json`, the history, the elites,
the checkpoint, the held-out test); only the population changes hands: CMA-ES (the `cma`
package) proposes `population` weight vectors, each one a genome with one `network` node
(`fgnp_controller.nodes.network`), and is told their training fitness. There is no hill
climbing (a GNP operator): the evaluation budget is set by the generations.

Every draw comes from the run seed's GA stream through an explicit numpy Generator (`cma`'s
`randn` option; its own seeding of numpy's global generator is switched off). A resumed run
rebuilds the strategy by replaying the fitness lists the checkpoint holds (`state.tells`),
never from a pickle: the same asks follow, so the run ends as an uninterrupted one ends.
"""

import math

from fgnp_controller import genome as genomes
from fgnp_controller.nodes.network import WEIGHT_COUNT, WEIGHT_LIMIT
import numpy as np

from .evaluation import GA_STREAM
from .optimizer import Optimizer


class ReplayError(ValueError):
    """A checkpoint whose fitness lists do not lead to its population."""


def network_genome(weights, settings=None):
    """
    Return the genome `start -> network -> network` holding `weights` (101 numbers).

    It carries the model, steering gain and speed levels of RunSettings `settings`
    (None: the genome format's defaults).
    """
    carried = {} if settings is None else {
        'model': settings.genome.fuzzy_rl_model, 'steering_gain': settings.genome.steering_gain,
        'speed_levels': settings.fitness.speed_levels}
    document = genomes.empty_genome(**carried)
    document['nodes'] = [
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'network', 'time': 1, 'next': 1,
         'params': {'weights': [float(w) for w in weights]}}]
    return document


class NetworkStrategy:
    """The CMA-ES of one run: asks for genomes, is told their training fitness."""

    def __init__(self, settings, tells=()):
        """Start from the run seed and replay the fitness lists of earlier generations."""
        import cma
        self.settings = settings
        self.rng = np.random.default_rng(np.random.SeedSequence(settings.seed,
                                                                spawn_key=(GA_STREAM,)))
        rng = self.rng
        options = {
            'popsize': settings.population, 'seed': math.nan,
            'randn': lambda count, size: rng.standard_normal((count, size)),
            'bounds': [-WEIGHT_LIMIT, WEIGHT_LIMIT],
            'verbose': -9, 'verb_log': 0, 'verb_disp': 0,
            # The run stops at its generations, never at a criterion of the strategy.
            'tolfun': 0, 'tolfunhist': 0, 'tolx': 0, 'tolstagnation': 10 ** 9,
            'tolflatfitness': 10 ** 9, 'tolconditioncov': math.inf, 'maxiter': math.inf,
            'tolfunrel': 0}
        self.strategy = cma.CMAEvolutionStrategy(np.zeros(WEIGHT_COUNT), settings.cmaes.sigma,
                                                 options)
        self.asked = None
        for fitnesses in tells:
            self.ask()
            self.tell(fitnesses)

    def ask(self):
        """Return the next generation as genomes."""
        self.asked = self.strategy.ask()
        return [network_genome(x, self.settings) for x in self.asked]

    def tell(self, fitnesses):
        """Tell the last generation's training fitness (Algorithm 1, larger is better)."""
        if self.asked is None or len(fitnesses) != len(self.asked):
            raise ReplayError(f'{len(fitnesses)} fitness values for '
                              f'{0 if self.asked is None else len(self.asked)} individuals')
        self.strategy.tell(self.asked, [-float(f) for f in fitnesses])
        self.asked = None


def resumed_strategy(settings, state):
    """Return the strategy of a checkpoint: replayed, its next ask equal to the population."""
    strategy = NetworkStrategy(settings, state.tells)
    population = strategy.ask()
    if population != state.population or strategy.rng.bit_generator.state != state.rng_state:
        raise ReplayError("the checkpoint's fitness lists do not lead to its population: "
                          'it was not written by this run')
    return strategy


class CmaesOptimizer(Optimizer):
    """Arm (e) behind the loop's interface: CMA-ES asks and is told; no hill climbing."""

    def __init__(self, settings, state):
        """Rebuild the strategy by replaying the state's fitness lists (never a pickle)."""
        super().__init__(settings, state)
        self.strategy = resumed_strategy(settings, state)

    @classmethod
    def initial_population(cls, settings):
        """Return CMA-ES's first networks as genomes, and its generator's state."""
        strategy = NetworkStrategy(settings)
        return strategy.ask(), strategy.rng.bit_generator.state

    def tell(self, population, fitnesses, state):
        """Tell the fitness, keep it for a replay, and ask for the next generation."""
        self.strategy.tell(fitnesses)
        state.tells.append(fitnesses)
        children = self.strategy.ask()
        state.rng_state = self.strategy.rng.bit_generator.state
        return children
