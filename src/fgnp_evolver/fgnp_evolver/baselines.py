"""
Baseline controllers for the experiment, played by the same episode runner and fitness.

* `fuzzy_rl_only_genome()`: the pre-trained Fuzzy-RL pursuit system alone, with the speed rule
  and no wall avoidance, written as a genome (start -> speed -> fuzzy_rl -> speed ...).
* `RuleController`: a hand-written controller, pursuit with wall avoidance by explicit rules:

  1. speed: the paper's speed rule from the distance to the ball (S1..S4 below Db1..Db3);
  2. near a wall (its centre closer than `wall_range`, 0.20 m = Dw1) and facing it (less than
     90 degrees off the direction to it): turn away at full steering, to the side that is
     already turning away (the sign of angle_from_wall);
  3. otherwise steer at the ball: steering angle = angle_to_ball, within +-90 degrees.

  The command is the speed and steering x gain (10 1/s), as a GNP individual sends it.
"""

import math

from fgnp_controller import genome as genomes


def fuzzy_rl_only_genome(model=genomes.DEFAULT_MODEL):
    """Return the genome of the Fuzzy-RL pursuit system alone with the speed rule."""
    document = genomes.empty_genome(model=model)
    document['nodes'] = [
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'speed', 'time': 1, 'next': 2},
        {'id': 2, 'type': 'fuzzy_rl', 'time': 1, 'next': 1},
    ]
    document['provenance'] = {'description': 'arm (c): the Fuzzy-RL pursuit system alone, '
                              'with the speed rule and no wall avoidance'}
    return genomes.validate(document)


class RuleController:
    """The hand-written baseline; it has the interface the episode runner uses."""

    learn_online = False

    def __init__(self, speed_levels=genomes.PAPER_SPEED_LEVELS,
                 speed_thresholds=genomes.PAPER_SPEED_THRESHOLDS, wall_range=0.20,
                 steering_gain=genomes.DEFAULT_STEERING_GAIN, max_angular_speed=20.0):
        """Keep the rule constants (SI units)."""
        self.levels = tuple(speed_levels)
        self.thresholds = tuple(speed_thresholds)
        self.wall_range = wall_range
        self.gain = steering_gain
        self.limit = max_angular_speed

    def reset(self, seed):
        """Start an episode (the rules draw nothing)."""

    def finish(self, observation):
        """End an episode (the rules learn nothing)."""

    def step(self, observation):
        """Return (linear m/s, angular rad/s) for an Observation."""
        speed = self.levels[-1]
        for level, threshold in zip(self.levels, self.thresholds):
            if observation.distance_to_ball < threshold:
                speed = level
                break
        away = observation.angle_from_wall
        if observation.distance_to_wall < self.wall_range and abs(away) < math.pi / 2:
            steering = math.copysign(math.pi / 2, away if away != 0.0 else 1.0)
        else:
            steering = max(-math.pi / 2, min(math.pi / 2, observation.angle_to_ball))
        return speed, max(-self.limit, min(self.limit, steering * self.gain))
