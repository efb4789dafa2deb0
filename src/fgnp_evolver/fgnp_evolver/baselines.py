"""
Baseline controllers for the experiment, played by the same episode runner and fitness.

* `fuzzy_rl_only_genome()`: the pre-trained Fuzzy-RL pursuit system alone, with the speed rule
  and no wall avoidance, written as a genome (start -> speed -> fuzzy_rl -> speed ...).
* `RuleController`: hand-written rules that shadow the ball without touching it, the best
  rules found for Algorithm 1 in this simulator (issue 11). From the observations a GNP node
  sees:

  1. approach at S4 / S3 and brake to S1 within 0.40 m of the ball
     (`fgnp_controller.shadowing.approach_speed`);
  2. orbit the ball at `orbit_radius` (8.5 cm): the bearing of the ball is held at +-90 deg by
     a feed-forward turn rate v sin(bearing) / distance plus `gain` (12 1/s) times the error,
     the wanted bearing being 90 - atan(20 (distance - radius)) deg, so the distance never
     grows on the way in;
  3. where the orbit point 0.6 rad ahead would come within `clearance` (0.21 m) of a wall:
     stop, turn on the spot (the distance stays) and orbit the other way;
  4. a ball behind the robot (more than about 115 deg off) turns it on the spot; a wall
     within 0.20 m ahead turns it away at S1.

  On the experiment's 50 first held-out episodes: 4,425 mean, zero wall contacts, 0.13 m
  from the ball on average (the old pursuit-and-avoid rules: -33,807).
"""

from fgnp_controller import genome as genomes
from fgnp_controller.shadowing import Shadowing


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
    """The hand-written baseline (arm d); it has the interface the episode runner uses."""

    learn_online = False

    def __init__(self, speed_levels=genomes.PAPER_SPEED_LEVELS, **constants):
        """Keep the speed levels (m/s); `constants` go to `shadowing.Shadowing`."""
        self.rules = Shadowing(speed_levels, **constants)

    def reset(self, seed):
        """Start an episode (the rules draw nothing)."""
        self.rules.reset()

    def finish(self, observation):
        """End an episode (the rules learn nothing)."""

    def step(self, observation):
        """Return (linear m/s, angular rad/s) for an Observation."""
        return self.rules.step(observation)
