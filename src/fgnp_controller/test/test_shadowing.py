"""The shadowing variant's nodes: the orbit (and its shared state) and the ball-distance sets."""

import math

from fgnp_controller import genome as genomes
from fgnp_controller.interpreter import Program
from fgnp_controller.shadowing import (approach_speed, BAND_WINDOW, Orbit, PARK_CLEARANCE,
                                       Shadowing, STOP_STEPS)
from fgnp_sim.observation import EAST, Observation
import numpy as np
import pytest


def observation(angle_to_ball=0.0, distance=0.5, heading=0.0, walls=(0.5, 0.5, 0.5, 0.5),
                angle_from_wall=0.0):
    return Observation(angle_to_ball, distance, EAST, min(walls), angle_from_wall, heading,
                       walls)


def genome(nodes):
    document = genomes.empty_genome()
    document['nodes'] = nodes
    return document


@pytest.mark.parametrize('side', [1, -1])
def test_the_orbit_keeps_the_ball_abeam_at_its_radius(side):
    # On the circle with the ball abeam, the turn is the circle's own rate v / r.
    orbit = Orbit(radius=0.085)
    turn = orbit.step(observation(side * math.pi / 2, 0.085), 0.5)
    assert turn[0] == 0.5
    assert turn[1] == pytest.approx(side * 0.5 / 0.085)


@pytest.mark.parametrize('distance, level', [(1.2, 3), (0.45, 2), (0.3, 0), (0.05, 0)])
def test_the_approach_brakes_to_s1_where_the_turning_radius_allows_the_orbit(distance, level):
    levels = genomes.PAPER_SPEED_LEVELS
    assert approach_speed(distance, levels) == levels[level]


def test_the_orbit_node_approaches_fast_from_afar():
    document = genomes.validate(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'orbit', 'time': 1, 'next': 1}]))
    program = Program(document)
    program.reset(0)
    speed, angular = program.step(observation(0.0, 1.0))
    # Heads for the orbit's tangent point, a few degrees off the ball 1 m ahead.
    assert speed == document['speed_levels'][-1] and -1.0 < angular < 0.0


def test_the_orbit_turns_on_the_spot_for_a_ball_behind():
    speed, turn = Orbit().step(observation(math.radians(170), 0.3), 1.0)
    assert speed == 0.0 and turn > 0.0


def test_the_orbit_stops_and_reverses_where_its_circle_meets_a_wall():
    # Ball on the robot's left, 12 cm from the east wall straight ahead: the counter-
    # clockwise circle runs into the wall, so the orbit stops and goes the other way round.
    orbit = Orbit(radius=0.085, clearance=0.21)
    walls = (0.5, 0.2, 0.5, 1.0)  # north, east, south, west (m from the robot)
    first = orbit.step(observation(math.pi / 2, 0.085, walls=walls), 0.5)
    assert orbit.side == -1 and first == (0.0, 0.0)
    for _ in range(STOP_STEPS - 1):
        assert orbit.step(observation(math.pi / 2, 0.085, walls=walls), 0.5) == (0.0, 0.0)
    speed, turn = orbit.step(observation(math.pi / 2, 0.085, walls=walls), 0.5)
    assert turn < 0.0  # turns clockwise, the ball behind it, to put it on the right


def test_inside_the_radius_the_orbit_holds_the_least_distance_reached():
    orbit = Orbit(radius=0.085)
    orbit.step(observation(math.pi / 2, 0.080), 0.5)
    speed, turn = orbit.step(observation(math.pi / 2, 0.082), 0.5)
    # Drifted out 2 mm: it turns in more than the circle's own rate to get back.
    assert turn > speed / 0.082


def test_from_afar_a_ball_well_off_the_nose_turns_the_robot_on_the_spot():
    assert Orbit().step(observation(math.radians(80), 1.0), 2.0)[0] == 0.0
    assert Orbit().step(observation(math.radians(50), 1.0), 2.0)[0] == 2.0


def test_a_ball_the_orbit_cannot_circle_off_the_wall_is_waited_beside():
    # Ball abeam on the left, 5.5 cm from the north wall; the robot 14 cm from it, in the
    # band Algorithm 1 punishes. After half a second there it goes to wait 17 cm from the
    # wall: straight south of where it is, so it first turns on the spot to face south.
    orbit = Orbit(radius=0.085)
    walls = (0.14, 0.5, 0.5, 0.5)
    near_wall = observation(math.pi / 2, 0.085, walls=walls, angle_from_wall=math.pi / 2)
    for _ in range(BAND_WINDOW // 2 + 1):
        command = orbit.step(near_wall, 0.5)
    assert orbit.parking
    assert command[0] == 0.0 and command[1] < 0.0
    # Arrived (17 cm from the wall, facing the ball): it stands.
    there = observation(math.pi / 2, 0.085 + PARK_CLEARANCE - 0.14,
                        walls=(PARK_CLEARANCE, 0.5, 0.47, 0.5), angle_from_wall=math.pi / 2)
    speed, turn = orbit.step(there, 0.5)
    assert speed == 0.0 and turn == pytest.approx(0.5 * orbit.gain * math.pi / 2)
    # The ball moved away from the wall: it circles again.
    moved = observation(math.pi / 2, 0.2, walls=(PARK_CLEARANCE, 0.5, 0.47, 0.5))
    orbit.step(moved, 0.5)
    assert not orbit.parking


@pytest.mark.parametrize('angle_from_wall, sign', [(0.3, 1), (-0.3, -1)])
def test_a_wall_near_ahead_turns_the_robot_away_at_s1(angle_from_wall, sign):
    levels = genomes.PAPER_SPEED_LEVELS
    system = Shadowing(levels, max_angular_speed=20.0)
    near = observation(0.0, 1.0, walls=(0.5, 0.15, 0.5, 0.5), angle_from_wall=angle_from_wall)
    assert system.step(near) == (levels[0], sign * 20.0)
    behind = near._replace(angle_from_wall=2.0)  # the wall behind: the approach goes on
    assert system.step(behind)[0] == levels[-1]


def test_the_orbit_keeps_its_direction_in_the_open():
    orbit = Orbit()
    for _ in range(50):
        orbit.step(observation(math.pi / 2, 0.085), 0.5)
    assert orbit.side == 1


def test_the_orbit_node_sets_s1_and_the_steering_for_the_turn_rate():
    document = genomes.validate(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'orbit', 'time': 1, 'next': 1}]))
    program = Program(document, max_angular_speed=100.0)
    program.reset(0)
    speed, angular = program.step(observation(-math.pi / 2, 0.085))
    assert speed == document['speed_levels'][0]
    assert angular == pytest.approx(-speed / 0.085)


def test_orbit_nodes_of_one_individual_share_one_orbit():
    document = genomes.validate(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'orbit', 'time': 1, 'next': 2},
        {'id': 2, 'type': 'orbit', 'time': 1, 'next': 1}]))
    program = Program(document)
    first, second = (impl for impl in program.impls if impl is not None)
    assert first.orbit is second.orbit
    program.reset(0)
    program.step(observation(math.pi / 2, 0.2))
    assert second.orbit.side == 1
    program.reset(1)
    assert first.orbit.side == 0  # a new episode chooses the direction anew
    assert Program(document).impls[1].orbit is not first.orbit  # not across individuals


def test_random_genomes_get_the_ball_distance_sets_and_three_branches():
    document = genomes.random_genome({'ball_distance': 2, 'orbit': 1},
                                     np.random.default_rng(0))
    names = [s['name'] for s in document['judgement_sets']['ball_distance']]
    assert names == ['near', 'middle', 'far']
    assert [len(n['branches']) for n in document['nodes'] if 'branches' in n] == [3, 3]
    paper = genomes.random_genome({'ball_angle': 1, 'speed': 1}, np.random.default_rng(0))
    assert list(paper['judgement_sets']) == ['ball_angle']  # the paper's genomes unchanged


def test_a_ball_distance_node_without_sets_is_refused():
    with pytest.raises(genomes.GenomeError, match='branches'):
        genomes.validate(genome([
            {'id': 0, 'type': 'start', 'next': 1},
            {'id': 1, 'type': 'ball_distance', 'branches': [2, 2, 2]},
            {'id': 2, 'type': 'orbit', 'time': 1, 'next': 1}]))


@pytest.mark.parametrize('distance, branch', [(0.05, 0), (0.2, 1), (0.9, 2)])
def test_ball_distance_takes_the_set_of_the_distance(distance, branch):
    document = genomes.random_genome({'ball_distance': 1, 'orbit': 1},
                                     np.random.default_rng(0))
    document['nodes'][0]['next'] = 1
    document['nodes'][1]['branches'] = [2, 2, 2]
    document['nodes'][2]['next'] = 1
    program = Program(genomes.validate(document), branch_mode='max')
    judge = program.impls[1]
    assert judge.choose(observation(0.0, distance), None, False) == branch
