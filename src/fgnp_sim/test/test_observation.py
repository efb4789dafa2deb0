"""Observations: scalar and array forms, conventions of the paper's section 2."""

import math

from fgnp_sim.observation import (EAST, NORTH, observe, observe_arrays, SOUTH, WEST,
                                  wrap_angle, wrap_angles)
import numpy as np
import pytest

HL, HW = 0.75, 0.65


def test_ball_ahead_left_right_and_behind():
    assert observe(0, 0, 0, 0.3, 0, HL, HW).angle_to_ball == 0.0
    assert observe(0, 0, 0, 0, 0.3, HL, HW).angle_to_ball == pytest.approx(math.pi / 2)
    assert observe(0, 0, 0, 0, -0.3, HL, HW).angle_to_ball == pytest.approx(-math.pi / 2)
    assert observe(0, 0, 0, -0.3, 0, HL, HW).angle_to_ball == pytest.approx(math.pi)
    assert observe(0, 0, math.pi / 2, 0.3, 0, HL, HW).angle_to_ball == \
        pytest.approx(-math.pi / 2)


def test_distance_to_ball():
    assert observe(0.1, 0.2, 1.0, 0.4, 0.6, HL, HW).distance_to_ball == pytest.approx(0.5)


@pytest.mark.parametrize('x, y, wall, distance', [
    (0.0, 0.6, NORTH, 0.05), (0.7, 0.0, EAST, 0.05), (0.0, -0.55, SOUTH, 0.10),
    (-0.74, 0.1, WEST, 0.01),
])
def test_nearest_wall_and_distance(x, y, wall, distance):
    obs = observe(x, y, 0.0, 0.0, 0.0, HL, HW)
    assert obs.nearest_wall == wall
    assert obs.distance_to_wall == pytest.approx(distance)


def test_angle_from_wall_facing_towards_and_away():
    towards_north = observe(0.0, 0.6, math.pi / 2, 0.0, 0.0, HL, HW)
    assert towards_north.angle_from_wall == pytest.approx(0.0)
    away_from_north = observe(0.0, 0.6, -math.pi / 2, 0.0, 0.0, HL, HW)
    assert abs(away_from_north.angle_from_wall) == pytest.approx(math.pi)
    along_north = observe(0.0, 0.6, 0.0, 0.0, 0.0, HL, HW)
    assert along_north.angle_from_wall == pytest.approx(-math.pi / 2)
    towards_west = observe(-0.7, 0.0, math.pi - 0.1, 0.0, 0.0, HL, HW)
    assert towards_west.angle_from_wall == pytest.approx(-0.1)


def test_wrap_is_half_open():
    assert wrap_angle(-math.pi) == math.pi
    assert wrap_angle(3 * math.pi) == pytest.approx(math.pi)
    assert wrap_angle(0.5 + 4 * math.pi) == pytest.approx(0.5)
    wrapped = wrap_angles(np.array([-math.pi, math.pi, 7.0, -7.0]))
    assert np.all(wrapped > -math.pi) and np.all(wrapped <= math.pi)


def test_arrays_agree_with_scalars():
    rng = np.random.default_rng(0)
    n = 500
    rx, ry = rng.uniform(-HL, HL, n), rng.uniform(-HW, HW, n)
    bx, by = rng.uniform(-HL, HL, n), rng.uniform(-HW, HW, n)
    theta = rng.uniform(-4, 4, n)
    arrays = observe_arrays(rx, ry, theta, bx, by, HL, HW)
    for i in range(n):
        obs = observe(rx[i], ry[i], theta[i], bx[i], by[i], HL, HW)
        assert arrays['nearest_wall'][i] == obs.nearest_wall
        assert arrays['distance_to_wall'][i] == pytest.approx(obs.distance_to_wall, abs=1e-12)
        assert arrays['distance_to_ball'][i] == pytest.approx(obs.distance_to_ball, abs=1e-12)
        for name in ('angle_to_ball', 'angle_from_wall'):
            difference = math.remainder(arrays[name][i] - getattr(obs, name), 2 * math.pi)
            assert abs(difference) < 1e-9
