"""Algorithm 1 on hand-made state sequences: every branch, the breakdown, the config flag."""

import math

from fgnp_evolver.fitness import FitnessConfig, mean_score, pooled_score, score_episode
from fgnp_sim.world import STATE_FIELDS
import pytest

HL, HW = 0.75, 0.65
PAPER = FitnessConfig()


def state(robot=(0.0, 0.0, 0.0), ball=(0.5, 0.0), speed=0.0, contact=False):
    values = dict.fromkeys(STATE_FIELDS, 0.0)
    values.update(robot_x=robot[0], robot_y=robot[1], robot_theta=robot[2], ball_x=ball[0],
                  ball_y=ball[1], command_linear=speed, wall_contact=float(contact))
    return [values[name] for name in STATE_FIELDS]


def score(states, config=PAPER):
    return score_episode(states, config, HL, HW)


def test_far_from_walls_with_the_wrong_speed_only_the_final_term_counts():
    # The ball 60 cm ahead, never closer or farther; commanded speed 0 matches no level.
    result = score([state(ball=(0.6, 0.0))] * 3)
    assert result.breakdown == {'wall_bonus': 0.0, 'pursuit_reward': 0.0, 'speed_match': 0.0,
                                'wall_penalty': 0.0, 'moving_away_penalty': 0.0,
                                'final_distance': pytest.approx(500 - 10 * 60)}
    assert result.fitness == pytest.approx(-100.0)


def test_near_a_wall_facing_away_earns_fa1_plus_the_pursuit_reward():
    # 18 cm from the north wall (< Dw1 = 20, >= Dw2 = 15), heading south, ball straight ahead.
    robot = (0.0, 0.47, -math.pi / 2)
    ball = (0.0, 0.17)  # 30 cm ahead: speed S3 would match
    result = score([state(robot, ball)] * 4)
    assert result.breakdown['wall_bonus'] == 3 * 20.0
    assert result.breakdown['pursuit_reward'] == pytest.approx(3 * 1.0)
    assert result.breakdown['wall_penalty'] == 0.0


def test_near_a_wall_facing_it_earns_only_the_pursuit_reward():
    robot = (0.0, 0.47, math.pi / 2)  # facing the north wall
    ball = (0.0, 0.17)  # behind the robot: reward -1
    result = score([state(robot, ball)] * 3)
    assert result.breakdown['wall_bonus'] == 0.0
    assert result.breakdown['pursuit_reward'] == pytest.approx(2 * -1.0)


@pytest.mark.parametrize('theta, away', [
    (0.0, True),  # angle_from_wall = -90 degrees exactly: counts as away (<= -90)
    (math.pi, False),  # +90 degrees exactly: not away (> 90 is needed)
    (-0.01, True), (math.pi - 0.01, False), (math.pi + 0.01, True),
])
def test_the_facing_away_boundaries(theta, away):
    robot = (0.0, 0.47, theta)
    result = score([state(robot, (0.4, 0.0))] * 2)
    assert result.breakdown['wall_bonus'] == (20.0 if away else 0.0)


def test_pursuit_reward_counts_only_near_a_wall_unless_the_flag_is_set():
    states = [state((0.0, 0.0, 0.0), (0.3, 0.3))] * 3  # 45 degrees left, far from walls
    assert score(states).breakdown['pursuit_reward'] == 0.0
    every = FitnessConfig(pursuit_every_step=True)
    assert score(states, every).breakdown['pursuit_reward'] == \
        pytest.approx(2 * math.cos(math.pi / 4))


@pytest.mark.parametrize('distance_cm, speed', [(5, 0.5), (15, 1.0), (35, 1.5), (50, 2.0),
                                                (80, 2.0), (10, 1.0), (20, 1.5)])
def test_speed_matching_each_distance_band(distance_cm, speed):
    ball = (distance_cm / 100, 0.0)
    assert score([state(ball=ball, speed=speed)] * 3).breakdown['speed_match'] == 2 * 6.0
    wrong = 0.5 if speed != 0.5 else 1.0
    assert score([state(ball=ball, speed=wrong)] * 3).breakdown['speed_match'] == 0.0


def test_wall_penalty_below_dw2():
    robot = (0.0, 0.55, 0.0)  # 10 cm from the north wall
    result = score([state(robot, (0.3, 0.55))] * 5)
    assert result.breakdown['wall_penalty'] == -4 * 50.0


def test_moving_away_from_the_ball_is_penalised_each_step_it_happens():
    xs = [0.0, -0.01, -0.01, 0.02, -0.05]  # away, same, closer, away
    states = [state((x, 0.0, 0.0), (0.5, 0.0)) for x in xs]
    assert score(states).breakdown['moving_away_penalty'] == -2 * 15.0


def test_solver_jitter_is_not_moving_away_unless_the_literal_reading_is_asked_for():
    # A stalled robot: the distance grows by 1 micrometre a step, then by 1 mm once.
    xs = [0.0, -1e-6, -2e-6, -3e-6, -1.003e-3]
    states = [state((x, 0.0, 0.0), (0.5, 0.0)) for x in xs]
    assert score(states).breakdown['moving_away_penalty'] == -1 * 15.0
    literal = FitnessConfig(moving_away_tolerance_cm=0.0)
    assert score(states, literal).breakdown['moving_away_penalty'] == -4 * 15.0
    coarse = FitnessConfig(moving_away_tolerance_cm=0.2)
    assert score(states, coarse).breakdown['moving_away_penalty'] == 0.0


def test_behaviour_figures_on_a_hand_made_episode():
    # Steps 1..4: near the ball at S1, then far at S4, two steps within 15 cm of the north
    # wall (y = 0.65), one contact.
    states = [state((0.0, 0.0, 0.0), (0.3, 0.0)),
              state((0.0, 0.0, 0.0), (0.05, 0.0), speed=0.5),
              state((0.0, 0.55, 0.0), (0.08, 0.55), speed=1.0, contact=True),
              state((0.0, 0.52, 0.0), (0.6, 0.52), speed=2.0),
              state((0.0, 0.0, 0.0), (0.7, 0.0), speed=1.0)]
    result = score(states)
    assert result.wall_contacts == 1
    assert result.wall_share == pytest.approx(2 / 4)
    assert result.near_share == pytest.approx(2 / 4)
    assert result.speed_share == pytest.approx(2 / 4)  # S1 at 5 cm, S4 at 60 cm
    assert result.mean_distance == pytest.approx((0.05 + 0.08 + 0.6 + 0.7) / 4)
    mean = mean_score([result, score(states[:2])])
    assert mean.wall_share == pytest.approx((0.5 + 0.0) / 2)
    assert mean.speed_share == pytest.approx((0.5 + 1.0) / 2)


def test_final_term_uses_the_last_distance_in_cm():
    states = [state(ball=(0.5, 0.0)), state(ball=(0.2, 0.0))]
    assert score(states).breakdown['final_distance'] == pytest.approx(500 - 10 * 20)


def test_the_total_is_the_sum_of_the_terms_and_metrics_are_reported():
    states = [state((0.0, 0.47, -math.pi / 2), (0.0, 0.0), speed=2.0, contact=True),
              state((0.0, 0.46, -math.pi / 2), (0.0, 0.0), speed=1.5),
              state((0.0, 0.5, -math.pi / 2), (0.0, 0.0), speed=1.5, contact=True)]
    result = score(states)
    assert result.fitness == pytest.approx(sum(result.breakdown.values()))
    assert result.wall_contacts == 1  # step 0 does not count: it is the reset
    assert result.mean_distance == pytest.approx((0.46 + 0.5) / 2)
    assert result.near_share == 0.0


def test_mean_score_averages_fitness_and_terms():
    first = score([state(ball=(0.6, 0.0))] * 2)
    second = score([state(ball=(0.2, 0.0))] * 2)
    mean = mean_score([first, second])
    assert mean.fitness == pytest.approx((first.fitness + second.fitness) / 2)
    assert mean.breakdown['final_distance'] == pytest.approx(
        (first.breakdown['final_distance'] + second.breakdown['final_distance']) / 2)
    # The spread is the population standard deviation: half the gap of two episodes.
    assert first.fitness != second.fitness
    assert mean.fitness_spread == pytest.approx(abs(first.fitness - second.fitness) / 2)
    assert mean_score([first]).fitness_spread == 0.0


def test_pooled_scores_are_the_mean_score_of_all_their_episodes():
    # Five hand-made episodes of different distances, one with a wall contact, in two parts.
    episodes = [score([state(ball=(x, 0.0), contact=x == 0.3)] * 3)
                for x in (0.6, 0.2, 0.3, 0.45, 0.12)]
    pooled = pooled_score(mean_score(episodes[:2]), 2, mean_score(episodes[2:]), 3)
    whole = mean_score(episodes)
    assert len({e.fitness for e in episodes}) == 5 and whole.wall_contacts == 2
    assert pooled.wall_contacts == whole.wall_contacts
    for name in ('fitness', 'fitness_spread', 'mean_distance', 'near_share', 'wall_share',
                 'speed_share'):
        assert getattr(pooled, name) == pytest.approx(getattr(whole, name)), name
    assert pooled.breakdown == pytest.approx(whole.breakdown)


def test_thresholds_come_from_the_config():
    custom = FitnessConfig(ball_distances_cm=(5, 10, 100), adjustments=(1, 2, 3, 4, 5, 6))
    states = [state(ball=(0.7, 0.0), speed=1.5)] * 2
    result = score(states, custom)
    assert result.breakdown['speed_match'] == 2.0  # 70 cm is in [10, 100): S3
    assert result.breakdown['final_distance'] == pytest.approx(5 - 6 * 70)


@pytest.mark.parametrize('values, words', [
    ({'speed_levels': (1, 2, 3)}, 'speed_levels must be 4'),
    ({'adjustments': (1, 2, 3, 4, 5, float('nan'))}, 'adjustments'),
    ({'ball_distances_cm': (50, 20, 10)}, 'increase'),
    ({'pursuit_every_step': 'yes'}, 'true or false'),
    ({'moving_away_tolerance_cm': -1.0}, 'moving_away_tolerance_cm'),
    ({'moving_away_tolerance_cm': float('nan')}, 'moving_away_tolerance_cm'),
])
def test_bad_configs_are_refused(values, words):
    with pytest.raises(ValueError, match=words):
        FitnessConfig(**values)
