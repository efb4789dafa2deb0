"""
Baseline controllers for the experiment, played by the same episode runner and fitness.

* `fuzzy_rl_only_genome()`: the pre-trained Fuzzy-RL pursuit system alone, with the speed rule
  and no wall avoidance, written as a genome (start -> speed -> fuzzy_rl -> speed ...).
* `RuleController`: hand-written rules that shadow the ball without touching it, the best
  rules found for Algorithm 1 in this simulator (issue 11): `fgnp_controller.shadowing`,
  from the observations a GNP node sees. Approach at S4 / S3, brake to S1 within 0.40 m;
  orbit the ball at 8.5 cm with the ball held abeam, never letting the distance creep out;
  where the circle would come within 17 cm of a wall, stop, turn on the spot and go round
  the other way; beside a ball no circle keeps off the walls, wait 17 cm from them.

  On the experiment's 100 held-out episodes: 5,377 mean, zero wall contacts, 0.124 m from
  the ball on average, 79 % of steps within 10 cm (the first shadowing rules: 3,803; the old
  pursuit-and-avoid rules: -33,807 on the first 50).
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
