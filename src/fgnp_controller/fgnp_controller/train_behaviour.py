"""
`ros2 run fgnp_controller train_behaviour --behaviour NAME`: pre-train a Fuzzy-RL node.

One trainer for every learned behaviour (`fgnp_controller.behaviours`): episodes run on the
fgnp_sim core in process (no DDS), each from the behaviour's start distribution; the model
acts epsilon-greedily, a decision holds for `hold` control steps (so the actions differ by
more than the solver noise in what they lead to), and it learns from the behaviour's reward.
An episode ends when the reward says so, or at a wall contact (unless the behaviour learns
to get off a wall, `Training.ends_at_contact`); one that starts past its goal
(`Behaviour.done`) is skipped. Epsilon falls linearly from
`epsilon_start` to `epsilon_end`, the learning rate from `learning_rate` to a tenth of it; the
written model keeps `online_learning_rate` for learning online in test mode. A behaviour that
outputs no speed (the pursuit) drives at its `speeds`, cycled over the episodes.

Seeded: the same arguments give the same model (the shipped ones are the default recipe with
seed 0). The model is written as JSON with its behaviour, seed and settings.
`train_pursuit` is `train_behaviour --behaviour pursuit`.
"""

import argparse
from dataclasses import asdict, replace
import math
import sys

import numpy as np
from tqdm import tqdm

from .behaviours import (ARRIVED, BEHAVIOURS, escaped, GREW, KEEP_WITHIN, NEAR,
                         observation_of, OUT_OF_BAND, S1, touched_ball, WALL_BAND)
from .fql import FuzzyQModel
from .genome import DEFAULT_STEERING_GAIN

MAX_ANGULAR_SPEED = 20.0  # rad/s: the simulator's default turn-rate limit
ESCAPE_STEPS = 60  # control steps (1 s): escape_wall's figure counts an escape within this


def untrained_model(behaviour):
    """Return a model of the behaviour's partition and actions with every q-value 0."""
    return FuzzyQModel(behaviour.inputs, behaviour.actions, outputs=behaviour.outputs)


def warm_model(behaviour, start):
    """
    Return a model of the behaviour that starts from the trained model `start`.

    `start`'s inputs must be the behaviour's first inputs and its actions the behaviour's
    first actions: each of its rules' q-values is copied to every rule that adds a set of the
    other inputs, and an action it lacks starts at the rule's least value.
    """
    model = untrained_model(behaviour)
    count = len(start.inputs)
    if [tuple(i) for i in start.inputs] != [tuple(i) for i in model.inputs[:count]] or \
            start.actions != model.actions[:len(start.actions)]:
        raise ValueError(f'a {behaviour.name} model cannot start from a model of other '
                         'inputs or actions')
    copies = math.prod(model.shape[count:])
    q = np.repeat(start.q, copies, axis=0)
    extra = len(model.actions) - len(start.actions)
    model.q = np.hstack([q, np.repeat(q.min(axis=1, keepdims=True), extra, axis=1)])
    return FuzzyQModel(model.inputs, model.actions, model.q, outputs=model.outputs)


def world_command(change, drive_speed, gain=DEFAULT_STEERING_GAIN,
                  max_angular_speed=MAX_ANGULAR_SPEED):
    """Return the (linear m/s, angular rad/s) a CommandChange asks for, as the interpreter."""
    linear = drive_speed if change.speed is None else change.speed
    angular = min(max(change.steering * gain, -max_angular_speed), max_angular_speed)
    return linear, angular


def train(behaviour, seed=0, progress=False, **settings):
    """Train a model of `behaviour`; `settings` override fields of its `Training`."""
    from fgnp_sim.world import World
    training = replace(behaviour.training, **settings)
    episodes, hold = training.episodes, training.hold
    if training.warm_start:
        from .genome import installed_model
        model = warm_model(behaviour, installed_model(training.warm_start))
    else:
        model = untrained_model(behaviour)
    model.learning_rate, model.discount = training.learning_rate, training.discount
    world = World(behaviour.world)
    seeds = np.random.SeedSequence(seed)
    start_seeds = seeds.spawn(1)[0].generate_state(episodes, dtype=np.uint64).tolist()
    rng = np.random.default_rng(seeds.spawn(2)[1])
    speeds = tuple(float(v) for v in training.speeds) or (0.0,)
    features, command, reward_of = behaviour.features, behaviour.command, behaviour.reward
    bar = tqdm(range(episodes), desc=f'train {behaviour.name}', unit='episode',
               disable=not progress)
    for episode in bar:
        fraction = episode / max(1, episodes - 1)
        epsilon = training.epsilon_start + (
            training.epsilon_end - training.epsilon_start) * fraction
        model.learning_rate = training.learning_rate * (1.0 - 0.9 * fraction)
        drive = speeds[episode % len(speeds)]
        observation = observation_of(world, behaviour.start(world, start_seeds[episode]))
        if behaviour.done(observation):
            continue  # a start past the episode's goal teaches nothing (nor does it online)
        x = features(observation)
        for _ in range(max(1, training.steps // hold)):
            outputs, firing = model.explore(x, rng, epsilon)
            change = command(observation, outputs, DEFAULT_STEERING_GAIN)
            linear, angular = world_command(change, drive)
            touched = False
            for _ in range(hold):
                state, _ = world.step(linear, angular)
                touched = touched or state.wall_contact
            after = observation_of(world, state)
            reward, ended = reward_of(observation, after, change)
            x = features(after)
            model.update(firing, x, reward, ended)
            observation = after
            if ended or (touched and training.ends_at_contact):
                break
        bar.set_postfix(epsilon=f'{epsilon:.3f}')
    if training.candidates:
        model.keep_best(training.candidates)
    model.learning_rate = training.online_learning_rate
    model.training = {
        'command': f'ros2 run fgnp_controller train_behaviour --behaviour {behaviour.name}',
        'behaviour': behaviour.name, 'seed': seed, **asdict(training),
        'speeds': list(training.speeds), 'steering_gain': DEFAULT_STEERING_GAIN,
        'field': [behaviour.world.field_length, behaviour.world.field_width],
        'reward': (behaviour.reward.__doc__ or '').strip(),
    }
    return model


def figures(behaviour, model, seeds, steps=300, speed=S1, epsilon=0.0):
    """
    Play episodes of the behaviour from its start distribution; return its figures.

    Greedy; with `epsilon` in (0, 1] as in test mode but frozen: each fired rule explores
    among its candidates with that probability, drawn from a generator of the episode's seed
    of its own (not the start's).

    A decision every control step, as in a GNP; an episode stops where its reward ends it
    (approach_ball arriving, escape_wall out of the band, hold_ball losing or touching the
    ball) or after `steps`. `speed` (m/s) drives a behaviour that sets none. Figures: the
    mean |angle to the ball| over the second half of the steps played (rad); shares of
    episodes that arrived within ARRIVED at S1 untouched, touched the ball, touched a wall,
    escaped (facing away, OUT_OF_BAND out, within ESCAPE_STEPS); shares of the `steps` of
    every episode within NEAR of the ball, with a growing distance, within WALL_BAND of a wall,
    touching a wall (`at_wall`), within KEEP_WITHIN of the ball out of the band (`kept`),
    within OUT_OF_BAND of a wall facing away (`faced_away`, where Algorithm 1 pays Fa1).
    """
    from fgnp_sim.world import World
    world = World(behaviour.world)
    counts = dict.fromkeys(('arrived', 'touched', 'contact', 'escaped', 'near', 'grew',
                            'band', 'at_wall', 'kept', 'faced_away'), 0)
    if not 0.0 <= epsilon <= 1.0:  # NaN too
        raise ValueError(f'epsilon must be in [0, 1], got {epsilon}')
    angles = []
    for seed in seeds:
        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(1,))) \
            if epsilon > 0.0 else None
        observation = observation_of(world, behaviour.start(world, seed))
        touched = contact = False
        played = []
        for step in range(steps):
            x = behaviour.features(observation)
            outputs = model.explore(x, rng, epsilon)[0] if rng is not None else model.greedy(x)
            change = behaviour.command(observation, outputs, DEFAULT_STEERING_GAIN)
            state, _ = world.step(*world_command(change, speed))
            after = observation_of(world, state)
            played.append(abs(after.angle_to_ball))
            touched = touched or touched_ball(observation, after)
            contact = contact or state.wall_contact
            counts['at_wall'] += state.wall_contact
            counts['near'] += after.distance_to_ball < NEAR
            counts['grew'] += after.distance_to_ball - observation.distance_to_ball > GREW
            counts['band'] += after.distance_to_wall < WALL_BAND
            counts['kept'] += (after.distance_to_ball <= KEEP_WITHIN
                               and after.distance_to_wall >= WALL_BAND)
            counts['faced_away'] += (after.distance_to_wall < OUT_OF_BAND
                                     and abs(after.angle_from_wall) > math.pi / 2)
            _, ended = behaviour.reward(observation, after, change)
            observation = after
            if ended:
                break
        angles.extend(played[len(played) // 2:])
        counts['arrived'] += not touched and observation.distance_to_ball < ARRIVED and \
            change.speed == S1
        counts['escaped'] += not contact and step < ESCAPE_STEPS and escaped(observation)
        counts['touched'] += touched
        counts['contact'] += contact
    episodes = len(seeds)
    result = {key: counts[key] / episodes for key in ('arrived', 'touched', 'contact',
                                                      'escaped')}
    result.update({key: counts[key] / (episodes * steps)
                   for key in ('near', 'grew', 'band', 'at_wall', 'kept', 'faced_away')},
                  mean_abs_angle=float(np.mean(angles)))
    return result


# What the command prints per behaviour: the figures its learning test holds to a bar.
REPORTED = {
    'pursuit': ('mean_abs_angle',),
    'approach_ball': ('arrived', 'touched'),
    'hold_ball': ('near', 'grew', 'touched'),
    'escape_wall': ('escaped', 'contact'),
    'shadow_ball': ('near', 'grew', 'band', 'touched', 'contact'),
    'approach_field': ('arrived', 'touched', 'contact', 'at_wall'),
    'stand_off': ('kept', 'band', 'touched', 'contact', 'faced_away'),
}
HELD_OUT_SEEDS = range(10**6, 10**6 + 20)


def _positive_int(text):
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f'must be a whole number >= 1, got {text}')
    return value


def main(argv=None, behaviour_name=None):
    """Parse arguments, train, write the model, print the figures untrained -> trained."""
    prog = 'train_pursuit' if behaviour_name else 'train_behaviour'
    parser = argparse.ArgumentParser(
        prog=prog, description='Pre-train a Fuzzy-RL behaviour node '
        f"({', '.join(BEHAVIOURS)}).")
    if behaviour_name is None:
        parser.add_argument('--behaviour', required=True, choices=sorted(BEHAVIOURS))
    parser.add_argument('-o', '--output', required=True, help='model JSON file to write')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--episodes', type=_positive_int, help="default: the recipe's")
    parser.add_argument('--steps', type=_positive_int, help='control steps per episode')
    parser.add_argument('--hold', type=_positive_int,
                        help='control steps each decision holds while training')
    parser.add_argument('--speeds', type=float, nargs='+', metavar='M_PER_S',
                        help='robot speeds of a steering-only behaviour, cycled')
    parser.add_argument('--candidates', type=int, metavar='N',
                        help='the best actions each trained rule keeps, the ones exploring '
                        "in test mode may try (0: every action); default: the recipe's")
    args = parser.parse_args(argv)
    behaviour = BEHAVIOURS[behaviour_name or args.behaviour]
    settings = {key: getattr(args, key) for key in ('episodes', 'steps', 'hold', 'candidates')
                if getattr(args, key) is not None}
    if args.speeds is not None:
        settings['speeds'] = tuple(args.speeds)
    steps = settings.get('steps', behaviour.training.steps)
    if args.seed < 0 or settings.get('hold', 1) > steps or not all(
            math.isfinite(v) and 0 < v <= 2.0 for v in settings.get('speeds', (1.0,))):
        parser.error('seed must be >= 0, hold at most steps, every speed in (0, 2] m/s')
    if not 0 <= settings.get('candidates', 0) <= len(behaviour.actions):
        parser.error(f'candidates must be 0 to {len(behaviour.actions)} (the actions of '
                     f'{behaviour.name})')
    model = train(behaviour, args.seed, progress=sys.stderr.isatty(), **settings)
    model.training['command'] = ' '.join([f'ros2 run fgnp_controller {prog}'] + list(
        argv if argv is not None else sys.argv[1:]))
    model.save(args.output)
    print(f'wrote {args.output}: {behaviour.name}, {behaviour.summary}; greedy on '
          f'{len(HELD_OUT_SEEDS)} held-out episodes, untrained -> trained:')
    speeds = settings.get('speeds', behaviour.training.speeds) or (S1,)
    for speed in speeds:
        before = figures(behaviour, untrained_model(behaviour), HELD_OUT_SEEDS, steps, speed)
        after = figures(behaviour, model, HELD_OUT_SEEDS, steps, speed)
        label = f'  at {speed:.2f} m/s: ' if behaviour.name == 'pursuit' else '  '
        print(label + ', '.join(
            f'{key} {_shown(key, before[key])} -> {_shown(key, after[key])}'
            for key in REPORTED[behaviour.name]))
    return 0


def _shown(key, value):
    return f'{math.degrees(value):.1f} deg' if key == 'mean_abs_angle' else f'{100 * value:.0f} %'


def pursuit_main(argv=None):
    """`train_pursuit`: train the pursuit behaviour (the paper's Fuzzy-RL node)."""
    return main(argv, behaviour_name='pursuit')


if __name__ == '__main__':
    sys.exit(main())
