"""Fuzzy Q-learning: inference, the update on a hand-computed example, documents."""

import math

from fgnp_controller.fql import Firing, FuzzyQModel, ModelError
import numpy as np
import pytest


def small_model():
    # Three rules at -1, 0, 1 rad; two actions -0.5 and +0.5 rad.
    q = [[0.0, 1.0], [2.0, 0.0], [0.0, 3.0]]
    return FuzzyQModel([('angle_to_ball', [-1.0, 0.0, 1.0])], [-0.5, 0.5], q,
                       learning_rate=0.5, discount=0.9)


def test_firing_is_a_strong_partition():
    model = small_model()
    assert model.fire((-0.25,)) == ((0, 1), (0.25, 0.75))
    assert model.fire((0.5,)) == ((1, 2), (0.5, 0.5))
    assert model.fire((-3.0,)) == ((0, 1), (1.0, 0.0))
    assert model.fire((3.0,)) == ((1, 2), (0.0, 1.0))


def test_greedy_output_is_the_firing_weighted_mean_of_the_best_actions():
    model = small_model()
    # x = 0.5 fires rule 1 (best -0.5) and rule 2 (best +0.5) by 0.5 each.
    assert model.greedy((0.5,)) == pytest.approx((0.0,))
    # x = -0.25 fires rule 0 (best +0.5) by 0.25 and rule 1 (best -0.5) by 0.75.
    assert model.greedy((-0.25,)) == pytest.approx((0.25 * 0.5 + 0.75 * -0.5,))


def test_explore_with_epsilon_zero_is_greedy():
    model = small_model()
    outputs, firing = model.explore((-0.25,), np.random.default_rng(0), 0.0)
    assert outputs == model.greedy((-0.25,))
    assert firing == Firing((0, 1), (0.25, 0.75), (1, 0))


def two_input_model():
    # Inputs a (sets at 0, 1) and b (sets at 0, 1, 2): six rules, row-major (a, b).
    # Outputs: a speed decided by the strongest rule, a turn rate averaged.
    actions = [(0.5, -1.0), (1.0, 1.0)]
    q = np.zeros((6, 2))
    q[[1, 4], 1] = 1.0  # rules (a0, b1) and (a1, b1) prefer action 1
    return FuzzyQModel([('a', [0.0, 1.0]), ('b', [0.0, 1.0, 2.0])], actions, q,
                       outputs=[('speed', 'strongest'), ('turn_rate', 'mean')])


def test_several_inputs_fire_the_product_of_their_sets():
    model = two_input_model()
    rules, degrees = model.fire((0.25, 0.5))
    # a: set 0 by 0.75, set 1 by 0.25; b: set 0 by 0.5, set 1 by 0.5.
    assert rules == (0, 1, 3, 4)
    assert degrees == pytest.approx((0.375, 0.375, 0.125, 0.125))
    assert sum(degrees) == pytest.approx(1.0)


def test_a_strongest_output_is_the_strongest_rules_action_and_a_mean_output_is_averaged():
    model = two_input_model()
    # At (0.25, 0.75) rule (a0, b1) fires most (0.75 x 0.75) and prefers action 1;
    # rules (a0, b1) and (a1, b1) choose action 1 (turn +1), the others action 0 (turn -1).
    speed, turn = model.greedy((0.25, 0.75))
    assert speed == 1.0
    assert turn == pytest.approx(0.75 * 0.25 * -1 + 0.75 * 0.75 + 0.25 * 0.25 * -1 +
                                 0.25 * 0.75)


def test_a_terminal_update_takes_no_value_of_what_follows():
    model = small_model()
    firing = Firing((0, 1), (0.25, 0.75), (1, 0))
    delta = model.update(firing, (0.5,), 1.0, terminal=True)
    assert delta == pytest.approx(1.0 - 1.75)


def test_update_on_a_hand_computed_example():
    model = small_model()
    firing = Firing((0, 1), (0.25, 0.75), (1, 0))
    # Q(x) = 0.25 * q[0,1] + 0.75 * q[1,0] = 0.25 * 1 + 0.75 * 2 = 1.75
    # x' = 0.5: V(x') = 0.5 * max(q[1]) + 0.5 * max(q[2]) = 0.5 * 2 + 0.5 * 3 = 2.5
    # r = cos(0.5); delta = r + 0.9 * 2.5 - 1.75
    reward = math.cos(0.5)
    delta = reward + 0.9 * 2.5 - 1.75
    assert model.update(firing, (0.5,), reward) == pytest.approx(delta)
    assert model.q[0, 1] == pytest.approx(1.0 + 0.5 * delta * 0.25)
    assert model.q[1, 0] == pytest.approx(2.0 + 0.5 * delta * 0.75)
    untouched = np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 3.0]])
    changed = np.zeros_like(untouched, dtype=bool)
    changed[0, 1] = changed[1, 0] = True
    assert np.array_equal(model.q[~changed], untouched[~changed])


def test_learning_that_would_leave_the_finite_range_is_skipped():
    model = FuzzyQModel([('x', [-1.0, 1.0])], [0.0], [[1e11], [1e11]], learning_rate=1.0,
                        discount=1.0)
    for _ in range(20):
        model.update(Firing((0, 1), (0.5, 0.5), (0, 0)), (0.0,), 1e11)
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
    twin.update(Firing((0, 1), (0.5, 0.5), (0, 0)), (0.0,), 1.0)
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


def test_a_version_1_document_reads_as_one_angle_input_and_a_steering_output():
    document = {'format': 'fgnp-fuzzy-rl', 'version': 1, 'input': 'angle_to_ball',
                'centers': [-1.0, 0.0, 1.0], 'actions': [-0.5, 0.5],
                'q': [[0.0, 1.0], [2.0, 0.0], [0.0, 3.0]], 'learning_rate': 0.5,
                'discount': 0.9}
    model = FuzzyQModel.from_dict(document)
    assert model.names == (('angle_to_ball',), ('steering',))
    assert model.greedy((-0.25,)) == small_model().greedy((-0.25,))
    assert model.to_dict()['version'] == 2


@pytest.mark.parametrize('document, words', [
    ({'format': 'fgnp-fuzzy-rl', 'version': 2, 'inputs': [{'name': 'x', 'centers': [0, 1]}],
      'outputs': [{'name': 'y', 'combine': 'median'}], 'actions': [[0]], 'q': [[0], [0]]},
     'combines'),
    ({'format': 'fgnp-fuzzy-rl', 'version': 2, 'inputs': [{'name': 'x', 'centers': [0, 1]}],
      'outputs': [{'name': 'y'}], 'actions': [[0, 1]], 'q': [[0], [0]]}, 'one per output'),
    ({'format': 'fgnp-fuzzy-rl', 'version': 2,
      'inputs': [{'name': f'x{k}', 'centers': list(range(10))} for k in range(6)],
      'outputs': [{'name': 'y'}], 'actions': [[0]], 'q': []}, 'at most'),
    ({'format': 'fgnp-fuzzy-rl', 'version': 2, 'inputs': [], 'outputs': [{'name': 'y'}],
      'actions': [[0]], 'q': []}, '1 to'),
    ({'format': 'fgnp-fuzzy-rl', 'version': 2, 'inputs': [{'name': 'x'}],
      'outputs': [{'name': 'y'}], 'actions': [[0]], 'q': []}, 'centers'),
    ({'format': 'fgnp-fuzzy-rl', 'version': True, 'centers': [0, 1], 'actions': [0],
      'q': [[0], [0]]}, 'version'),
])
def test_bad_version_2_models_are_refused(document, words):
    with pytest.raises(ModelError, match=words):
        FuzzyQModel.from_dict(document)


def test_the_one_input_shortcut_gives_what_the_general_path_gives():
    model = small_model()
    rng = np.random.default_rng(0)
    for x in [-2.0, -1.0, -0.6, 0.0, 0.3, 1.0, 2.5, *rng.uniform(-1.5, 1.5, 200)]:
        assert model.greedy((x,)) == model.explore((x,), rng, 0.0)[0]


def three_action_model():
    # Two rules at 0 and 1; actions -1, 0, +1. Rule 0 values them 1, 3, 2; rule 1 is untrained.
    return FuzzyQModel([('x', [0.0, 1.0])], [-1.0, 0.0, 1.0],
                       [[1.0, 3.0, 2.0], [0.0, 0.0, 0.0]], learning_rate=0.5, discount=0.0)


def test_keep_best_keeps_the_greedy_policy_and_restricts_what_exploring_tries():
    model = three_action_model()
    greedy = model.greedy((0.3,))
    model.keep_best(2)
    assert model.candidates == ((1, 2), (0, 1, 2))  # an untrained rule keeps every action
    assert model.greedy((0.3,)) == greedy
    rng = np.random.default_rng(0)
    tried = {model.explore((0.0,), rng, 1.0)[1].actions[0] for _ in range(200)}
    assert tried == {1, 2}  # rule 0 never tries the action it values least
    untrained = {model.explore((1.0,), rng, 1.0)[1].actions[1] for _ in range(200)}
    assert untrained == {0, 1, 2}


def test_the_greedy_choice_and_the_value_stay_among_the_candidates_while_learning():
    model = three_action_model()
    model.keep_best(2)
    # Both candidates of rule 0 unlearnt below action 0's 1.0 (not a candidate): action 1
    # down to 0.5, action 2 down to 0.0.
    model.update(Firing((0, 1), (1.0, 0.0), (1, 0)), (0.0,), -2.0, terminal=True)
    model.update(Firing((0, 1), (1.0, 0.0), (2, 0)), (0.0,), -2.0, terminal=True)
    assert model.q[0].tolist() == pytest.approx([1.0, 0.5, 0.0])
    assert model.greedy((0.0,)) == (0.0,)  # action 1 (0.5), not action 0 (1.0)
    assert model.value((0.0,)) == pytest.approx(0.5)


def test_candidates_round_trip_and_bad_ones_are_refused():
    model = three_action_model()
    assert 'candidates' not in model.to_dict()  # a model without them reads as before
    model.keep_best(1)
    again = FuzzyQModel.from_dict(model.to_dict())
    assert again.candidates == model.candidates == ((1,), (0, 1, 2))
    assert model.copy().candidates == model.candidates
    document = model.to_dict()
    for candidates, words in (([[1]], 'one list per rule'), ([[1], []], 'at least one'),
                              ([[3], [0]], 'index from 0 to 2'), ([[1, 1], [0]], 'distinct'),
                              ([[True], [0]], 'action indices'), ('all', 'action indices')):
        with pytest.raises(ModelError, match=words):
            FuzzyQModel.from_dict({**document, 'candidates': candidates})
    with pytest.raises(ModelError, match='1 to 3'):
        model.keep_best(0)
