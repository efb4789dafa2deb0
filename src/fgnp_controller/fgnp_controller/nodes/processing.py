"""
Built-in processing node types.

Five of the paper's six (the four wall-avoidance action generators and the speed rule; the
pre-trained Fuzzy-RL pursuit system is in `learned`, with the other Fuzzy-RL nodes), three
simple steering actions for the ablation "GNP without the Fuzzy-RL node", and the orbit of
the shadowing variant (a hand-written behaviour, not the paper's).
"""

import math

from fgnp_sim.observation import EAST, NORTH, SOUTH, WALL_DIRECTIONS, WEST, wrap_angle

from . import CommandChange, NO_CHANGE, ProcessingNode
from ..shadowing import Shadowing

_NUMBER = {'type': 'number', 'minimum': -1000, 'maximum': 1000}


class AvoidWall(ProcessingNode):
    """
    Steer away from one wall when the robot is near it and heading towards it.

    Within `range` (m) of the wall and facing it (less than 90 degrees off the direction to
    it), the steering turns the heading towards the direction straight away from the wall,
    at most `max_steering` (rad) at a time; otherwise the steering is left as it is.
    """

    wall = None
    params_schema = {
        'type': 'object', 'additionalProperties': False,
        'properties': {'range': _NUMBER, 'max_steering': _NUMBER},
    }

    def __init__(self, params, context):
        """Read the node's range (m) and steering limit (rad)."""
        super().__init__(params, context)
        self.range = float(params.get('range', 0.25))
        self.max_steering = float(params.get('max_steering', math.pi / 2))
        self.toward = WALL_DIRECTIONS[self.wall]
        self.away = wrap_angle(self.toward + math.pi)

    def act(self, observation):
        """Turn away when near and facing the wall; else no change."""
        heading = observation.heading
        if observation.wall_distances[self.wall] >= self.range or \
                abs(wrap_angle(heading - self.toward)) >= math.pi / 2:
            return NO_CHANGE
        turn = wrap_angle(self.away - heading)
        limit = self.max_steering
        return CommandChange(steering=min(max(turn, -limit), limit))


class AvoidNorth(AvoidWall):
    """Steer away from the north wall (+y)."""

    type_name = 'avoid_north'
    wall = NORTH


class AvoidEast(AvoidWall):
    """Steer away from the east wall (+x)."""

    type_name = 'avoid_east'
    wall = EAST


class AvoidSouth(AvoidWall):
    """Steer away from the south wall (-y)."""

    type_name = 'avoid_south'
    wall = SOUTH


class AvoidWest(AvoidWall):
    """Steer away from the west wall (-x)."""

    type_name = 'avoid_west'
    wall = WEST


class Speed(ProcessingNode):
    """
    Set the speed level from `distance_to_ball` (the paper's speed rule).

    Below the k-th threshold (m) the k-th level (m/s) applies, beyond the last the top level:
    < Db1 -> S1, [Db1, Db2) -> S2, [Db2, Db3) -> S3, >= Db3 -> S4.
    """

    type_name = 'speed'

    def __init__(self, params, context):
        """Take the levels and thresholds from the genome."""
        super().__init__(params, context)
        self.levels = tuple(context.speed_levels)
        self.thresholds = tuple(context.speed_thresholds)
        self._changes = tuple(CommandChange(speed=level) for level in self.levels)

    def act(self, observation):
        """Choose the level for the distance to the ball."""
        distance = observation.distance_to_ball
        for index, threshold in enumerate(self.thresholds):
            if distance < threshold:
                return self._changes[index]
        return self._changes[len(self.thresholds)]


class Steer(ProcessingNode):
    """A simple steering action: set the steering angle to `angle` (rad)."""

    params_schema = {
        'type': 'object', 'additionalProperties': False, 'properties': {'angle': _NUMBER},
    }
    default_angle = 0.0

    def __init__(self, params, context):
        """Read the angle, or take the type's default."""
        super().__init__(params, context)
        self._change = CommandChange(steering=float(params.get('angle', self.default_angle)))

    def act(self, observation):
        """Set the steering angle."""
        return self._change


class TurnLeft(Steer):
    """Steer 45 degrees to the left."""

    type_name = 'turn_left'
    default_angle = math.pi / 4


class TurnRight(Steer):
    """Steer 45 degrees to the right."""

    type_name = 'turn_right'
    default_angle = -math.pi / 4


class GoStraight(Steer):
    """Steer straight ahead."""

    type_name = 'go_straight'


class OrbitBall(ProcessingNode):
    """
    Shadow the ball: approach it, circle it at 8.5 cm and keep off the walls.

    `shadowing.Shadowing`, the behaviour of arm (d) as a pre-built system the GNP can call,
    as it calls the Fuzzy-RL node: it sets the speed (S4, S3, then S1 within 0.4 m of the
    ball; 0 while it stops or turns on the spot) and the steering. A node type of the orbit
    variant (config/evolve.yaml), not one of the paper's. Every instance in an
    individual shares one orbit (its direction).
    """

    type_name = 'orbit'

    def __init__(self, params, context):
        """Bind the individual's shared shadowing system."""
        super().__init__(params, context)
        shared = context.shared if context.shared is not None else {}
        self.system = shared.setdefault(self.type_name, Shadowing(context.speed_levels))
        self.orbit = self.system.orbit
        self.gain = context.steering_gain

    def reset(self, rng):
        """Start an episode: the orbit's direction is chosen anew."""
        self.system.reset()

    def act(self, observation):
        """Shadow: the speed, and the steering angle for the wanted turn rate."""
        speed, turn = self.system.step(observation)
        return CommandChange(speed=speed, steering=turn / self.gain)


PAPER_TYPES = (AvoidNorth, AvoidEast, AvoidSouth, AvoidWest, Speed)  # and learned.FuzzyRL
TYPES = PAPER_TYPES + (TurnLeft, TurnRight, GoStraight, OrbitBall)
