"""
Fuzzy Q-learning (Glorennec and Jouffe): the one learner of every Fuzzy-RL node.

A model has one or more inputs, each partitioned by triangular sets peaking at its `centers`
(a strong partition: each set falls to 0 at its neighbours' peaks, so along one input at most
two sets fire and their degrees sum to 1). A rule is one set of every input; its firing degree
is the product of its sets' degrees, so at most 2^n rules fire and their degrees sum to 1.
Each rule i holds a q-value q[i, a] for every candidate action `actions[a]`, a tuple with one
value per output. For an input x with firing degrees phi_i:

* each fired rule chooses an action a_i among its candidates (greedily, or epsilon-greedily
  when exploring: a uniform draw among them); a rule's candidates are every action, or the
  subset a trainer kept (`keep_best`: the actions it learnt to value most there, so that
  exploring in test mode tries what training found plausible, not every action anywhere);
* an output combined by `mean` is the firing-weighted mean sum_i phi_i * actions[a_i];
  one combined by `strongest` is the value of the action of the most strongly fired rule
  (a discrete output, such as a speed level, stays one of its levels);
* Q(x) = sum_i phi_i q[i, a_i], and V(x') = sum_i phi'_i max_a q[i, a] (a among i's
  candidates);
* after the reward r, with delta = r + discount * V(x') - Q(x) (r - Q(x) when the step ended
  the episode), each fired rule learns q[i, a_i] += learning_rate * delta * phi_i.

What the inputs and outputs mean, and the reward, belong to a behaviour
(`fgnp_controller.behaviours`); the model only names them. Version 1 documents (one input,
`angle_to_ball`, one output, `steering`) are read as such.
"""

from bisect import bisect_right
import itertools
import math
from typing import NamedTuple

import numpy as np

FORMAT = 'fgnp-fuzzy-rl'
VERSION = 2
COMBINES = ('mean', 'strongest')
MAX_MAGNITUDE = 1e12  # no angle, rate or q-value of a working model comes near this
MAX_INPUTS = 6  # 2^6 = 64 rules fire at once
MAX_RULES = 100000
MAX_ACTIONS = 1000


def _finite_float(value):
    try:
        return math.isfinite(float(value)) and abs(float(value)) <= MAX_MAGNITUDE
    except OverflowError:
        return False


class ModelError(ValueError):
    """A Fuzzy-RL model document that is not valid."""


class FuzzyInput(NamedTuple):
    """One input of a model: the feature it reads and the peaks of its sets."""

    name: str
    centers: tuple


class FuzzyOutput(NamedTuple):
    """One output of a model: its name and how the fired rules' actions combine."""

    name: str
    combine: str = 'mean'


STEERING = FuzzyOutput('steering', 'mean')  # rad: the pursuit node's one output


class Firing(NamedTuple):
    """Which rules fired for one input, with what degree, and the action each chose."""

    rules: tuple
    degrees: tuple
    actions: tuple


def pursuit_reward(angle_to_ball):
    """Return the ball-pursuit reward: +1 facing the ball, -1 facing away."""
    return math.cos(angle_to_ball)


def _name(value, what):
    if not isinstance(value, str) or not 0 < len(value) <= 100:
        raise ModelError(f'{what} must be a name of 1 to 100 characters')
    return value


class FuzzyQModel:
    """A fuzzy Q-learning model; see the module docstring."""

    def __init__(self, inputs, actions, q=None, learning_rate=0.1, discount=0.9,
                 training=None, outputs=(STEERING,), candidates=None):
        """
        Build a model; `q` defaults to zeros (rules x actions).

        `inputs`: (name, centers) pairs; `outputs`: (name, combine) pairs; `actions`: one
        tuple of output values each (a plain number for a model of one output);
        `candidates`: per rule, the indices of the actions it may choose (None: all).
        """
        self.inputs = tuple(FuzzyInput(_name(name, 'an input name'),
                                       tuple(float(c) for c in centers))
                            for name, centers in inputs)
        self.outputs = tuple(FuzzyOutput(_name(name, 'an output name'), combine)
                             for name, combine in outputs)
        if not 1 <= len(self.inputs) <= MAX_INPUTS:
            raise ModelError(f'a model has 1 to {MAX_INPUTS} inputs, got {len(self.inputs)}')
        if not self.outputs:
            raise ModelError('a model has at least one output')
        for output in self.outputs:
            if output.combine not in COMBINES:
                raise ModelError(f"output '{output.name}' combines by one of "
                                 f"{', '.join(COMBINES)}, got {output.combine!r}")
        for fuzzy_input in self.inputs:
            centers = fuzzy_input.centers
            if len(centers) < 2 or any(b <= a for a, b in zip(centers, centers[1:])):
                raise ModelError(f"input '{fuzzy_input.name}': centers must be at least two "
                                 'strictly increasing numbers')
        width = len(self.outputs)
        self.actions = tuple(
            (float(a),) if width == 1 and not isinstance(a, (list, tuple)) else
            tuple(float(v) for v in a) for a in actions)
        if not 0 < len(self.actions) <= MAX_ACTIONS:
            raise ModelError(f'actions must be 1 to {MAX_ACTIONS} tuples')
        if any(len(a) != width for a in self.actions):
            raise ModelError(f'every action holds {width} value(s), one per output')
        self.shape = tuple(len(i.centers) for i in self.inputs)
        rules = math.prod(self.shape)
        if rules > MAX_RULES:
            raise ModelError(f'a model has at most {MAX_RULES} rules, got {rules}')
        shape = (rules, len(self.actions))
        self.q = np.zeros(shape) if q is None else np.array(q, dtype=float)
        if self.q.shape != shape:
            raise ModelError(f'q must have {shape[0]} rows of {shape[1]} values, '
                             f'got shape {self.q.shape}')
        values = (*(c for i in self.inputs for c in i.centers),
                  *(v for a in self.actions for v in a), learning_rate, discount)
        if not all(math.isfinite(v) for v in values) or not np.all(np.isfinite(self.q)):
            raise ModelError('every number of a Fuzzy-RL model must be finite')
        if not (0.0 <= learning_rate <= 1.0 and 0.0 <= discount <= 1.0):
            raise ModelError('learning_rate and discount must be in [0, 1], got '
                             f'{learning_rate} and {discount}')
        self.learning_rate = float(learning_rate)
        self.discount = float(discount)
        self.training = dict(training or {})
        self.candidates = None if candidates is None else _candidates(candidates, shape)
        self.skipped_updates = 0  # updates refused because they left the finite range
        self._strides = tuple(math.prod(self.shape[k + 1:]) for k in range(len(self.shape)))
        self._corners = tuple(itertools.product((0, 1), repeat=len(self.shape)))
        # Each corner's rule offset from the lower corner: sum of bit * stride.
        self._corner_offsets = tuple(sum(b * s for b, s in zip(corner, self._strides))
                                     for corner in self._corners)
        # Per output: its value in every action, and whether the strongest rule decides.
        self._columns = tuple((tuple(a[k] for a in self.actions), o.combine == 'strongest')
                              for k, o in enumerate(self.outputs))
        self._pursuit_like = len(self.inputs) == 1 and self.outputs[0].combine == 'mean' and \
            len(self.outputs) == 1
        self._greedy_action = [0] * rules
        self._best_value = [0.0] * rules
        self._refresh(range(rules))

    @property
    def names(self):
        """Return (input names, output names)."""
        return tuple(i.name for i in self.inputs), tuple(o.name for o in self.outputs)

    def _refresh(self, rules):
        # Each rule's greedy action: the first of its largest q-values among its candidates,
        # as numpy's argmax picks it (max keeps the first of equals), without numpy's
        # per-call cost on a row this short (learning online refreshes at every step).
        q, candidates = self.q, self.candidates
        for rule in rules:
            row = q[rule].tolist()
            allowed = range(len(row)) if candidates is None else candidates[rule]
            best = max(allowed, key=row.__getitem__)
            self._greedy_action[rule] = best
            self._best_value[rule] = row[best]

    def keep_best(self, count):
        """
        Restrict every trained rule's candidates to its `count` best actions by q-value.

        A rule whose q-values are all still 0 (training never reached it) keeps every
        action. The greedy policy is unchanged (each rule's best action is kept); what
        changes is what exploring can try. Ties go to the lower action index.
        """
        if not 1 <= count <= len(self.actions):
            raise ModelError(f'a rule keeps 1 to {len(self.actions)} actions, got {count}')
        kept = []
        for row in self.q:
            if not np.any(row):
                kept.append(tuple(range(len(self.actions))))
            else:
                kept.append(tuple(sorted(np.argsort(-row, kind='stable')[:count].tolist())))
        self.candidates = tuple(kept)
        self._refresh(range(len(self.q)))

    # -- inference -------------------------------------------------------------------------

    def fire(self, x):
        """Return (rules, degrees) that the input values `x` (one per input) fire."""
        parts = []
        for fuzzy_input, value in zip(self.inputs, x):
            centers = fuzzy_input.centers
            if value <= centers[0]:
                parts.append((0, 1.0, 0.0))
            elif value >= centers[-1]:
                parts.append((len(centers) - 2, 0.0, 1.0))
            else:
                i = bisect_right(centers, value) - 1
                upper = (value - centers[i]) / (centers[i + 1] - centers[i])
                parts.append((i, 1.0 - upper, upper))
        if len(parts) == 1:
            i, low, high = parts[0]
            return (i, i + 1), (low, high)
        # The corners in itertools.product order (the first input's bit most significant),
        # each degree the product of its inputs' weights taken in input order (1.0 * w0 * w1
        # ...), so every rule and degree is the one a corner-by-corner loop gives.
        base, degrees = 0, (1.0,)
        for (i, low, high), stride in zip(parts, self._strides):
            base += i * stride
            degrees = tuple(w for d in degrees for w in (d * low, d * high))
        return tuple(base + offset for offset in self._corner_offsets), degrees

    def _combine(self, degrees, chosen):
        outputs = []
        for values, strongest in self._columns:
            if strongest:
                outputs.append(values[chosen[degrees.index(max(degrees))]])
            else:
                outputs.append(sum(d * values[a] for d, a in zip(degrees, chosen)))
        return tuple(outputs)

    def greedy(self, x):
        """Return the greedy outputs (a tuple) for the input values `x`."""
        if self._pursuit_like:
            # One input, one averaged output (the pursuit node, at every step of evolution):
            # the same sum as below, without building the firing.
            centers = self.inputs[0].centers
            value, values, best = x[0], self._columns[0][0], self._greedy_action
            if value <= centers[0]:
                return (values[best[0]],)
            if value >= centers[-1]:
                return (values[best[-1]],)
            i = bisect_right(centers, value) - 1
            upper = (value - centers[i]) / (centers[i + 1] - centers[i])
            return ((1.0 - upper) * values[best[i]] + upper * values[best[i + 1]],)
        rules, degrees = self.fire(x)
        best = self._greedy_action
        return self._combine(degrees, [best[r] for r in rules])

    def explore(self, x, rng, epsilon):
        """Return (outputs, Firing): each fired rule explores with probability epsilon."""
        rules, degrees = self.fire(x)
        chosen = []
        candidates = self.candidates
        for rule in rules:
            if epsilon > 0.0 and rng.random() < epsilon:
                if candidates is None:
                    chosen.append(int(rng.integers(len(self.actions))))
                else:
                    allowed = candidates[rule]
                    chosen.append(allowed[int(rng.integers(len(allowed)))])
            else:
                chosen.append(self._greedy_action[rule])
        return self._combine(degrees, chosen), Firing(rules, degrees, tuple(chosen))

    def value(self, x):
        """Return V(x) = sum_i phi_i max_a q[i, a], a among rule i's candidates."""
        rules, degrees = self.fire(x)
        best = self._best_value
        return sum(d * best[r] for r, d in zip(rules, degrees))

    # -- learning --------------------------------------------------------------------------

    def update(self, firing, next_x, reward, terminal=False):
        """
        Learn from one step: `firing` from `explore`, `next_x` the input values that followed.

        `terminal`: the step ended the episode (no value follows). Returns the TD error.
        """
        q = self.q
        predicted = sum(d * q[r, a] for r, d, a in zip(*firing))
        if terminal:
            delta = reward - predicted
        else:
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
        self._refresh(firing.rules)
        return float(delta)

    # -- documents -------------------------------------------------------------------------

    def to_dict(self):
        """Return the model as a JSON-ready dict."""
        document = {
            'format': FORMAT, 'version': VERSION,
            'inputs': [{'name': i.name, 'centers': list(i.centers)} for i in self.inputs],
            'outputs': [{'name': o.name, 'combine': o.combine} for o in self.outputs],
            'actions': [list(a) for a in self.actions],
            'q': self.q.tolist(), 'learning_rate': self.learning_rate,
            'discount': self.discount, 'training': self.training,
        }
        if self.candidates is not None:
            document['candidates'] = [list(c) for c in self.candidates]
        return document

    @classmethod
    def from_dict(cls, document):
        """Build a model from a dict (version 1 or 2), or raise ModelError naming the fault."""
        if not isinstance(document, dict):
            raise ModelError('a Fuzzy-RL model must be a JSON object')
        version = document.get('version')
        if document.get('format') != FORMAT or version not in (1, VERSION) or \
                isinstance(version, bool):
            raise ModelError(f"a Fuzzy-RL model needs format '{FORMAT}' and version 1 or "
                             f'{VERSION}')
        if version == 1:
            # One input, angle_to_ball (rad); the actions are steering angles (rad).
            for key in ('centers', 'actions'):
                if not isinstance(document.get(key), list):
                    raise ModelError(f"'{key}' must be a list")
            inputs = [{'name': 'angle_to_ball', 'centers': document['centers']}]
            outputs = [{'name': STEERING.name, 'combine': STEERING.combine}]
            actions = [[a] for a in document['actions']]
        else:
            inputs, outputs, actions = (document.get(k) for k in ('inputs', 'outputs',
                                                                  'actions'))
            for key, value in (('inputs', inputs), ('outputs', outputs), ('actions', actions)):
                if not isinstance(value, list):
                    raise ModelError(f"'{key}' must be a list")
            if not all(isinstance(i, dict) and isinstance(i.get('centers'), list)
                       for i in inputs):
                raise ModelError("every input is {'name': ..., 'centers': [numbers]}")
            if not all(isinstance(o, dict) for o in outputs):
                raise ModelError("every output is {'name': ..., 'combine': ...}")
            if not all(isinstance(a, list) for a in actions):
                raise ModelError("'actions' must be a list of lists of numbers")
        rows = document.get('q')
        if not isinstance(rows, list) or not all(isinstance(row, list) for row in rows):
            raise ModelError("'q' must be a list of lists of numbers")
        numbers = [document.get('learning_rate', 0.1), document.get('discount', 0.9),
                   *(c for i in inputs for c in i['centers']),
                   *(v for a in actions for v in a), *(v for row in rows for v in row)]
        if not all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in numbers):
            raise ModelError('a Fuzzy-RL model holds numbers only')
        # An integer too large for a float would raise OverflowError deep in numpy.
        if not all(_finite_float(v) for v in numbers):
            raise ModelError('every number of a Fuzzy-RL model must be finite and within '
                             f'+-{MAX_MAGNITUDE:g}')
        candidates = document.get('candidates')
        if candidates is not None and (not isinstance(candidates, list) or not all(
                isinstance(c, list) and all(isinstance(a, int) and not isinstance(a, bool)
                                            for a in c) for c in candidates)):
            raise ModelError("'candidates' must be a list of lists of action indices")
        try:
            return cls([(i.get('name'), i['centers']) for i in inputs], actions, rows,
                       document.get('learning_rate', 0.1), document.get('discount', 0.9),
                       document.get('training'),
                       [(o.get('name'), o.get('combine', 'mean')) for o in outputs],
                       candidates)
        except (TypeError, ValueError, OverflowError) as error:
            raise ModelError(str(error)) from None

    def copy(self):
        """Return an independent model with the same values (online learning changes one)."""
        return FuzzyQModel([tuple(i) for i in self.inputs], self.actions, self.q.copy(),
                           self.learning_rate, self.discount, self.training,
                           [tuple(o) for o in self.outputs], self.candidates)

    def save(self, path):
        """Write the model as JSON."""
        from .jsonio import write_json_atomic
        write_json_atomic(path, self.to_dict())

    @classmethod
    def load(cls, path):
        """Read a model from a JSON file."""
        from .jsonio import read_json
        return cls.from_dict(read_json(path))


def _candidates(candidates, shape):
    # Per rule, a non-empty list of distinct action indices in range, kept sorted.
    rules, actions = shape
    if len(candidates) != rules:
        raise ModelError(f"'candidates' must hold one list per rule ({rules}), "
                         f'got {len(candidates)}')
    kept = []
    for allowed in candidates:
        allowed = tuple(sorted(int(a) for a in allowed))
        if not allowed or len(set(allowed)) != len(allowed) or allowed[0] < 0 or \
                allowed[-1] >= actions:
            raise ModelError('every rule has at least one candidate, each a distinct action '
                             f'index from 0 to {actions - 1}')
        kept.append(allowed)
    return tuple(kept)


def default_partition(rules=9, actions_deg=(-90, -60, -30, -15, 0, 15, 30, 60, 90)):
    """Return (centers, actions) in rad: `rules` sets evenly over [-pi, pi], the actions."""
    centers = np.linspace(-math.pi, math.pi, rules).tolist()
    return centers, [math.radians(a) for a in actions_deg]
