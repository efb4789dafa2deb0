"""
Algorithm 1 of the paper: the fitness of one episode, from its sequence of world states.

A pure function of the states (their `command` gives the commanded speed), so every backend
scores alike. The per-step terms use each state after a control step (steps 1..N); the final
term uses the last state. Thresholds come from the config in the paper's units (cm, as
printed) and are converted to SI here, once.

    every control step:
        if distance_to_wall < Dw1:
            if angle_from_wall <= -90 deg or angle_from_wall > 90 deg: F += Fa1 + pursuit
            else:                                                      F += pursuit
        if the commanded speed is the level the ball distance asks for:   F += Fa2
        if distance_to_wall < Dw2:                                         F -= Fa3
        if distance_to_ball grew since the previous step:                  F -= Fa4
    after the last step:  F += Fa5 - Fa6 * distance_to_ball (cm)

"Grew" means by more than `moving_away_tolerance_cm` (default 0.01 cm, a tenth of a
millimetre): a robot stalled against the ball or a wall jitters by micrometres in the contact
solver, and the literal `> 0` would count that as moving away (about -1,500 an episode).
0 gives the literal reading.

`pursuit` is cos(angle_to_ball). With `pursuit_every_step` it counts at every step instead
of only near a wall (the other reading of the paper's nesting; off by default).

Beside the fitness, every score carries the behaviour it stands for (Algorithm 1 can be gamed,
so fitness is never reported alone): wall-contact steps, the share of steps within Dw2 of a
wall, the mean distance to the ball, the share of steps within Db1 of it, and the share of
steps whose commanded speed is the level the ball distance asks for.
"""

from dataclasses import asdict, dataclass
import math
from typing import NamedTuple

from fgnp_controller.genome import PAPER_BALL_DISTANCES_CM, PAPER_SPEED_LEVELS
from fgnp_sim.observation import observe_arrays
from fgnp_sim.units import CM, cm_to_m
from fgnp_sim.world import STATE_INDEX
import numpy as np

_RX, _RY, _RT = STATE_INDEX['robot_x'], STATE_INDEX['robot_y'], STATE_INDEX['robot_theta']
_BX, _BY = STATE_INDEX['ball_x'], STATE_INDEX['ball_y']
_CMD = STATE_INDEX['command_linear']
_CONTACT = STATE_INDEX['wall_contact']
SPEED_TOLERANCE = 1e-6  # m/s: a commanded speed within this of a level is that level


@dataclass(frozen=True)
class FitnessConfig:
    """The thresholds of Algorithm 1 in the paper's units (speeds m/s, distances cm)."""

    speed_levels: tuple = PAPER_SPEED_LEVELS  # S1..S4, m/s
    ball_distances_cm: tuple = tuple(float(d) for d in PAPER_BALL_DISTANCES_CM)  # Db1..Db3
    wall_distances_cm: tuple = (20.0, 15.0)  # Dw1, Dw2, cm
    adjustments: tuple = (20.0, 6.0, 50.0, 15.0, 500.0, 10.0)  # Fa1..Fa6
    pursuit_every_step: bool = False
    moving_away_tolerance_cm: float = 0.01  # growth of the ball distance that is moving away

    def __post_init__(self):
        """Check counts, order and finiteness, naming what is wrong."""
        checks = (
            ('speed_levels', 4), ('ball_distances_cm', 3), ('wall_distances_cm', 2),
            ('adjustments', 6))
        for name, count in checks:
            values = getattr(self, name)
            if len(values) != count or not all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                    for v in values):
                raise ValueError(f'fitness.{name} must be {count} finite numbers, got {values}')
            object.__setattr__(self, name, tuple(float(v) for v in values))
        if list(self.ball_distances_cm) != sorted(self.ball_distances_cm):
            raise ValueError('fitness.ball_distances_cm must increase')
        if not isinstance(self.pursuit_every_step, bool):
            raise ValueError('fitness.pursuit_every_step must be true or false')
        tolerance = self.moving_away_tolerance_cm
        if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)) or \
                not 0.0 <= tolerance <= 100.0:
            raise ValueError('fitness.moving_away_tolerance_cm must be a number in [0, 100], '
                             f'got {tolerance!r}')
        object.__setattr__(self, 'moving_away_tolerance_cm', float(tolerance))

    @property
    def ball_distances(self):
        """Db1..Db3 in m."""
        return tuple(cm_to_m(d) for d in self.ball_distances_cm)

    @property
    def wall_distances(self):
        """Dw1, Dw2 in m."""
        return tuple(cm_to_m(d) for d in self.wall_distances_cm)

    def as_dict(self):
        """Return the config as plain data (lists)."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}


BREAKDOWN_TERMS = ('wall_bonus', 'pursuit_reward', 'speed_match', 'wall_penalty',
                   'moving_away_penalty', 'final_distance')


BEHAVIOUR_FIGURES = ('wall_contacts', 'wall_share', 'mean_distance', 'near_share',
                     'speed_share')


class EpisodeScore(NamedTuple):
    """The fitness of one episode, its Algorithm 1 terms, and the behaviour figures."""

    fitness: float
    breakdown: dict  # term -> contribution (penalties negative); they sum to `fitness`
    wall_contacts: int  # steps with a robot-wall contact
    mean_distance: float  # m, mean distance to the ball over steps 1..N
    near_share: float  # share of steps 1..N within Db1 (10 cm) of the ball
    wall_share: float = 0.0  # share of steps 1..N within Dw2 (15 cm) of a wall
    speed_share: float = 0.0  # share of steps 1..N at the speed level the distance asks for
    # The population standard deviation of the episodes' fitnesses (one episode: 0).
    fitness_spread: float = 0.0


def state_matrix(states):
    """Return states (core `State` tuples, or rows in STATE_FIELDS order) as a float matrix."""
    return np.asarray(states, dtype=float)


def score_episode(states, config, half_length, half_width):
    """Score one episode: `states` from step 0 to the last, as `state_matrix` accepts."""
    matrix = state_matrix(states)
    if matrix.ndim != 2 or len(matrix) < 2:
        raise ValueError('an episode needs the step-0 state and at least one step')
    fa1, fa2, fa3, fa4, fa5, fa6 = config.adjustments
    dw1, dw2 = config.wall_distances
    obs = observe_arrays(matrix[:, _RX], matrix[:, _RY], matrix[:, _RT], matrix[:, _BX],
                         matrix[:, _BY], half_length, half_width)
    distance = obs['distance_to_ball']
    steps = slice(1, None)
    wall_distance = obs['distance_to_wall'][steps]
    angle = obs['angle_from_wall'][steps]
    pursuit = np.cos(obs['angle_to_ball'][steps])
    near_wall = wall_distance < dw1
    facing_away = (angle <= -math.pi / 2) | (angle > math.pi / 2)
    pursuit_counted = pursuit if config.pursuit_every_step else np.where(near_wall, pursuit, 0.0)

    d = distance[steps]
    db1, db2, db3 = config.ball_distances
    wanted = np.select([d < db1, d < db2, d < db3], config.speed_levels[:3],
                       config.speed_levels[3])
    speed_match = np.abs(matrix[steps, _CMD] - wanted) <= SPEED_TOLERANCE

    very_near_wall = wall_distance < dw2
    moving_away = np.diff(distance) > cm_to_m(config.moving_away_tolerance_cm)
    breakdown = {
        'wall_bonus': fa1 * float(np.count_nonzero(near_wall & facing_away)),
        'pursuit_reward': float(np.sum(pursuit_counted)),
        'speed_match': fa2 * float(np.count_nonzero(speed_match)),
        'wall_penalty': -fa3 * float(np.count_nonzero(very_near_wall)),
        'moving_away_penalty': -fa4 * float(np.count_nonzero(moving_away)),
        'final_distance': fa5 - fa6 * float(distance[-1]) / CM,
    }
    total = math.fsum(breakdown[term] for term in BREAKDOWN_TERMS)
    return EpisodeScore(total, breakdown, int(np.count_nonzero(matrix[steps, _CONTACT])),
                        float(np.mean(d)), float(np.mean(d < db1)),
                        float(np.mean(very_near_wall)), float(np.mean(speed_match)))


def mean_score(scores):
    """Average episode scores of one individual: fitness, each term and the metrics."""
    count = len(scores)
    breakdown = {t: math.fsum(s.breakdown[t] for s in scores) / count for t in BREAKDOWN_TERMS}
    fitness = math.fsum(s.fitness for s in scores) / count
    spread = math.sqrt(math.fsum((s.fitness - fitness) ** 2 for s in scores) / count)
    return EpisodeScore(fitness, breakdown,
                        sum(s.wall_contacts for s in scores),
                        math.fsum(s.mean_distance for s in scores) / count,
                        math.fsum(s.near_share for s in scores) / count,
                        math.fsum(s.wall_share for s in scores) / count,
                        math.fsum(s.speed_share for s in scores) / count, spread)


def pooled_score(first, first_count, second, second_count):
    """
    Pool two mean scores of one individual over `first_count` and `second_count` episodes.

    The same as `mean_score` of all their episodes: means weighted by the counts, wall
    contacts summed, the spread the standard deviation of the pooled episodes.
    """
    count = first_count + second_count
    parts = ((first, first_count), (second, second_count))

    def pooled(value):
        return math.fsum(value(s) * n for s, n in parts) / count

    fitness = pooled(lambda s: s.fitness)
    spread = math.sqrt(pooled(lambda s: s.fitness_spread ** 2 + (s.fitness - fitness) ** 2))
    breakdown = {t: pooled(lambda s: s.breakdown[t]) for t in BREAKDOWN_TERMS
                 if t in first.breakdown and t in second.breakdown}
    return EpisodeScore(fitness, breakdown, first.wall_contacts + second.wall_contacts,
                        pooled(lambda s: s.mean_distance), pooled(lambda s: s.near_share),
                        pooled(lambda s: s.wall_share), pooled(lambda s: s.speed_share),
                        spread)
