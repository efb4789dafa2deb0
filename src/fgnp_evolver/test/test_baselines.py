"""The baselines as the experiment plays them: the shadowing rules of arm (d) do the job."""

from fgnp_evolver.baselines import fuzzy_rl_only_genome, RuleController
from fgnp_evolver.evaluation import (episodes_for, evaluate_genome, EvaluationSettings,
                                     play_controller, TEST_STREAM)
from fgnp_evolver.fitness import mean_score

EPISODES = episodes_for(1, TEST_STREAM, 0, 10, 1000)


def test_the_rules_shadow_the_ball_without_touching_a_wall():
    score = mean_score(play_controller(RuleController(), EPISODES, EvaluationSettings()))
    assert score.wall_contacts == 0
    assert score.mean_distance < 0.20 and score.near_share > 0.6
    assert score.wall_share < 0.05
    assert score.fitness > 2000.0


def test_the_pursuit_node_alone_dribbles_the_ball_into_the_walls():
    # The contrast that makes shadowing the behaviour Algorithm 1 asks for: pursuit touches
    # the ball, which then sticks to the robot's face and ends at a wall.
    score = evaluate_genome(fuzzy_rl_only_genome(), EPISODES, EvaluationSettings())
    assert score.wall_share > 0.5 and score.wall_contacts > 0
    rules = mean_score(play_controller(RuleController(), EPISODES, EvaluationSettings()))
    assert rules.fitness > score.fitness + 10000.0
