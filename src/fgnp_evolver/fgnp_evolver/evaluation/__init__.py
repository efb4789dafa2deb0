"""
Evaluation behind one interface: `evaluator.evaluate(genomes, episodes) -> [EpisodeScore]`.

An `Episode` is the pair of seeds that fixes it (placement and ball kicks; branch draws and
exploration) and its length. Every backend plays the same episodes and scores them with the
same Algorithm 1 function, so for the same genome and seeds the fitness is the same:
`local` (process pool, no DDS), `cluster` (Dask) and `ros` (episodes over services).
"""

from dataclasses import dataclass, field
from typing import NamedTuple

from fgnp_controller.episode import run_episode
from fgnp_controller.interpreter import Program
from fgnp_sim.parameters import WorldConfig
from fgnp_sim.world import World
import numpy as np

from ..fitness import FitnessConfig, mean_score, score_episode

# The seed streams of a run: its episodes, its GA's draws, and its restarts' seeds.
TRAIN_STREAM, TEST_STREAM, GA_STREAM, VALIDATION_STREAM, RESAMPLE_STREAM = 1, 2, 3, 4, 5
RESTART_STREAM = 6


class Episode(NamedTuple):
    """One episode: `world_seed` (ResetEpisode.seed), `controller_seed` (LoadGenome.seed)."""

    world_seed: int
    controller_seed: int
    steps: int


def episodes_for(run_seed, stream, index, count, steps):
    """
    Return `count` episodes of a stream (training generation, or held-out test).

    Seeds come from SeedSequence(run_seed, spawn_key=(stream, index)): the training episodes of
    generation g are (TRAIN_STREAM, g), the validation episodes that pick `best.json`
    (VALIDATION_STREAM, 0), the held-out test episodes (TEST_STREAM, 0), the more episodes the
    top of generation g plays (RESAMPLE_STREAM, g), so no two of them share a seed sequence.
    """
    words = np.random.SeedSequence(run_seed, spawn_key=(stream, index)).generate_state(
        2 * count, dtype=np.uint64).tolist()
    return [Episode(words[2 * k], words[2 * k + 1], steps) for k in range(count)]


@dataclass(frozen=True)
class EvaluationSettings:
    """How an episode is played and scored (the same on every backend)."""

    fitness: FitnessConfig = field(default_factory=FitnessConfig)
    world: dict = field(default_factory=dict)  # WorldConfig values; empty: the defaults
    learn: bool = False  # the controller's test mode (online learning)
    epsilon: float = 0.0
    branch_mode: str = 'sample'


_worlds = {}


def _world(settings):
    key = tuple(sorted(settings.world.items()))
    if key not in _worlds:
        _worlds[key] = World(WorldConfig.from_mapping(settings.world))
    return _worlds[key]


def play_controller(controller, episodes, settings):
    """Play any controller with reset/step/finish (a baseline) on the episodes; scores."""
    world = _world(settings)
    return [score_episode(run_episode(world, controller, e.world_seed, e.controller_seed,
                                      e.steps), settings.fitness, world.half_length,
                          world.half_width) for e in episodes]


def play_episodes(genome, episodes, settings, trace=False):
    """
    Play a genome on the episodes in order, in this process, with one Program.

    One Program for all of them, so in test mode the Fuzzy-RL nodes keep learning from one
    episode to the next. Returns [(states, EpisodeScore, active nodes)]; the active nodes,
    (id, type) per step, only with `trace`.
    """
    world = _world(settings)
    config = world.config
    program = Program(genome, learn=settings.learn, epsilon=settings.epsilon,
                      branch_mode=settings.branch_mode,
                      max_angular_speed=config.max_angular_speed, record_trace=trace)
    types = dict(zip(program.ids, program.types))
    played = []
    for episode in episodes:
        states = run_episode(world, program, episode.world_seed, episode.controller_seed,
                             episode.steps)
        score = score_episode(states, settings.fitness, world.half_length, world.half_width)
        active = [(node_id, types[node_id]) for node_id in program.trace] if trace else None
        played.append((states, score, active))
    return played


def evaluate_genome(genome, episodes, settings):
    """Play a genome on each episode in this process; return its mean EpisodeScore."""
    return mean_score([score for _, score, _ in play_episodes(genome, episodes, settings)])


class BackendError(RuntimeError):
    """A backend that cannot start as asked (a missing extra, an unreachable scheduler)."""


class Evaluator:
    """The interface of every backend."""

    def evaluate(self, genomes, episodes, settings):
        """Return one mean EpisodeScore per genome, in order."""
        raise NotImplementedError

    def close(self):
        """Release processes, connections and nodes."""

    def __enter__(self):
        """Use as a context manager."""
        return self

    def __exit__(self, *exc):
        """Close on leaving the block."""
        self.close()
