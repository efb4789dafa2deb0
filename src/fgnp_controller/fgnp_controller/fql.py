"""
Fuzzy Q-learning (Glorennec and Jouffe): the Fuzzy-RL ball-pursuit system.

The input, `angle_to_ball` (rad), is partitioned by triangular sets peaking at `centers`
(a strong partition: each set falls to 0 at its neighbours' peaks, so at most two rules fire
and their degrees sum to 1). Each rule i holds a q-value q[i, a] for every candidate steering
angle `actions[a]` (rad). For an input x with firing degrees phi_i:

* each rule chooses an action a_i (greedily, or epsilon-greedily when exploring);
* the output is the firing-weighted mean  sum_i phi_i * actions[a_i];
* Q(x) = sum_i phi_i q[i, a_i], and V(x') = sum_i phi'_i max_a q[i, a];
* after the reward r, with delta = r + discount * V(x') - Q(x), each fired rule learns
  q[i, a_i] += learning_rate * delta * phi_i.

The reward is the ball-pursuit reward of the paper: cos(angle_to_ball) after the step.
"""

from bisect import bisect_right
import math
from typing import NamedTuple

import numpy as np

FORMAT = 'fgnp-fuzzy-rl'
VERSION = 1


MAX_MAGNITUDE = 1e12  # no angle, rate or q-value of a working model comes near this


def _finite_float(value):
    try:
        return math.isfinite(float(value)) and abs(float(value)) <= MAX_MAGNITUDE
    except OverflowError:
        return False


class ModelError(ValueError):
    """A Fuzzy-RL model document that is not valid."""


class Firing(NamedTuple):
    """Which rules fired for one input, with what degree, and the action each chose."""

    rules: tuple
    degrees: tuple
    actions: tuple


def pursuit_reward(angle_to_ball):
    """Return the ball-pursuit reward: +1 facing the ball, -1 facing away."""
    return math.cos(angle_to_ball)


class FuzzyQModel:
    """A fuzzy Q-learning model over one input; see the module docstring."""

    def __init__(self, centers, actions, q=None, learning_rate=0.1, discount=0.9,
                 training=None):
        """Build a model; `q` defaults to zeros (rules x actions)."""
        self.centers = tuple(float(c) for c in centers)
        self.actions = tuple(float(a) for a in actions)
        if len(self.centers) < 2 or any(b <= a for a, b in zip(self.centers, self.centers[1:])):
            raise ModelError('centers must be at least two strictly increasing numbers')
        if not self.actions:
            raise ModelError('actions must not be empty')
        shape = (len(self.centers), len(self.actions))
        self.q = np.zeros(shape) if q is None else np.array(q, dtype=float)
        if self.q.shape != shape:
            raise ModelError(f'q must have {shape[0]} rows of {shape[1]} values, '
                             f'got shape {self.q.shape}')
        values = (*self.centers, *self.actions, learning_rate, discount)
        if not all(math.isfinite(v) for v in values) or not np.all(np.isfinite(self.q)):
            raise ModelError('every number of a Fuzzy-RL model must be finite')
        if not (0.0 <= learning_rate <= 1.0 and 0.0 <= discount <= 1.0):
            raise ModelError('learning_rate and discount must be in [0, 1], got '
                             f'{learning_rate} and {discount}')
        self.learning_rate = float(learning_rate)
        self.discount = float(discount)
        self.training = dict(training or {})
        self.skipped_updates = 0  # updates refused because they left the finite range
        self._refresh_greedy()

    def _refresh_greedy(self):
        best = np.argmax(self.q, axis=1)
        self._greedy_action = best.tolist()
        self._greedy_angle = [self.actions[a] for a in self._greedy_action]
        self._best_value = self.q[np.arange(len(self.centers)), best].tolist()

    # -- inference -------------------------------------------------------------------------

    def fire(self, x):
        """Return the (first rule, degree of it, degree of the next) that x fires."""
        centers = self.centers
        if x <= centers[0]:
            return 0, 1.0, 0.0
        if x >= centers[-1]:
            return len(centers) - 2, 0.0, 1.0
        i = bisect_right(centers, x) - 1
        upper = (x - centers[i]) / (centers[i + 1] - centers[i])
        return i, 1.0 - upper, upper

    def greedy(self, x):
        """Return the greedy steering angle (rad) for input x (rad)."""
        i, low, high = self.fire(x)
        angles = self._greedy_angle
        return low * angles[i] + high * angles[i + 1]

    def explore(self, x, rng, epsilon):
        """Return (steering angle, Firing): each rule explores with probability epsilon."""
        i, low, high = self.fire(x)
        chosen = []
        for rule in (i, i + 1):
            if epsilon > 0.0 and rng.random() < epsilon:
                chosen.append(int(rng.integers(len(self.actions))))
            else:
                chosen.append(self._greedy_action[rule])
        steering = low * self.actions[chosen[0]] + high * self.actions[chosen[1]]
        return steering, Firing((i, i + 1), (low, high), tuple(chosen))

    def value(self, x):
        """Return V(x) = sum_i phi_i max_a q[i, a]."""
        i, low, high = self.fire(x)
        return low * self._best_value[i] + high * self._best_value[i + 1]

    # -- learning --------------------------------------------------------------------------

    def update(self, firing, next_x, reward=None):
        """
        Learn from one step: `firing` from `explore`, `next_x` the input that followed.

        The reward defaults to the pursuit reward cos(next_x). Returns the TD error.
        """
        if reward is None:
            reward = pursuit_reward(next_x)
        q = self.q
        predicted = sum(d * q[r, a] for r, d, a in zip(*firing))
        delta = reward + self.discount * self.value(next_x) - predicted
        changes = [(rule, action, q[rule, action] + self.learning_rate * delta * degree)
                   for rule, degree, action in zip(*firing)]
        if not all(_finite_float(value) for _, _, value in changes):
            # A model whose values run away (a learning rate or discount far too large)
            # keeps its last finite values: the update is skipped and counted.
            self.skipped_updates += 1
            return float(delta)
        for rule, action, value in changes:
            q[rule, action] = value
        self._refresh_greedy()
        return float(delta)

    # -- documents -------------------------------------------------------------------------

    def to_dict(self):
        """Return the model as a JSON-ready dict (angles in rad)."""
        return {
            'format': FORMAT, 'version': VERSION, 'input': 'angle_to_ball',
            'centers': list(self.centers), 'actions': list(self.actions),
            'q': self.q.tolist(), 'learning_rate': self.learning_rate,
            'discount': self.discount, 'training': self.training,
        }

    @classmethod
    def from_dict(cls, document):
        """Build a model from a dict, or raise ModelError naming what is wrong."""
        if not isinstance(document, dict):
            raise ModelError('a Fuzzy-RL model must be a JSON object')
        if document.get('format') != FORMAT or document.get('version') != VERSION:
            raise ModelError(f"a Fuzzy-RL model needs format '{FORMAT}' and version {VERSION}")
        for key in ('centers', 'actions', 'q'):
            if not isinstance(document.get(key), list):
                raise ModelError(f"'{key}' must be a list")
        numbers = [document.get('learning_rate', 0.1), document.get('discount', 0.9),
                   *document['centers'], *document['actions']]
        rows = document['q']
        if not all(isinstance(row, list) for row in rows):
            raise ModelError("'q' must be a list of lists of numbers")
        numbers += [v for row in rows for v in row]
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in numbers):
            raise ModelError('a Fuzzy-RL model holds numbers only')
        # An integer too large for a float would raise OverflowError deep in numpy.
        if not all(_finite_float(v) for v in numbers):
            raise ModelError('every number of a Fuzzy-RL model must be finite and within '
                             f'+-{MAX_MAGNITUDE:g}')
        try:
            return cls(document['centers'], document['actions'], rows,
                       document.get('learning_rate', 0.1), document.get('discount', 0.9),
                       document.get('training'))
        except (TypeError, ValueError, OverflowError) as error:
            raise ModelError(str(error)) from None

    def copy(self):
        """Return an independent model with the same values (online learning changes one)."""
        return FuzzyQModel(self.centers, self.actions, self.q.copy(), self.learning_rate,
                           self.discount, self.training)

    def save(self, path):
        """Write the model as JSON."""
        from .jsonio import write_json_atomic
        write_json_atomic(path, self.to_dict())

    @classmethod
    def load(cls, path):
        """Read a model from a JSON file."""
        from .jsonio import read_json
        return cls.from_dict(read_json(path))


def default_partition(rules=9, actions_deg=(-90, -60, -30, -15, 0, 15, 30, 60, 90)):
    """Return (centers, actions) in rad: `rules` sets evenly over [-pi, pi], the actions."""
    centers = np.linspace(-math.pi, math.pi, rules).tolist()
    return centers, [math.radians(a) for a in actions_deg]
