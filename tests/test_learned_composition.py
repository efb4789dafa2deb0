"""
The shipped composition of learned nodes: a GNP of three pre-trained behaviours that holds.

`examples/example_learned_composition.json` is wired by hand, not evolved: robot within 18
cm of a wall: escape_wall; ball within 30 cm: hold_ball; else approach_field. On the
experiment's 100 held-out episodes in test mode it meets the bar (4,162, no wall contact,
0.108 m; docs/results.md, arm (n)); here, on 10 episodes of their own seed, it keeps off the
walls and beside the ball, where the paper's node set pushes the ball into a wall.
"""

import os

from fgnp_controller import genome
from fgnp_evolver.evaluation import episodes_for, EvaluationSettings, play_episodes, \
    TEST_STREAM
from fgnp_evolver.fitness import FitnessConfig
import numpy as np


def composition():
    from ament_index_python.packages import get_package_share_directory
    return genome.load(os.path.join(get_package_share_directory('fgnp_controller'),
                                    'examples', 'example_learned_composition.json'))


def test_the_learned_composition_keeps_off_the_walls_and_beside_the_ball():
    document = composition()
    assert {node['type'] for node in document['nodes']} == {
        'start', 'wall_distance', 'ball_distance', 'escape_wall', 'hold_ball', 'approach_field'}
    episodes = episodes_for(4242, TEST_STREAM, 0, 10, 1000)
    settings = EvaluationSettings(fitness=FitnessConfig(), learn=True, epsilon=0.05)
    scores = [score for _, score, _ in play_episodes(document, episodes, settings)]
    # Measured: no wall contact, 0.114 m from the ball, 78 % of the steps within 10 cm, 3.4 %
    # in the 15 cm band.
    assert sum(score.wall_contacts for score in scores) == 0
    assert np.mean([score.mean_distance for score in scores]) < 0.15
    assert np.mean([score.near_share for score in scores]) > 0.7
    assert np.mean([score.wall_share for score in scores]) < 0.1
