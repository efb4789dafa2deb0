"""The network node of arm (e): its weights, its command, its genome checks."""

import math

from fgnp_controller import genome as genomes
from fgnp_controller.interpreter import Program
from fgnp_controller.nodes.network import (HIDDEN, HIDDEN_WEIGHTS, INPUTS, MAX_STEERING,
                                           WEIGHT_COUNT)
from fgnp_sim.observation import EAST, Observation
import pytest


def observation(angle_to_ball=0.0, distance=0.5, wall=0.5, angle_from_wall=0.0):
    return Observation(angle_to_ball, distance, EAST, wall, angle_from_wall, 0.0,
                       (wall, wall, wall, wall))


def network(weights):
    document = genomes.empty_genome()
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 1},
                         {'id': 1, 'type': 'network', 'time': 1, 'next': 1,
                          'params': {'weights': list(weights)}}]
    return genomes.validate(document)


def steer_to_the_ball_at_s4():
    # Hidden unit 0 = tanh(sin(angle to ball)); steering = tanh(3 h0); speed score 3 wins.
    weights = [0.0] * WEIGHT_COUNT
    weights[0 * (INPUTS + 1) + 0] = 1.0
    output = HIDDEN_WEIGHTS
    weights[output + 3 * (HIDDEN + 1) + HIDDEN] = 1.0  # bias of the S4 score
    weights[output + 4 * (HIDDEN + 1) + 0] = 3.0  # steering from hidden unit 0
    return weights


def test_zero_weights_drive_straight_at_s1():
    program = Program(network([0.0] * WEIGHT_COUNT), max_angular_speed=100.0)
    program.reset(0)
    assert program.step(observation(1.0)) == (genomes.PAPER_SPEED_LEVELS[0], 0.0)


@pytest.mark.parametrize('angle', [-2.0, -0.4, 0.4, 2.0])
def test_the_weights_decide_the_level_and_the_steering(angle):
    document = network(steer_to_the_ball_at_s4())
    program = Program(document, max_angular_speed=100.0)
    program.reset(0)
    speed, angular = program.step(observation(angle))
    steering = MAX_STEERING * math.tanh(3.0 * math.tanh(math.sin(angle)))
    assert speed == genomes.PAPER_SPEED_LEVELS[3]
    assert angular == pytest.approx(steering * document['steering_gain'])
    assert math.copysign(1.0, angular) == math.copysign(1.0, angle)  # towards the ball


@pytest.mark.parametrize('params, words', [
    ({}, "'weights' is a required property"),
    ({'weights': [0.0] * (WEIGHT_COUNT - 1)}, 'is too short'),
    ({'weights': [0.0] * WEIGHT_COUNT, 'hidden': 4}, 'Additional properties'),
    ({'weights': [1e6] + [0.0] * (WEIGHT_COUNT - 1)}, 'greater than the maximum'),
])
def test_a_network_node_with_bad_weights_is_refused_with_its_path(params, words):
    document = genomes.empty_genome()
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 1},
                         {'id': 1, 'type': 'network', 'time': 1, 'next': 1, 'params': params}]
    with pytest.raises(genomes.GenomeError, match=r'\$\.nodes\[1\]\.params') as error:
        genomes.validate(document)
    assert words in str(error.value)


def test_a_network_node_without_params_is_refused():
    document = genomes.empty_genome()
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 1},
                         {'id': 1, 'type': 'network', 'time': 1, 'next': 1}]
    with pytest.raises(genomes.GenomeError, match='weights'):
        genomes.validate(document)
