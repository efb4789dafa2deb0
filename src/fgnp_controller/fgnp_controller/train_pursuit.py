"""
`ros2 run fgnp_controller train_pursuit`: pre-train the Fuzzy-RL ball-pursuit model.

Episodes run on the fgnp_sim core in process (no DDS): the robot drives at a constant speed,
steered by the model epsilon-greedily, and learns from the pursuit reward cos(angle_to_ball).
Since the GNP drives the node at every speed level, the episodes cycle through the levels
S1..S4. Three choices make the signal learnable (each measured against the old training at
one speed, one decision per 1/60 s step, on the walled field):

* a decision holds for `hold` control steps (0.1 s), so the actions differ by more than the
  solver noise in the angle they lead to (one step of a 15-degree steer moves the bearing by
  0.04 rad, a cos difference of 0.001);
* the field is open (3 m x 3 m, starts in its central metre): pursuit is learnt apart from
  the walls, which are the GNP's business; an episode that touches a wall ends there, since a
  robot pinned to a wall teaches nothing about facing the ball;
* the learning rate falls linearly from `learning_rate` to a tenth of it.

Seeded: the same arguments give the same model. The model is written as JSON with its seed
and settings.
"""

import argparse
import math
import sys

from fgnp_sim.observation import observe
from fgnp_sim.parameters import WorldConfig
from fgnp_sim.world import World
import numpy as np
from tqdm import tqdm

from .fql import default_partition, FuzzyQModel
from .genome import PAPER_SPEED_LEVELS


SPEED_LEVELS = PAPER_SPEED_LEVELS  # m/s: S1..S4, the levels the GNP drives the node at
# The open field of training and of the learning test: walls far from where pursuit happens.
OPEN_FIELD = WorldConfig(field_length=3.0, field_width=3.0, start_wall_clearance=1.0)


def train(episodes=1000, steps=300, seed=0, speeds=SPEED_LEVELS, steering_gain=10.0,
          epsilon_start=0.5, epsilon_end=0.02, learning_rate=0.1, discount=0.0, hold=6,
          rules=9, max_angular_speed=20.0, world_config=OPEN_FIELD, progress=False):
    """Train a model (episode k at speed speeds[k % len]); return it with its settings."""
    centers, actions = default_partition(rules)
    model = FuzzyQModel(centers, actions, learning_rate=learning_rate, discount=discount)
    world = World(world_config)
    seeds = np.random.SeedSequence(seed)
    placement_seeds = seeds.spawn(1)[0].generate_state(episodes, dtype=np.uint64).tolist()
    rng = np.random.default_rng(seeds.spawn(2)[1])
    speeds = tuple(float(v) for v in speeds)
    bar = tqdm(range(episodes), desc='train_pursuit', unit='episode', disable=not progress)
    for episode in bar:
        fraction = episode / max(1, episodes - 1)
        epsilon = epsilon_start + (epsilon_end - epsilon_start) * fraction
        model.learning_rate = learning_rate * (1.0 - 0.9 * fraction)
        speed = speeds[episode % len(speeds)]
        state = world.reset(seed=placement_seeds[episode])
        x = _angle(world, state)
        for _ in range(max(1, steps // hold)):
            steering, firing = model.explore(x, rng, epsilon)
            angular = min(max(steering * steering_gain, -max_angular_speed), max_angular_speed)
            touched = False
            for _ in range(hold):
                state, _ = world.step(speed, angular)
                touched = touched or state.wall_contact
            x = _angle(world, state)
            model.update(firing, x)
            if touched:
                break
        bar.set_postfix(epsilon=f'{epsilon:.3f}')
    model.learning_rate = learning_rate
    model.training = {
        'command': 'ros2 run fgnp_controller train_pursuit', 'seed': seed,
        'episodes': episodes, 'steps': steps, 'speeds': list(speeds), 'hold': hold,
        'steering_gain': steering_gain, 'epsilon_start': epsilon_start,
        'epsilon_end': epsilon_end, 'learning_rate': learning_rate, 'discount': discount,
        'rules': rules, 'field': [world_config.field_length, world_config.field_width],
        'reward': 'cos(angle_to_ball)',
    }
    return model


def _angle(world, state):
    return observe(state.robot_x, state.robot_y, state.robot_theta, state.ball_x,
                   state.ball_y, world.half_length, world.half_width).angle_to_ball


def mean_abs_angle(model, seeds, steps=300, speed=0.5, steering_gain=10.0,
                   max_angular_speed=20.0, world_config=OPEN_FIELD):
    """Return the mean |angle_to_ball| (rad) over the second half of greedy episodes."""
    world = World(world_config)
    values = []
    for seed in seeds:
        state = world.reset(seed=seed)
        for step in range(steps):
            x = _angle(world, state)
            if step >= steps // 2:
                values.append(abs(x))
            angular = min(max(model.greedy(x) * steering_gain, -max_angular_speed),
                          max_angular_speed)
            state, _ = world.step(speed, angular)
    return float(np.mean(values))


def main(argv=None):
    """Parse arguments, train, write the model."""
    parser = argparse.ArgumentParser(
        prog='train_pursuit', description='Pre-train the Fuzzy-RL ball-pursuit model.')
    parser.add_argument('-o', '--output', required=True, help='model JSON file to write')
    parser.add_argument('--episodes', type=int, default=1000)
    parser.add_argument('--steps', type=int, default=300, help='control steps per episode')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--speeds', type=float, nargs='+', default=list(SPEED_LEVELS),
                        metavar='M_PER_S', help='robot speeds, cycled over the episodes')
    parser.add_argument('--hold', type=int, default=6,
                        help='control steps each decision holds while training')
    parser.add_argument('--rules', type=int, default=9, help='fuzzy sets over the angle')
    args = parser.parse_args(argv)
    if args.episodes < 1 or args.steps < 1 or args.rules < 2 or args.seed < 0 or \
            not 1 <= args.hold <= args.steps or \
            not all(math.isfinite(v) and 0 < v <= 2.0 for v in args.speeds):
        parser.error('episodes and steps must be >= 1, hold in [1, steps], rules >= 2, '
                     'seed >= 0 and every speed in (0, 2] m/s')
    model = train(args.episodes, args.steps, args.seed, args.speeds, hold=args.hold,
                  rules=args.rules, progress=sys.stderr.isatty())
    model.training['command'] = ' '.join(['ros2 run fgnp_controller train_pursuit'] + list(
        argv if argv is not None else sys.argv[1:]))
    model.save(args.output)
    untrained = FuzzyQModel(model.centers, model.actions)
    print(f'wrote {args.output}: mean |angle to ball| over the second half of 5 held-out '
          'open-field episodes, untrained -> trained:')
    for speed in args.speeds:
        before = mean_abs_angle(untrained, range(10**6, 10**6 + 5), args.steps, speed)
        after = mean_abs_angle(model, range(10**6, 10**6 + 5), args.steps, speed)
        print(f'  {speed:.2f} m/s: {math.degrees(before):.1f} -> {math.degrees(after):.1f} deg')
    print(f'  greedy steering with the ball dead ahead: {math.degrees(model.greedy(0.0)):.1f} '
          'deg')
    return 0


if __name__ == '__main__':
    sys.exit(main())
