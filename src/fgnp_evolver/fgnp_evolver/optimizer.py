"""
The optimizers of the evolution loop, behind one ask/tell interface.

As evosax and pycma shape theirs: an optimizer proposes the first population
(`initial_population`), may improve a scored population (`improve`: Algorithm 2's hill
climbing is the GA's own business, a no-op elsewhere), and is told the fitness of the
population it proposed, answering with the next one (`tell`). The loop of
`fgnp_evolver.evolution` evaluates, validates, records and checkpoints without knowing which
optimizer runs. An optimizer keeps what a checkpoint needs in the run's `EvolutionState`
(`rng_state`, and `tells` for one that is rebuilt by replay), so a resumed run ends as an
uninterrupted one. The run's `optimizer` setting names one of OPTIMIZERS; a third optimizer
is a new module and a line there.
"""

import importlib

# RunSettings.optimizer -> (module, class)
OPTIMIZERS = {
    'gnp': ('fgnp_evolver.gnp_optimizer', 'GnpOptimizer'),  # Algorithm 2, the paper's GA
    'cmaes': ('fgnp_evolver.neuroevolution', 'CmaesOptimizer'),  # arm (e)
}


class Optimizer:
    """The interface; `__init__(settings, state)` takes up a run at `state` (fresh or resumed)."""

    def __init__(self, settings, state):
        """Take up the run of RunSettings `settings` at `state`: its generator, its replay."""
        self.settings = settings

    @classmethod
    def initial_population(cls, settings):
        """Return (the first population of genomes, the generator state after drawing it)."""
        raise NotImplementedError

    def improve(self, generation, population, scores, evaluate, state):
        """
        Return (population, scores, evaluations per episode used) after improving a generation.

        `evaluate(genomes)` scores candidates on the generation's episodes. By default
        nothing changes.
        """
        return population, scores, 0

    def tell(self, population, fitnesses, state):
        """Take the fitness of the population it proposed; return the next population."""
        raise NotImplementedError


def optimizer_class(settings):
    """Return the Optimizer class that the run's `optimizer` setting names."""
    module, name = OPTIMIZERS[settings.optimizer]
    return getattr(importlib.import_module(module), name)
