"""Fuzzy Q-learning: inference, the update on a hand-computed example, training learns."""

import math

from fgnp_controller.fql import Firing, FuzzyQModel, ModelError
from fgnp_controller.train_pursuit import mean_abs_angle, train
import numpy as np
import pytest


def small_model():
    # Three rules at -1, 0, 1 rad; two actions -0.5 and +0.5 rad.
    q = [[0.0, 1.0], [2.0, 0.0], [0.0, 3.0]]
    return FuzzyQModel([-1.0, 0.0, 1.0], [-0.5, 0.5], q, learning_rate=0.5, discount=0.9)


def test_firing_is_a_strong_partition():
    model = small_model()
    assert model.fire(-0.25) == (0, 0.25, 0.75)
    assert model.fire(0.5) == (1, 0.5, 0.5)
    assert model.fire(-3.0) == (0, 1.0, 0.0)
    assert model.fire(3.0) == (1, 0.0, 1.0)


def test_greedy_output_is_the_firing_weighted_mean_of_the_best_actions():
    model = small_model()
    # x = 0.5 fires rule 1 (best -0.5) and rule 2 (best +0.5) by 0.5 each.
    assert model.greedy(0.5) == pytest.approx(0.0)
    # x = -0.25 fires rule 0 (best +0.5) by 0.25 and rule 1 (best -0.5) by 0.75.
    assert model.greedy(-0.25) == pytest.approx(0.25 * 0.5 + 0.75 * -0.5)


def test_explore_with_epsilon_zero_is_greedy():
    model = small_model()
    steering, firing = model.explore(-0.25, np.random.default_rng(0), 0.0)
    assert steering == model.greedy(-0.25)
    assert firing == Firing((0, 1), (0.25, 0.75), (1, 0))


def test_update_on_a_hand_computed_example():
    model = small_model()
    firing = Firing((0, 1), (0.25, 0.75), (1, 0))
    # Q(x) = 0.25 * q[0,1] + 0.75 * q[1,0] = 0.25 * 1 + 0.75 * 2 = 1.75
    # x' = 0.5: V(x') = 0.5 * max(q[1]) + 0.5 * max(q[2]) = 0.5 * 2 + 0.5 * 3 = 2.5
    # r = cos(0.5); delta = r + 0.9 * 2.5 - 1.75
    reward = math.cos(0.5)
    delta = reward + 0.9 * 2.5 - 1.75
    assert model.update(firing, 0.5) == pytest.approx(delta)
    assert model.q[0, 1] == pytest.approx(1.0 + 0.5 * delta * 0.25)
    assert model.q[1, 0] == pytest.approx(2.0 + 0.5 * delta * 0.75)
    untouched = np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 3.0]])
    changed = np.zeros_like(untouched, dtype=bool)
    changed[0, 1] = changed[1, 0] = True
    assert np.array_equal(model.q[~changed], untouched[~changed])


def test_learning_that_would_leave_the_finite_range_is_skipped():
    model = FuzzyQModel([-1.0, 1.0], [0.0], [[1e11], [1e11]], learning_rate=1.0,
                        discount=1.0)
    for _ in range(20):
        model.update(Firing((0, 1), (0.5, 0.5), (0, 0)), 0.0, reward=1e11)
    assert np.all(np.isfinite(model.q)) and np.all(np.abs(model.q) <= 1e12)
    assert model.skipped_updates > 0
    FuzzyQModel.from_dict(model.to_dict())  # what it saves loads again


def test_round_trip_and_copy(tmp_path):
    model = small_model()
    model.training = {'seed': 4}
    model.save(tmp_path / 'm.json')
    again = FuzzyQModel.load(tmp_path / 'm.json')
    assert again.to_dict() == model.to_dict()
    twin = model.copy()
    twin.update(Firing((0, 1), (0.5, 0.5), (0, 0)), 0.0)
    assert not np.array_equal(twin.q, model.q)


@pytest.mark.parametrize('document, words', [
    ({'format': 'fgnp-fuzzy-rl', 'version': 1, 'centers': [0, 1], 'actions': [0],
      'q': [[0], [0], [0]]}, 'shape'),
    ({'format': 'fgnp-fuzzy-rl', 'version': 1, 'centers': [1, 0], 'actions': [0],
      'q': [[0], [0]]}, 'increasing'),
    ({'format': 'fgnp-fuzzy-rl', 'version': 1, 'centers': [0, 1], 'actions': ['x'],
      'q': [[0], [0]]}, 'numbers'),
    ({'format': 'other', 'version': 1}, 'format'),
    ([], 'object'),
    ({'format': 'fgnp-fuzzy-rl', 'version': 1, 'centers': [0, 1], 'actions': [0],
      'q': [[10 ** 400], [0]]}, 'finite'),
    ({'format': 'fgnp-fuzzy-rl', 'version': 1, 'centers': [0, 10 ** 400], 'actions': [0],
      'q': [[0], [0]]}, 'finite'),
    ({'format': 'fgnp-fuzzy-rl', 'version': 1, 'centers': [0, 1], 'actions': [0],
      'q': [[1e300], [0]]}, 'finite'),
    ({'format': 'fgnp-fuzzy-rl', 'version': 1, 'centers': [0, 1], 'actions': [0],
      'q': [[0], [0]], 'discount': 5.0}, 'discount'),
])
def test_bad_models_are_refused(document, words):
    with pytest.raises(ModelError, match=words):
        FuzzyQModel.from_dict(document)


@pytest.fixture(scope='module')
def shipped_settings_model():
    # The shipped model's recipe (models/pursuit_default.json), trained afresh.
    return train(episodes=1000, steps=300, seed=0)


@pytest.mark.parametrize('speed', [0.5, 1.0, 1.5, 2.0])
def test_training_learns_to_face_the_ball_at_every_speed_level(shipped_settings_model, speed):
    untrained = FuzzyQModel(shipped_settings_model.centers, shipped_settings_model.actions)
    held_out = range(10**6, 10**6 + 10)
    before = mean_abs_angle(untrained, held_out, speed=speed)
    after = mean_abs_angle(shipped_settings_model, held_out, speed=speed)
    assert before > math.radians(85)  # untrained: all q equal, it spins at -90 degrees
    # Above S1 even an ideal pursuit law (steer = angle to the ball) averages 55 to 75
    # degrees here: within its grip the robot cannot turn tightly enough to keep facing a
    # ball it has just hit, so it circles it. The bar is clearly better than untrained.
    assert after < before - math.radians(10)
    if speed == 0.5:
        assert after < math.radians(25)


def test_greedy_steering_with_the_ball_dead_ahead_is_straight(shipped_settings_model):
    assert abs(shipped_settings_model.greedy(0.0)) <= math.radians(5)
    # and it turns towards a ball on either side
    assert shipped_settings_model.greedy(math.radians(60)) > 0.0
    assert shipped_settings_model.greedy(math.radians(-60)) < 0.0


def test_the_training_settings_are_recorded(shipped_settings_model):
    training = shipped_settings_model.training
    assert training['speeds'] == [0.5, 1.0, 1.5, 2.0] and training['seed'] == 0
    assert training['episodes'] == 1000 and training['hold'] == 6


def test_training_is_seeded():
    first = train(episodes=5, steps=50, seed=3)
    assert np.array_equal(first.q, train(episodes=5, steps=50, seed=3).q)
    assert not np.array_equal(first.q, train(episodes=5, steps=50, seed=4).q)
