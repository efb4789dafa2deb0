"""
`ros2 run fgnp_controller train_pursuit`: pre-train the Fuzzy-RL ball-pursuit model.

Episodes run on the fgnp_sim core in process (no DDS): the robot drives at a constant speed,
steered by the model epsilon-greedily, and learns from the pursuit reward cos(angle_to_ball)
after every step. Seeded: the same arguments give the same model. The model is written as
JSON with its seed and settings.
"""

import argparse
import math
import sys

from fgnp_sim.observation import observe
from fgnp_sim.world import World
import numpy as np
from tqdm import tqdm

from .fql import default_partition, FuzzyQModel


def train(episodes=600, steps=300, seed=0, speed=0.5, steering_gain=10.0,
          epsilon_start=0.5, epsilon_end=0.02, learning_rate=0.02, discount=0.9,
          rules=9, max_angular_speed=20.0, progress=False):
    """Train a model; return it with its training settings recorded."""
    centers, actions = default_partition(rules)
    model = FuzzyQModel(centers, actions, learning_rate=learning_rate, discount=discount)
    world = World()
    seeds = np.random.SeedSequence(seed)
    placement_seeds = seeds.spawn(1)[0].generate_state(episodes, dtype=np.uint64).tolist()
    rng = np.random.default_rng(seeds.spawn(2)[1])
    bar = tqdm(range(episodes), desc='train_pursuit', unit='episode', disable=not progress)
    for episode in bar:
        fraction = episode / max(1, episodes - 1)
        epsilon = epsilon_start + (epsilon_end - epsilon_start) * fraction
        state = world.reset(seed=placement_seeds[episode])
        x = _angle(world, state)
        for _ in range(steps):
            steering, firing = model.explore(x, rng, epsilon)
            angular = min(max(steering * steering_gain, -max_angular_speed), max_angular_speed)
            state, _ = world.step(speed, angular)
            x = _angle(world, state)
            model.update(firing, x)
        bar.set_postfix(epsilon=f'{epsilon:.3f}')
    model.training = {
        'command': 'ros2 run fgnp_controller train_pursuit', 'seed': seed,
        'episodes': episodes, 'steps': steps, 'speed': speed, 'steering_gain': steering_gain,
        'epsilon_start': epsilon_start, 'epsilon_end': epsilon_end, 'rules': rules,
        'reward': 'cos(angle_to_ball)',
    }
    return model


def _angle(world, state):
    return observe(state.robot_x, state.robot_y, state.robot_theta, state.ball_x,
                   state.ball_y, world.half_length, world.half_width).angle_to_ball


def mean_abs_angle(model, seeds, steps=300, speed=0.5, steering_gain=10.0,
                   max_angular_speed=20.0):
    """Return the mean |angle_to_ball| (rad) over the second half of greedy episodes."""
    world = World()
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
    parser.add_argument('--episodes', type=int, default=600)
    parser.add_argument('--steps', type=int, default=300, help='control steps per episode')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--speed', type=float, default=0.5, help='robot speed, m/s')
    parser.add_argument('--rules', type=int, default=9, help='fuzzy sets over the angle')
    args = parser.parse_args(argv)
    if args.episodes < 1 or args.steps < 1 or args.rules < 2 or args.seed < 0 or \
            not math.isfinite(args.speed) or not 0 < args.speed <= 2.0:
        parser.error('episodes and steps must be >= 1, rules >= 2, seed >= 0 and speed in '
                     '(0, 2] m/s')
    model = train(args.episodes, args.steps, args.seed, args.speed, rules=args.rules,
                  progress=sys.stderr.isatty())
    model.training['command'] = ' '.join(['ros2 run fgnp_controller train_pursuit'] + list(
        argv if argv is not None else sys.argv[1:]))
    model.save(args.output)
    before = mean_abs_angle(FuzzyQModel(model.centers, model.actions), range(10**6, 10**6 + 5),
                            args.steps, args.speed)
    after = mean_abs_angle(model, range(10**6, 10**6 + 5), args.steps, args.speed)
    print(f'wrote {args.output}: mean |angle to ball| over the second half of 5 held-out '
          f'episodes {math.degrees(before):.1f} deg untrained, {math.degrees(after):.1f} deg '
          'trained')
    return 0


if __name__ == '__main__':
    sys.exit(main())
