"""The baselines as the experiment plays them: the shadowing rules of arm (d) do the job."""

from fgnp_controller.episode import run_episode
from fgnp_evolver.baselines import fuzzy_rl_only_genome, RuleController
from fgnp_evolver.evaluation import (episodes_for, evaluate_genome, EvaluationSettings,
                                     play_controller, TEST_STREAM)
from fgnp_evolver.fitness import mean_score, score_episode
from fgnp_sim.world import Pose, World
import pytest

EPISODES = episodes_for(1, TEST_STREAM, 0, 10, 1000)


def test_the_rules_shadow_the_ball_without_touching_a_wall():
    score = mean_score(play_controller(RuleController(), EPISODES, EvaluationSettings()))
    assert score.wall_contacts == 0
    assert score.mean_distance < 0.20 and score.near_share > 0.6
    assert score.wall_share < 0.05
    assert score.fitness > 4000.0  # the paper's bar, on episodes no rule was tuned on


@pytest.mark.parametrize('ball', [Pose(0.69, 0.0), Pose(0.0, 0.59), Pose(-0.69, -0.59)])
def test_the_rules_wait_outside_the_wall_band_beside_a_ball_against_a_wall(ball):
    # 6 cm from a wall (and in a corner) no circle round the ball keeps 15 cm from it.
    settings = EvaluationSettings()
    world = World()
    states = run_episode(world, RuleController(), 0, 0, 1000, poses=(Pose(0.2, 0.1, 1.0), ball))
    score = score_episode(states, settings.fitness, world.half_length, world.half_width)
    assert score.wall_contacts == 0 and score.wall_share < 0.06
    assert (states[-1].ball_x, states[-1].ball_y) == (ball.x, ball.y)  # never touched
    assert score.mean_distance < 0.25


def test_the_pursuit_node_alone_dribbles_the_ball_into_the_walls():
    # The contrast that makes shadowing the behaviour Algorithm 1 asks for: pursuit touches
    # the ball, which then sticks to the robot's face and ends at a wall.
    score = evaluate_genome(fuzzy_rl_only_genome(), EPISODES, EvaluationSettings())
    assert score.wall_share > 0.5 and score.wall_contacts > 0
    rules = mean_score(play_controller(RuleController(), EPISODES, EvaluationSettings()))
    assert rules.fitness > score.fitness + 10000.0
