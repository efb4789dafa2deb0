"""
A small neural controller as a processing node: the GNP's observations in, its command out.

Arm (e) of the experiment (issue 15) evolves the weights of this fixed network with CMA-ES
(`fgnp_evolver.neuroevolution`); the interpreter runs it like any node, in a genome
`start -> network -> network` whose node holds the weights, so every backend, the held-out
test and `ros2 run fgnp_controller run --genome best.json` take it as they take a GNP.

Inputs (6, what the GNP's nodes see): sin and cos of the angle to the ball, the distance to
the ball (m), the distance to the nearest wall (m), sin and cos of the angle from that wall.
One hidden layer of 8 tanh units. Outputs (5): four scores, the largest of which picks the
speed level S1..S4 (Algorithm 1 rewards a level exactly, so a continuous speed would never
be matched), and the steering angle, tanh(output) x pi/2 rad (the avoid nodes' limit).
"""

import math

import numpy as np

from . import CommandChange, ProcessingNode

INPUTS, HIDDEN, SPEED_OUTPUTS = 6, 8, 4
OUTPUTS = SPEED_OUTPUTS + 1
HIDDEN_WEIGHTS = (INPUTS + 1) * HIDDEN  # with a bias per unit
WEIGHT_COUNT = HIDDEN_WEIGHTS + (HIDDEN + 1) * OUTPUTS  # 101
MAX_STEERING = math.pi / 2  # rad
WEIGHT_LIMIT = 1000.0  # |weight| at most: far beyond what tanh units can use


class Network(ProcessingNode):
    """The network: observation in, speed level and steering angle out, every step."""

    type_name = 'network'
    params_schema = {
        'type': 'object', 'additionalProperties': False, 'required': ['weights'],
        'properties': {'weights': {
            'type': 'array', 'minItems': WEIGHT_COUNT, 'maxItems': WEIGHT_COUNT,
            'items': {'type': 'number', 'minimum': -WEIGHT_LIMIT, 'maximum': WEIGHT_LIMIT}}},
    }

    def __init__(self, params, context):
        """Shape the weights (hidden layer with biases, then output layer with biases)."""
        super().__init__(params, context)
        weights = np.asarray(params['weights'], dtype=float)
        self.hidden = weights[:HIDDEN_WEIGHTS].reshape(HIDDEN, INPUTS + 1)
        output = weights[HIDDEN_WEIGHTS:].reshape(OUTPUTS, HIDDEN + 1)
        self.output, self.output_bias = output[:, :-1], output[:, -1]
        levels = tuple(context.speed_levels)
        # A genome with fewer levels than outputs maps the extra scores to its fastest.
        self.levels = tuple(levels[min(k, len(levels) - 1)] for k in range(SPEED_OUTPUTS))

    def act(self, observation):
        """Return this step's speed level and steering angle."""
        o = observation
        inputs = np.array((math.sin(o.angle_to_ball), math.cos(o.angle_to_ball),
                           o.distance_to_ball, o.distance_to_wall,
                           math.sin(o.angle_from_wall), math.cos(o.angle_from_wall), 1.0))
        out = self.output @ np.tanh(self.hidden @ inputs) + self.output_bias
        level = int(np.argmax(out[:SPEED_OUTPUTS]))
        return CommandChange(speed=self.levels[level],
                             steering=MAX_STEERING * math.tanh(float(out[SPEED_OUTPUTS])))


TYPES = (Network,)
