"""
What the robot perceives: the observations of the paper, in SI units (m, rad).

One module serves the controller (scalar functions, one call per control step, plain `math`
for speed) and the fitness (the same quantities over whole episodes as numpy arrays).

=================  =========  ===========================================================
observation        unit       meaning
=================  =========  ===========================================================
angle_to_ball      rad        bearing of the ball centre from the robot heading, ccw
                              positive, in (-pi, pi]
distance_to_ball   m          robot centre to ball centre
nearest_wall       index      which wall is closest to the robot centre: 0 N (+y), 1 E (+x),
                              2 S (-y), 3 W (-x); ties go to the lower index
distance_to_wall   m          robot centre to that wall
angle_from_wall    rad        robot heading relative to the direction from the robot straight
                              to the nearest wall, in (-pi, pi]; |angle| >= pi/2 faces away
heading            rad        the robot's yaw in the field frame, in (-pi, pi]
wall_distances     m          robot centre to the N, E, S and W walls
=================  =========  ===========================================================
"""

import math
from typing import NamedTuple

import numpy as np

NORTH, EAST, SOUTH, WEST = range(4)
WALL_NAMES = ('N', 'E', 'S', 'W')
# Direction (rad) from the robot straight towards each wall.
WALL_DIRECTIONS = (math.pi / 2, 0.0, -math.pi / 2, math.pi)

_TWO_PI = 2.0 * math.pi


class Observation(NamedTuple):
    """The observations of one state (see the module docstring for units)."""

    angle_to_ball: float
    distance_to_ball: float
    nearest_wall: int
    distance_to_wall: float
    angle_from_wall: float
    heading: float
    wall_distances: tuple


def wrap_angle(angle):
    """Wrap an angle (rad) into (-pi, pi]."""
    wrapped = math.remainder(angle, _TWO_PI)
    return math.pi if wrapped == -math.pi else wrapped


def observe(robot_x, robot_y, robot_theta, ball_x, ball_y, half_length, half_width):
    """Observations of one state; poses in m and rad, field half sizes in m."""
    dx = ball_x - robot_x
    dy = ball_y - robot_y
    angle_to_ball = wrap_angle(math.atan2(dy, dx) - robot_theta)
    distances = (half_width - robot_y, half_length - robot_x,
                 robot_y + half_width, robot_x + half_length)
    wall = distances.index(min(distances))
    return Observation(angle_to_ball, math.hypot(dx, dy), wall, distances[wall],
                       wrap_angle(robot_theta - WALL_DIRECTIONS[wall]), wrap_angle(robot_theta),
                       distances)


def wrap_angles(angles):
    """Wrap an array of angles (rad) into (-pi, pi]."""
    wrapped = np.remainder(angles + np.pi, _TWO_PI) - np.pi
    return np.where(wrapped <= -np.pi, np.pi, wrapped)


def observe_arrays(robot_x, robot_y, robot_theta, ball_x, ball_y, half_length, half_width):
    """Observations of many states at once, as a dict of numpy arrays (same units)."""
    robot_x = np.asarray(robot_x, dtype=float)
    robot_y = np.asarray(robot_y, dtype=float)
    dx = np.asarray(ball_x, dtype=float) - robot_x
    dy = np.asarray(ball_y, dtype=float) - robot_y
    distances = np.stack([half_width - robot_y, half_length - robot_x,
                          robot_y + half_width, robot_x + half_length])
    wall = np.argmin(distances, axis=0)
    directions = np.asarray(WALL_DIRECTIONS)[wall]
    return {
        'angle_to_ball': wrap_angles(np.arctan2(dy, dx) - robot_theta),
        'distance_to_ball': np.hypot(dx, dy),
        'nearest_wall': wall,
        'distance_to_wall': np.take_along_axis(distances, wall[None, :], axis=0)[0],
        'angle_from_wall': wrap_angles(np.asarray(robot_theta, dtype=float) - directions),
    }
