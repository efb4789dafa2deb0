"""
A genome's held-out episodes, played in this process and written as one rosbag2 bag.

What `evolve --record-best` writes and the experiment's `showcase_bag`: the states at the
simulator's control period, each episode after the last on one simulation clock, with the GNP
node that acted at each step (see `fgnp_sim.bag.write_episode`).
"""

from fgnp_sim.bag import BagWriter, write_episode
from fgnp_sim.parameters import WorldConfig

from .evaluation import play_episodes


def record_episodes(directory, genome, episodes, settings):
    """Play `genome` on `episodes` with traces, write them to a new bag; return the plays."""
    played = play_episodes(genome, episodes, settings, trace=True)
    period = WorldConfig.from_mapping(settings.world).control_period
    with BagWriter(directory) as bag:
        stamp = 0
        for number, (states, _, active) in enumerate(played):
            states = [s._replace(episode=number) for s in states]
            stamp = write_episode(bag, states, period, active, start_ns=stamp)
    return played
