"""
The GNP interpreter: runs a genome one control step at a time.

Per control step (spec section 3):

1. If no processing node is running, follow the graph from the current node: each judgement
   node chooses a branch in zero time (fuzzy branches are drawn from the episode's seeded
   generator with probability equal to the normalised membership, or the largest membership
   wins in `max` mode), until a processing node is reached, which starts its execution time.
2. The running processing node acts once: it may change the speed (m/s) and the steering
   angle (rad). After `time` steps it hands over to its `next` node.
3. The command is the current speed and steering: linear.x = speed (m/s), angular.z =
   steering x steering_gain (rad/s), clamped to the turn-rate limit.

A chain of judgement nodes longer than the number of nodes (a judgement-only cycle) ends the
step with the previous command; `guard_events` counts these. With the genome's `idle` set to
`stop`, such a step, and a step whose processing node changes nothing (the paper's avoid
nodes away from their wall), stops the robot instead (0 m/s, 0 rad/s): a command lasts only
while a node gives it, so a loop of nodes that decide nothing cannot drive the robot into a
wall for the rest of the episode. The speed level and steering are kept for the next node.
With the genome's `idle_wait` as well, a standstill lasts at most that many steps in a row;
then the kept speed level and steering drive again until a node gives a command: such a loop
can no longer park the robot for the rest of the episode, and can again drive it into a wall,
as with `keep`, once the wait is over. With `idle` set to `repeat`, a judgement-only cycle
runs the processing node that acted last once more on the step's observation (the graph
stays where the cycle is): the behaviour lasts until a judgement hands over to another, and
what it commands follows what it sees, where `keep` drives its last command blind (before
any node has acted, the step keeps the first command, as with `keep`). With `idle: stop`,
`idle_wait` and `idle_after_wait: repeat`, a judgement-only cycle stands still for the wait
and then runs the processing node that acted last again, as `repeat` does, for as long as
the cycle holds: the standstill stays (a loop of judgements is first a pause), and what
drives after it follows what the node sees rather than the kept command blind.

The trace holds the id of the node active at each step (for a guard event, the judgement node
where the chain stopped; with `repeat`, the processing node that acted again: only
`guard_events` counts those steps), and `visits` counts how often each node was entered.
"""

import numpy as np

from . import nodes as node_types
from .genome import (KEEP_COMMAND, LEARN_EVERYWHERE, PURSUIT_TYPE, REPEAT_NODE,
                     resolve_models, STOP)

START_KIND, JUDGEMENT_KIND, PROCESSING_KIND = range(3)
SAMPLE, MAX = 'sample', 'max'
_UNIFORM_BATCH = 256
_STANDSTILL = (0.0, 0.0)  # m/s, rad/s


def _uniform_stream(rng):
    # U[0, 1) draws in batches of 256, a batch drawn when the last one is used up, so the
    # draws interleave with the generator's other uses (exploration) at the same points.
    # Its __next__ is the judgements' uniform(): a C call, where a judgement-only cycle
    # draws one at every hop.
    while True:
        yield from rng.random(_UNIFORM_BATCH).tolist()


class Program:
    """An executable individual built from a validated genome."""

    def __init__(self, genome, learn=False, epsilon=0.0, branch_mode=SAMPLE,
                 max_angular_speed=20.0, model=None, record_trace=True):
        """
        Build the nodes of a genome.

        `learn` and `epsilon`: the Fuzzy-RL nodes explore and learn online (test mode);
        otherwise they act greedily and never change (evolution). `model` overrides the
        genome's Fuzzy-RL pursuit model; a learning program always works on its own copies
        (`models`, by learned node type; `model` is the pursuit one).
        """
        if branch_mode not in (SAMPLE, MAX):
            raise ValueError(f"branch_mode must be '{SAMPLE}' or '{MAX}'")
        self.genome = genome
        self.sample = branch_mode == SAMPLE
        self.learn_online = bool(learn)
        self.max_angular_speed = float(max_angular_speed)
        self.steering_gain = float(genome['steering_gain'])
        self.stop_when_idle = genome.get('idle', KEEP_COMMAND) == STOP
        self.repeat_when_idle = genome.get('idle', KEEP_COMMAND) == REPEAT_NODE
        self.idle_wait = genome.get('idle_wait')  # steps; None: a standstill has no limit
        self.repeat_after_wait = self.idle_wait is not None and genome.get(
            'idle_after_wait', KEEP_COMMAND) == REPEAT_NODE
        self.record_trace = record_trace
        models = resolve_models(genome)
        if model is not None:
            models[PURSUIT_TYPE] = model
        if learn:
            models = {kind: m.copy() for kind, m in models.items()}
        self.models = models
        self.model = fuzzy_rl = models[PURSUIT_TYPE]
        sets = {name: tuple(tuple(s['points']) for s in type_sets)
                for name, type_sets in genome['judgement_sets'].items()}
        self.context = node_types.NodeContext(
            tuple(genome['speed_levels']), tuple(genome['speed_thresholds']), sets,
            fuzzy_rl, bool(learn), float(epsilon), self.steering_gain, {}, models,
            genome.get('online_learning', LEARN_EVERYWHERE) == LEARN_EVERYWHERE,
            frozenset(genome.get('frozen_types', ())),
            frozenset(genome.get('stop_at_goal', ())))
        nodes = genome['nodes']
        self.ids = [node['id'] for node in nodes]
        self.types = [node['type'] for node in nodes]
        index = {node_id: i for i, node_id in enumerate(self.ids)}
        self.kinds, self.impls, self.times, self.next, self.branches = [], [], [], [], []
        for node in nodes:
            self.times.append(int(node.get('time', 0)))
            self.next.append(index[node['next']] if 'next' in node else -1)
            self.branches.append([index[t] for t in node.get('branches', ())])
            if node['type'] == node_types.START:
                self.kinds.append(START_KIND)
                self.impls.append(None)
                self.start = len(self.kinds) - 1
                continue
            cls = node_types.node_class(node['type'])
            kind = JUDGEMENT_KIND if issubclass(cls, node_types.JudgementNode) \
                else PROCESSING_KIND
            self.kinds.append(kind)
            self.impls.append(cls(node.get('params', {}), self.context))
        self.processing = [impl for impl, kind in zip(self.impls, self.kinds)
                           if kind == PROCESSING_KIND]
        self.guard_limit = len(nodes)
        self.reset(0)

    def reset(self, seed):
        """Start an episode; every draw of the episode comes from `seed` (int or SeedSequence)."""
        self.rng = np.random.default_rng(seed)
        self._uniform = _uniform_stream(self.rng).__next__
        for impl in self.processing:
            impl.reset(self.rng)
        self.visits = [0] * len(self.kinds)
        self.visits[self.start] = 1
        self.current = self.next[self.start]
        self.remaining = 0
        self.speed = self.context.speed_levels[0]
        self.steering = 0.0
        self.command = (self.speed, 0.0)
        self.trace = []
        self.active = self.start
        self.guard_events = 0
        self.idle_steps = 0  # steps in a row in which no node gave a command
        self.last_processing = -1  # the index of the node that acted last (none yet)
        self.steps = 0
        self._learner = None

    def step(self, observation):
        """Run one control step on an Observation; return the (linear m/s, angular rad/s)."""
        self.steps += 1
        if self._learner is not None:
            self._learner.learn(observation)
            self._learner = None
        node = self.current
        if self.remaining == 0:
            kinds, impls, branches, visits = self.kinds, self.impls, self.branches, self.visits
            uniform, sample, guard_limit = self._uniform, self.sample, self.guard_limit
            hops = 0
            while kinds[node] == JUDGEMENT_KIND:
                visits[node] += 1
                hops += 1
                if hops > guard_limit:
                    # A judgement-only cycle: keep the previous command this step, or stop.
                    self.guard_events += 1
                    self.current = node
                    self.active = node
                    if self.last_processing >= 0 and (self.repeat_when_idle
                                                      or self._wait_is_over()):
                        return self._repeat_last(observation)
                    if self.record_trace:
                        self.trace.append(self.ids[node])
                    if self.stop_when_idle:
                        return self._idle_command()
                    return self.command
                node = branches[node][impls[node].choose(observation, uniform, sample)]
            visits[node] += 1
            self.current = node
            self.remaining = self.times[node]
        change = self._act(node, observation)
        self.last_processing = node
        self.remaining -= 1
        if self.remaining == 0:
            self.current = self.next[node]
        self.active = node
        if self.record_trace:
            self.trace.append(self.ids[node])
        if self.stop_when_idle and change.speed is None and change.steering is None:
            return self._idle_command()
        self.idle_steps = 0
        self.command = self._kept_command()
        return self.command

    def _act(self, node, observation):
        # The processing node acts once on this step's observation.
        impl = self.impls[node]
        change = impl.act(observation)
        if change.speed is not None:
            self.speed = change.speed
        if change.steering is not None:
            self.steering = change.steering
        if self.learn_online and impl.learns:
            self._learner = impl
        return change

    def _repeat_last(self, observation):
        # Idle repeat: the last processing node acts again, the graph stays where it is.
        node = self.last_processing
        self._act(node, observation)
        self.active = node
        if self.record_trace:
            self.trace.append(self.ids[node])
        self.command = self._kept_command()
        return self.command

    def _wait_is_over(self):
        # With idle_after_wait repeat: whether the standstill has lasted its idle_wait steps
        # (idle_steps stays there while the repeated node drives; a node's command resets it).
        return self.repeat_after_wait and self.idle_steps >= self.idle_wait

    def _kept_command(self):
        limit = self.max_angular_speed
        return self.speed, min(max(self.steering * self.steering_gain, -limit), limit)

    def _idle_command(self):
        # Idle stop: stand still, but for no more than idle_wait steps in a row.
        self.idle_steps += 1
        if self.idle_wait is not None and self.idle_steps > self.idle_wait:
            self.command = self._kept_command()
        else:
            self.command = _STANDSTILL
        return self.command

    def finish(self, observation):
        """End the episode on its last observation: a learning node learns from it."""
        if self._learner is not None:
            self._learner.learn(observation)
            self._learner = None

    def active_node(self):
        """Return (id, type) of the node active at the last step."""
        return self.ids[self.active], self.types[self.active]

    def visit_counts(self):
        """Return {node id: visits} of the episode so far."""
        return dict(zip(self.ids, self.visits))
