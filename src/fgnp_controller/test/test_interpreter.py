"""Interpreter semantics: execution times, zero-time judgements, fuzzy branches, the guard."""

import math

from fgnp_controller import genome as genomes
from fgnp_controller.interpreter import Program
from fgnp_sim.observation import EAST, NORTH, Observation
import numpy as np
import pytest


def observation(angle_to_ball=0.0, distance=0.5, wall=EAST, wall_distance=0.5, heading=0.0):
    return Observation(angle_to_ball, distance, wall, wall_distance, 0.0, heading,
                       (0.5, 0.5, 0.5, 0.5))


def genome(nodes, **settings):
    document = genomes.empty_genome(**settings)
    document['nodes'] = nodes
    return genomes.validate(document)


def test_a_processing_node_with_time_5_runs_exactly_5_steps():
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'turn_left', 'time': 5, 'next': 2},
        {'id': 2, 'type': 'turn_right', 'time': 2, 'next': 1},
    ]))
    program.reset(0)
    for _ in range(14):
        program.step(observation())
    assert program.trace == [1] * 5 + [2] * 2 + [1] * 5 + [2] * 2
    assert program.visit_counts() == {0: 1, 1: 2, 2: 2}


def test_judgement_chains_take_zero_time():
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'nearest_wall', 'branches': [2, 2, 2, 2]},
        {'id': 2, 'type': 'nearest_wall', 'branches': [3, 3, 3, 3]},
        {'id': 3, 'type': 'nearest_wall', 'branches': [4, 4, 4, 4]},
        {'id': 4, 'type': 'go_straight', 'time': 1, 'next': 1},
    ]))
    program.reset(0)
    for _ in range(4):
        program.step(observation())
    assert program.trace == [4, 4, 4, 4]  # every step acts; the judgements cost no step
    assert program.visit_counts() == {0: 1, 1: 4, 2: 4, 3: 4, 4: 4}


def test_nearest_wall_follows_the_wall_branch():
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'nearest_wall', 'branches': [2, 3, 4, 5]},
        {'id': 2, 'type': 'go_straight', 'time': 1, 'next': 1},
        {'id': 3, 'type': 'turn_left', 'time': 1, 'next': 1},
        {'id': 4, 'type': 'turn_right', 'time': 1, 'next': 1},
        {'id': 5, 'type': 'go_straight', 'time': 1, 'next': 1},
    ]))
    program.reset(0)
    for wall in (0, 1, 2, 3, 1):
        program.step(observation(wall=wall))
    assert program.trace == [2, 3, 4, 5, 3]


BALL_ANGLE = [
    {'id': 0, 'type': 'start', 'next': 1},
    {'id': 1, 'type': 'ball_angle', 'branches': [2, 3, 4, 5, 6]},
] + [{'id': k, 'type': 'go_straight', 'time': 1, 'next': 1} for k in range(2, 7)]


@pytest.mark.parametrize('angle_deg', [10.0, -30.0, 60.0, -70.0])
def test_fuzzy_branch_frequencies_match_the_memberships(angle_deg):
    program = Program(genome(BALL_ANGLE))
    program.reset(123)
    draws = 20000
    angle = math.radians(angle_deg)
    for _ in range(draws):
        program.step(observation(angle_to_ball=angle))
    counts = np.array([program.trace.count(k) for k in range(2, 7)])
    sets = program.context.judgement_sets['ball_angle']
    from fgnp_controller.fuzzy import memberships
    degrees = np.array(memberships(sets, angle))
    expected = degrees / degrees.sum()
    assert np.all(counts[expected == 0] == 0)
    # Each count within 5 standard deviations of its binomial mean.
    sigma = np.sqrt(draws * expected * (1 - expected))
    assert np.all(np.abs(counts - draws * expected) <= 5 * sigma + 1e-9)
    assert expected.max() < 1  # two sets fire, so both branches are really drawn
    assert np.count_nonzero(counts) == 2


def test_max_mode_takes_the_largest_membership():
    program = Program(genome(BALL_ANGLE), branch_mode='max')
    program.reset(0)
    for angle in (10.0, -30.0, 30.0, -80.0, 100.0):
        program.step(observation(angle_to_ball=math.radians(angle)))
    # Sets: far_right, right, ahead, left, far_left -> branches 2..6.
    assert program.trace == [4, 3, 5, 2, 6]


def test_branch_draws_are_seeded():
    def run(seed):
        program = Program(genome(BALL_ANGLE))
        program.reset(seed)
        for _ in range(200):
            program.step(observation(angle_to_ball=0.4))
        return program.trace
    assert run(5) == run(5)
    assert run(5) != run(6)


def test_a_judgement_visited_again_in_one_step_draws_its_branch_afresh():
    # Ball 10 degrees right: `right` and `ahead` both fire. `right` leads back to the same
    # judgement, `ahead` to a processing node: each visit must draw anew (the memberships are
    # computed once per observation, the branch is not), so the chain ends on `ahead` long
    # before the guard, and the node is visited more than once per step.
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'ball_angle', 'branches': [2, 1, 3, 2, 2]},
        {'id': 2, 'type': 'turn_left', 'time': 1, 'next': 1},
        {'id': 3, 'type': 'go_straight', 'time': 1, 'next': 1},
    ] + [{'id': k, 'type': 'go_straight', 'time': 1, 'next': 1} for k in range(4, 40)]))
    program.reset(7)  # 40 nodes: the guard ends a chain after 40 hops
    steps = 500
    for _ in range(steps):
        program.step(observation(angle_to_ball=math.radians(-10.0)))
    assert program.guard_events == 0
    assert set(program.trace) == {3}
    assert program.visits[1] > 1.1 * steps


def test_the_guard_ends_a_judgement_only_cycle_with_the_previous_command():
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'turn_left', 'time': 1, 'next': 2},
        {'id': 2, 'type': 'nearest_wall', 'branches': [3, 3, 3, 3]},
        {'id': 3, 'type': 'nearest_wall', 'branches': [2, 2, 2, 2]},
    ]))
    program.reset(0)
    first = program.step(observation())
    assert program.guard_events == 0
    again = [program.step(observation()) for _ in range(3)]
    assert again == [first] * 3
    assert program.guard_events == 3
    assert program.trace[0] == 1 and set(program.trace[1:]) <= {2, 3}


@pytest.mark.parametrize('idle', ['keep', 'stop'])
def test_a_step_no_node_commands_keeps_the_command_or_stops_the_robot(idle):
    # speed (S2 at 15 cm), turn_left, then avoid_east far from its wall (no change), then a
    # judgement-only cycle; the program's speed and steering outlive the stops.
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'speed', 'time': 1, 'next': 2},
        {'id': 2, 'type': 'turn_left', 'time': 1, 'next': 3},
        {'id': 3, 'type': 'avoid_east', 'time': 2, 'next': 4},
        {'id': 4, 'type': 'ball_angle', 'branches': [1, 1, 5, 1, 1]},
        {'id': 5, 'type': 'nearest_wall', 'branches': [4, 4, 4, 4]},
    ], steering_gain=1.0, idle=idle))
    assert ('idle' in program.genome) == (idle == 'stop')  # the default is not written
    program.reset(0)
    near = observation(distance=0.15)
    moving = program.step(near), program.step(near)
    assert moving == ((1.0, 0.0), (1.0, pytest.approx(math.pi / 4)))
    avoiding = [program.step(near) for _ in range(2)]
    cycling = [program.step(near) for _ in range(3)]  # ahead: 4 -> 5 -> 4 ... guard
    assert program.guard_events == 3
    idle_command = moving[1] if idle == 'keep' else (0.0, 0.0)
    assert avoiding + cycling == [idle_command] * 5
    assert program.speed == 1.0 and program.steering == pytest.approx(math.pi / 4)


def test_an_idle_wait_ends_the_standstill_and_starts_again_after_a_command():
    # speed, turn_left, then avoid_east far from its wall for 4 steps, and round again: with
    # idle_wait 2, the first 2 of the 4 stand still and the last 2 drive the kept command.
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'speed', 'time': 1, 'next': 2},
        {'id': 2, 'type': 'turn_left', 'time': 1, 'next': 3},
        {'id': 3, 'type': 'avoid_east', 'time': 4, 'next': 1},
    ], steering_gain=1.0, idle='stop', idle_wait=2))
    program.reset(0)
    near = observation(distance=0.15)
    commands = [program.step(near) for _ in range(12)]
    drive = (1.0, pytest.approx(math.pi / 4))
    still = (0.0, 0.0)
    assert commands == [(1.0, 0.0), drive, still, still, drive, drive,
                        drive, drive, still, still, drive, drive]
    assert program.idle_steps == 4


def test_an_idle_wait_ends_a_judgement_only_cycle_and_starts_again_each_episode():
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'turn_left', 'time': 1, 'next': 2},
        {'id': 2, 'type': 'nearest_wall', 'branches': [3, 3, 3, 3]},
        {'id': 3, 'type': 'nearest_wall', 'branches': [2, 2, 2, 2]},
    ], steering_gain=1.0, idle='stop', idle_wait=3))
    drive = (0.5, pytest.approx(math.pi / 4))
    for seed in (0, 1):  # the second episode waits 3 steps again
        program.reset(seed)
        commands = [program.step(observation()) for _ in range(7)]
        assert commands == [drive] + [(0.0, 0.0)] * 3 + [drive] * 3
    assert program.guard_events == 6


def test_idle_repeat_runs_the_last_processing_node_again_in_a_judgement_only_cycle():
    # The speed node, then a judgement-only cycle: with repeat, the speed node goes on acting
    # on what it sees, as a program of that node alone does; keep drives its first command.
    cycle = [{'id': 0, 'type': 'start', 'next': 1},
             {'id': 1, 'type': 'speed', 'time': 1, 'next': 2},
             {'id': 2, 'type': 'nearest_wall', 'branches': [3, 3, 3, 3]},
             {'id': 3, 'type': 'nearest_wall', 'branches': [2, 2, 2, 2]}]
    alone = Program(genome([{'id': 0, 'type': 'start', 'next': 1},
                            {'id': 1, 'type': 'speed', 'time': 1, 'next': 1}]))
    seen = [observation(distance=d) for d in (0.15, 0.15, 0.6, 0.9, 0.3, 0.05)]
    alone.reset(0)
    wanted = [alone.step(o) for o in seen]
    assert len(set(wanted)) >= 3  # the speed node commands differently on these
    repeat = Program(genome(cycle, idle='repeat'))
    assert repeat.genome['idle'] == 'repeat'
    repeat.reset(0)
    assert [repeat.step(o) for o in seen] == wanted
    assert repeat.guard_events == 5 and repeat.trace == [1] * 6
    assert repeat.visit_counts()[1] == 1  # acting again is not entering the node again
    keep = Program(genome(cycle))
    keep.reset(0)
    assert [keep.step(o) for o in seen] == [wanted[0]] * 6


def test_idle_after_wait_repeat_stands_still_for_the_wait_then_runs_the_last_node_again():
    # The speed node, then a judgement-only cycle: with idle stop and a wait of 2, the cycle
    # stands still for 2 steps; then keep drives the speed node's first command blind, while
    # repeat runs the speed node on what it sees, as a program of that node alone does.
    cycle = [{'id': 0, 'type': 'start', 'next': 1},
             {'id': 1, 'type': 'speed', 'time': 1, 'next': 2},
             {'id': 2, 'type': 'nearest_wall', 'branches': [3, 3, 3, 3]},
             {'id': 3, 'type': 'nearest_wall', 'branches': [2, 2, 2, 2]}]
    seen = [observation(distance=d) for d in (0.15, 0.6, 0.6, 0.15, 0.9, 0.3, 0.05)]
    alone = Program(genome([{'id': 0, 'type': 'start', 'next': 1},
                            {'id': 1, 'type': 'speed', 'time': 1, 'next': 1}]))
    alone.reset(0)
    wanted = [alone.step(o) for o in seen]
    assert len(set(wanted[3:])) >= 3  # the speed node commands differently after the wait
    still = (0.0, 0.0)
    repeat = Program(genome(cycle, idle='stop', idle_wait=2, idle_after_wait='repeat'))
    assert repeat.genome['idle_after_wait'] == 'repeat'
    for seed in (0, 1):  # the wait starts again each episode
        repeat.reset(seed)
        assert [repeat.step(o) for o in seen] == [wanted[0], still, still] + wanted[3:]
        assert repeat.trace == [1, 2, 2, 1, 1, 1, 1]  # standing in the cycle, then acting
        assert repeat.guard_events == 6
    keep = Program(genome(cycle, idle='stop', idle_wait=2))
    keep.reset(0)
    assert [keep.step(o) for o in seen] == [wanted[0], still, still] + [wanted[0]] * 4


def test_idle_after_wait_pauses_again_in_a_cycle_entered_after_a_command():
    # A cycle of two judgements with the east wall nearest; with the north wall nearest the
    # first hands over to the speed node. Each time the cycle is entered after the speed
    # node's command it stands still for the wait of 2 again, then the speed node acts again.
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'speed', 'time': 1, 'next': 2},
        {'id': 2, 'type': 'nearest_wall', 'branches': [1, 3, 3, 3]},
        {'id': 3, 'type': 'nearest_wall', 'branches': [2, 2, 2, 2]},
    ], idle='stop', idle_wait=2, idle_after_wait='repeat'))
    east, north = observation(distance=0.15), observation(distance=0.15, wall=NORTH)
    program.reset(0)
    seen = [east, east, east, east, north, east, east, east]
    commands = [program.step(o) for o in seen]
    drive, still = commands[0], (0.0, 0.0)
    assert drive != still
    assert commands == [drive, still, still, drive, drive, still, still, drive]
    assert program.trace == [1, 2, 2, 1, 1, 2, 2, 1]
    assert program.guard_events == 6


def test_idle_repeat_keeps_the_first_command_until_a_node_has_acted_in_the_episode():
    # A cycle of two judgements that leaves for the speed node only with the east wall
    # nearest: the first episode sees it once, the second never.
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'nearest_wall', 'branches': [2, 3, 2, 2]},
        {'id': 2, 'type': 'nearest_wall', 'branches': [1, 1, 1, 1]},
        {'id': 3, 'type': 'speed', 'time': 1, 'next': 1},
    ], idle='repeat'))
    east, north = observation(distance=0.15), observation(distance=0.15, wall=NORTH)
    program.reset(0)
    first = program.command
    moved = [program.step(o) for o in (east, north, north)]
    assert moved[0] != first and moved == [moved[0]] * 3 and program.trace == [3, 3, 3]
    program.reset(1)
    assert program.command == first
    assert [program.step(north) for _ in range(3)] == [first] * 3
    assert set(program.trace) <= {1, 2} and program.guard_events == 3


def test_a_bad_idle_is_refused_with_its_path():
    document = genomes.empty_genome(idle='stop')
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 1},
                         {'id': 1, 'type': 'turn_left', 'time': 1, 'next': 1}]
    assert genomes.validate(document)['idle'] == 'stop'
    document['idle'] = 'coast'
    with pytest.raises(genomes.GenomeError, match='idle'):
        genomes.validate(document)
    document['idle'] = 'stop'
    for wait in (0, -1, 2.5, 30.0, True, 'long', 10 ** 7):
        document['idle_wait'] = wait
        with pytest.raises(genomes.GenomeError, match=r'\$\.idle_wait'):
            genomes.validate(document)
    document['idle_wait'] = 30
    assert genomes.validate(document)['idle_wait'] == 30
    del document['idle']  # keep: the robot never stands still, so a wait means nothing
    with pytest.raises(genomes.GenomeError, match='idle_wait: a wait needs idle: stop'):
        genomes.validate(document)
    document['idle'] = 'repeat'  # a cycle acts again: no standstill either
    with pytest.raises(genomes.GenomeError, match='idle_wait: a wait needs idle: stop'):
        genomes.validate(document)
    document['idle'] = 'stop'
    for after in ('repeat', 'keep'):
        document['idle_after_wait'] = after
        assert genomes.validate(document)['idle_after_wait'] == after
    for after in ('stop', 'drive', None, 1):
        document['idle_after_wait'] = after
        with pytest.raises(genomes.GenomeError, match='idle_after_wait'):
            genomes.validate(document)
    document['idle_after_wait'] = 'repeat'
    del document['idle_wait']  # no wait: the standstill never ends, nothing drives after it
    with pytest.raises(genomes.GenomeError, match='idle_after_wait: what drives after a wait'):
        genomes.validate(document)
    del document['idle_after_wait']
    for where in genomes.ONLINE_LEARNING_MODES:
        document['online_learning'] = where
        assert genomes.validate(document)['online_learning'] == where
    for where in ('seen', 'nowhere', True, None):
        document['online_learning'] = where
        with pytest.raises(genomes.GenomeError, match='online_learning'):
            genomes.validate(document)


def test_command_is_speed_level_and_steering_times_gain_clamped():
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'speed', 'time': 1, 'next': 2},
        {'id': 2, 'type': 'turn_left', 'time': 1, 'next': 3},
        {'id': 3, 'type': 'turn_right', 'time': 1, 'params': {'angle': -10.0}, 'next': 1},
    ], steering_gain=4.0), max_angular_speed=20.0)
    program.reset(0)
    assert program.step(observation(distance=0.05)) == (0.5, 0.0)  # S1 under Db1
    assert program.step(observation(distance=0.05)) == (0.5, pytest.approx(math.pi))
    assert program.step(observation()) == (0.5, -20.0)  # -40 rad/s clamped to the limit
    assert program.step(observation(distance=0.15))[0] == 1.0
    program.step(observation())
    program.step(observation())
    assert program.step(observation(distance=0.3))[0] == 1.5
    program.step(observation())
    program.step(observation())
    assert program.step(observation(distance=0.5))[0] == 2.0  # >= Db3 gives S4


def test_initial_command_is_s1_straight():
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'nearest_wall', 'branches': [2, 2, 2, 2]},
        {'id': 2, 'type': 'nearest_wall', 'branches': [1, 1, 1, 1]},
    ]))
    program.reset(0)
    assert program.step(observation()) == (0.5, 0.0)


def test_avoid_wall_turns_away_only_when_near_and_facing():
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'avoid_east', 'time': 1, 'next': 1},
    ], steering_gain=1.0))
    program.reset(0)
    near = (0.5, 0.1, 0.5, 0.5)
    facing = Observation(0.0, 0.5, EAST, 0.1, 0.2, 0.2, near)
    assert program.step(facing)[1] == pytest.approx(math.pi / 2)  # turn, limited to 90 deg
    away = Observation(0.0, 0.5, EAST, 0.1, 2.0, 2.0, near)
    assert program.step(away)[1] == pytest.approx(math.pi / 2)  # unchanged: no new steering
    program.reset(0)
    far = Observation(0.0, 0.5, EAST, 0.4, 0.0, 0.0, (0.5, 0.4, 0.5, 0.5))
    assert program.step(far)[1] == 0.0


def test_ball_wall_distance_judges_the_balls_distance_to_the_wall_nearest_it():
    from fgnp_controller.nodes.judgement import BallWallDistance
    from fgnp_sim.observation import observe
    sets = dict(genomes.DEFAULT_JUDGEMENT_SETS, ball_wall_distance=[
        {'name': name, 'points': list(points)} for name, points in BallWallDistance.default_sets])
    program = Program(genome([
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'ball_wall_distance', 'branches': [2, 3, 3]},
        {'id': 2, 'type': 'turn_left', 'time': 1, 'next': 1},
        {'id': 3, 'type': 'turn_right', 'time': 1, 'next': 1},
    ], judgement_sets=sets), branch_mode='max')
    program.reset(0)
    # The robot off the middle, turned (its nearest wall the south one, 25 cm off); the ball
    # 10 cm from the north wall (near: within 25 cm), then 30 cm from the south wall (far),
    # then 20 cm from the west wall (near), the robot facing another way each time.
    for heading, ball in ((2.0, (0.1, 0.55)), (-1.0, (0.3, -0.35)), (0.5, (-0.55, -0.2))):
        program.step(observe(0.2, -0.4, heading, *ball, 0.75, 0.65))
    assert program.trace == [2, 3, 2]
