"""
The evolution loop (Algorithm 2) over an explicit state, with side effects in reporters.

A generation g: play every individual on the generation's common episodes, hill-climb the top
elites every `every` generations and on stagnation, play the top `selection.resample_top` on
more episodes and rank again on all of theirs (if set), score the top `validation.top` on the
fixed validation episodes, record, breed generation g + 1 (elites, mutants, crossover
children), write the checkpoint.

Why resample: a program that locks up against a wall in 2 to 5 episodes in 100 (a loop of
nodes that leave the command as it is) is seen in one evaluation of 3 episodes in 7 to 17, so
the top that breeding draws from is full of them; on 13 episodes a generation it is seen in
one in 4 to 2.

`best.json` is picked on validation episodes, not by the best single training score: with
few training episodes per individual, the best training score of 10,000 individuals is mostly
a lucky episode. Every generation the top `validation.top` play the validation episodes (the
same every generation, a seed stream of their own, apart from training and test); the one
that touched no wall there comes first, then the best validation mean (`pick_key`). The
`validation.finalists` best of the whole run by that order are kept; after the last
generation they play `validation.pick_episodes` more episodes (a stream of their own again,
enough that a rare wall contact shows), and best.json is the finalist that touched no wall
there, then the best mean (the paper picked by watching the top 5 elites). The validation
episodes are played greedily and frozen, as training is, unless `validation.mode` is `test`:
then in the controller's test mode, as the pick and the held-out episodes are, so that the
finalists are the programs that hold up under its exploration (the population is still
played, ranked and bred frozen and greedy; the validation order also decides the best so far,
whose stagnation starts hill climbing).

The checkpoint after generation g holds the bred population of generation g + 1 and the GA
generator's state, so `--resume` starts with generation g + 1 and ends exactly where an
uninterrupted run ends.
"""

from dataclasses import asdict, dataclass, field
import time

import numpy as np

from . import ga
from .evaluation import (episodes_for, RESAMPLE_STREAM, TEST_STREAM, TRAIN_STREAM,
                         VALIDATION_STREAM)
from .fitness import pooled_score
from .optimizer import optimizer_class
from .settings import Validation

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
    finalists: list = field(default_factory=list)  # the run's best candidates by pick_key
    pick: list = field(default_factory=list)  # the finalists on the pick episodes, in order
    picked: dict = None  # the final pick (best.json), after the last generation
    pick_mode: str = None  # the mode the pick was played in (None: none, or training)

    def to_dict(self):
        """Return the state as plain JSON data."""
        return asdict(self)


def score_dict(score):
    """Return an EpisodeScore as plain data."""
    return {'fitness': score.fitness, 'breakdown': dict(score.breakdown),
            'wall_contacts': score.wall_contacts, 'wall_share': score.wall_share,
            'mean_distance': score.mean_distance, 'near_share': score.near_share,
            'speed_share': score.speed_share}


def initial_state(settings):
    """Return generation 0: the optimizer's first population, drawn from the run seed."""
    population, rng_state = optimizer_class(settings).initial_population(settings)
    return EvolutionState(0, population, rng_state)


class Reporter:
    """Hooks around the loop; every method is optional."""

    def start(self, settings, state):
        """Begin (or resume) at `state.generation`, of a run of RunSettings `settings`."""

    def generation(self, settings, state, row):
        """Record a generation that was evaluated (the next is bred); `row` is its history."""

    def finish(self, settings, state):
        """Close after the last generation."""


def best_validation(best):
    """Return the validation mean of a `state.best` (a run without validation: its fitness)."""
    return best.get('validation', best['fitness'])


def pick_key(candidate):
    """Order candidates: no wall contact on validation first, then the validation mean."""
    return (candidate.get('validation_wall_contacts', 0) == 0, best_validation(candidate))


def validation_episodes(settings):
    """Return the run's validation episodes (the same every generation), maybe none."""
    if settings.validation is None:
        return []
    return episodes_for(settings.seed, VALIDATION_STREAM, 0, settings.validation.episodes,
                        settings.steps)


def pick_episodes(settings):
    """Return the episodes the finalists play for the final pick, maybe none."""
    if settings.validation is None or not settings.validation.pick_episodes:
        return []
    return episodes_for(settings.seed, VALIDATION_STREAM, 1,
                        settings.validation.pick_episodes, settings.steps)


def _keep_finalists(finalists, candidates, count):
    # The `count` best distinct genomes by pick_key; an earlier one wins a tie.
    kept = list(finalists)
    for candidate in candidates:
        if all(candidate['genome'] != other['genome'] for other in kept):
            kept.append(candidate)
    kept.sort(key=pick_key, reverse=True)  # stable: the earlier first among equals
    return kept[:count]


def chosen(state):
    """Return the individual best.json holds: the final pick, else the best so far."""
    return state.picked or state.best


def final_pick(settings, state, evaluator):
    """
    Play the finalists on the pick episodes; make the first by pick_key `state.picked`.

    The finalists play in `validation.pick_mode`: by default the controller's test mode,
    the mode its held-out episodes are played in (a contact that exploration causes shows
    there, not in greedy play). `state.pick` gets one row per finalist (its generation,
    validation figures and the pick's), in the finalists' order. Without pick episodes
    nothing is picked (best.json is the best so far). The pick's episodes are not counted in
    `state.evaluations`, which a longer run resumed from here goes on counting as an
    uninterrupted one.
    """
    episodes = pick_episodes(settings)
    if not state.finalists or not episodes:
        return state
    mode = settings.validation.pick_mode
    scores = evaluator.evaluate([f['genome'] for f in state.finalists], episodes,
                                settings.evaluation(test=mode == 'test'))
    rows = [{'finalist': k + 1, 'generation': f['generation'],
             'validation_fitness': f['validation'],
             'validation_wall_contacts': f['validation_wall_contacts'],
             'pick_fitness': score.fitness, 'pick_wall_contacts': score.wall_contacts,
             'pick_mean_distance': score.mean_distance, 'pick_wall_share': score.wall_share}
            for k, (f, score) in enumerate(zip(state.finalists, scores))]
    winner = max(range(len(rows)), key=lambda k: (
        rows[k]['pick_wall_contacts'] == 0, rows[k]['pick_fitness'], -k))
    for k, row in enumerate(rows):
        row['picked'] = k == winner
    state.pick = rows
    state.picked = dict(state.finalists[winner], pick=rows[winner])
    state.pick_mode = mode
    return state


def expected_pick_mode(settings):
    """Return the mode the run's final pick is played in (None: the run has no pick)."""
    validation = settings.validation
    return validation.pick_mode if validation and validation.pick_episodes else None


def picked_in_another_mode(settings, state):
    """Return whether a finished run was picked in another mode than its settings' own."""
    # A checkpoint written before the pick had a mode was picked in training mode; a
    # finished one without a pick is picked too.
    return bool(state.generation == settings.generations and state.finalists and
                expected_pick_mode(settings) not in (None, state.pick_mode or 'training'))


def resample(settings, generation, population, scores, order, evaluator, training):
    """
    Play the top `resample_top` of `order` on `resample_episodes` more episodes.

    Their scores pool the generation's episodes and these (`pooled_score`); the others keep
    theirs. Returns (scores, evaluations used).
    """
    selection = settings.selection
    top = order[:selection.resample_top]
    episodes = episodes_for(settings.seed, RESAMPLE_STREAM, generation,
                            selection.resample_episodes, settings.steps)
    more = evaluator.evaluate([population[i] for i in top], episodes, training)
    scores = list(scores)
    for i, score in zip(top, more):
        scores[i] = pooled_score(scores[i], settings.episodes, score, len(episodes))
    return scores, len(top) * len(episodes)


def evolve(settings, evaluator, state=None, reporters=(), clock=time.monotonic):
    """Run (or continue) an evolution of RunSettings to its generations; the final state."""
    state = state or initial_state(settings)
    # Algorithm 2's GA or arm (e)'s CMA-ES (`fgnp_evolver.optimizer`): the loop below is
    # the same for both.
    optimizer = optimizer_class(settings)(settings, state)
    validation = validation_episodes(settings)
    finalists = settings.validation.finalists if settings.validation else \
        Validation.finalists
    training = settings.evaluation()
    validating = settings.evaluation(
        test=settings.validation is not None and settings.validation.mode == 'test')
    started = clock()
    for reporter in reporters:
        reporter.start(settings, state)
    if picked_in_another_mode(settings, state):
        # A finished run of an earlier protocol (picked in training mode): only the pick is
        # played again, and its files rewritten.
        final_pick(settings, state, evaluator)
        for reporter in reporters:
            reporter.generation(settings, state, state.history[-1])
    while state.generation < settings.generations:
        g = state.generation
        state.picked, state.pick, state.pick_mode = None, [], None  # picked again at its end
        episodes = episodes_for(settings.seed, TRAIN_STREAM, g, settings.episodes,
                                settings.steps)
        population = state.population
        scores = list(evaluator.evaluate(population, episodes, training))
        state.evaluations += len(population) * len(episodes)
        population, scores, used = optimizer.improve(
            g, population, scores,
            lambda candidates: evaluator.evaluate(candidates, episodes, training), state)
        state.evaluations += used * len(episodes)
        fitnesses = [s.fitness for s in scores]
        # The selection's order: the fitness, or no wall contact first (selection.contacts_first)
        ranked = [settings.selection.key(s) for s in scores]
        order = ga.ranking(ranked)
        if settings.selection.resample_top:
            scores, used = resample(settings, g, population, scores, order, evaluator,
                                    training)
            state.evaluations += used
            ranked = [settings.selection.key(s) for s in scores]
            order = ga.ranking(ranked)
        top = scores[order[0]]
        if validation:
            # The top by training fitness, scored on the validation episodes; the first of
            # them by pick_key (the earlier rank on a tie) competes with the best so far.
            ranks = order[:settings.validation.top]
            checked = evaluator.evaluate([population[i] for i in ranks], validation,
                                         validating)
            state.evaluations += len(ranks) * len(validation)
            candidates = [{'genome': population[i], 'generation': g,
                           'validation': score.fitness,
                           'validation_wall_contacts': score.wall_contacts,
                           **score_dict(scores[i])} for i, score in zip(ranks, checked)]
        else:
            candidates = [{'genome': population[order[0]], 'generation': g,
                           'validation': top.fitness,
                           'validation_wall_contacts': top.wall_contacts, **score_dict(top)}]
        first = max(range(len(candidates)), key=lambda k: (pick_key(candidates[k]), -k))
        first = candidates[first]
        state.finalists = _keep_finalists(state.finalists, candidates, finalists)
        if state.best is None or pick_key(first) > pick_key(state.best):
            state.best = first
            state.stagnant = 0
        else:
            state.stagnant += 1
        elapsed = state.elapsed + clock() - started
        row = {'generation': g, 'best_fitness': top.fitness,
               'mean_fitness': float(np.mean(fitnesses)), 'std_fitness': float(np.std(fitnesses)),
               'best_ever_fitness': max(top.fitness, state.history[-1]['best_ever_fitness'])
               if state.history else top.fitness,
               'validation_fitness': first['validation'],
               'validation_wall_contacts': first['validation_wall_contacts'],
               'best_validation_fitness': best_validation(state.best),
               'best_validation_wall_contacts': state.best['validation_wall_contacts'],
               'evaluations': state.evaluations,
               'elapsed_s': round(elapsed, 3)}
        state.history.append(row)
        keep = max(ELITES_KEPT, settings.test.elites)
        state.elites = [{'genome': population[i], 'generation': g, **score_dict(scores[i])}
                        for i in order[:keep]]
        # Bred even after the last generation, so a resume with more generations goes on.
        state.population = optimizer.tell(population, ranked, state)
        state.generation = g + 1
        if state.generation == settings.generations:
            final_pick(settings, state, evaluator)
        for reporter in reporters:
            reporter.generation(settings, state, row)
    for reporter in reporters:
        reporter.finish(settings, state)
    return state


def held_out_episodes(settings, count=None):
    """Return the run's held-out test episodes (a seed stream of their own), or `count`."""
    count = settings.test.episodes if count is None else count
    return episodes_for(settings.seed, TEST_STREAM, 0, count, settings.steps)


def held_out_test(settings, state, evaluator):
    """
    Play `best.json` and the last generation's top elites on held-out episodes (test mode).

    Returns a list of rows: rank ('best' for best.json, then 1..K), training and validation
    fitness, and the test fitness with the behaviour figures (wall contacts, share of steps
    within 15 cm of a wall, mean distance to the ball, share within 10 cm, speed matched).
    """
    elites = state.elites[:settings.test.elites]
    if not settings.test.episodes or state.best is None:
        return []
    tested = [('best', chosen(state))] + list(enumerate(elites, start=1))
    scores = evaluator.evaluate([entry['genome'] for _, entry in tested],
                                held_out_episodes(settings), settings.evaluation(test=True))
    return [{'rank': rank, 'training_fitness': entry['fitness'],
             'validation_fitness': entry.get('validation'),
             'test_episodes': settings.test.episodes, **score_dict(score)}
            for (rank, entry), score in zip(tested, scores)]
