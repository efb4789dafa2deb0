"""Physics core: drive, turn, walls, ball, determinism and bad input (no ROS)."""

import math

from fgnp_sim.parameters import WORLD_SETTINGS, WorldConfig
from fgnp_sim.world import (
    CHIPMUNK, Pose, ResetError, sanitise_command, wheel_speeds, World)
import numpy as np
import pytest


def drive(world, linear, angular, steps):
    states = []
    for _ in range(steps):
        state, _ = world.step(linear, angular)
        states.append(state)
    return states


def test_straight_line_speed_matches_command():
    world = World()
    world.reset(robot=Pose(-0.6, 0.0, 0.0), ball=Pose(0.0, 0.5))
    states = drive(world, 1.0, 0.0, 45)  # 0.75 s: accelerated, still short of the wall
    late = states[-10:]
    for state in late:
        speed = math.hypot(state.robot_vx, state.robot_vy)
        assert speed == pytest.approx(1.0, rel=0.05)
        assert abs(state.robot_vy) < 1e-6  # along the heading: no sideways slide
    travelled = late[-1].robot_x - late[0].robot_x
    assert travelled == pytest.approx(1.0 * 9 / 60, rel=0.05)


def test_robot_accelerates_within_the_motor_limit():
    config = WorldConfig()
    world = World(config)
    world.reset(robot=Pose(-0.6, 0.0, 0.0), ball=Pose(0.0, 0.5))
    state, _ = world.step(2.0, 0.0)
    assert state.robot_vx <= config.max_acceleration * config.control_period + 1e-9
    assert state.robot_vx > 0.0


def test_turn_rate_matches_command():
    world = World()
    world.reset(robot=Pose(0.0, 0.0, 0.0), ball=Pose(0.5, 0.5))
    states = drive(world, 0.0, 3.0, 60)
    for state in states[-20:]:
        assert state.robot_omega == pytest.approx(3.0, rel=0.05)
    turned = states[-1].robot_theta - states[-21].robot_theta
    assert math.remainder(turned, 2 * math.pi) == pytest.approx(3.0 * 20 / 60, rel=0.05)


def test_wheel_limit_keeps_curvature():
    left, right = wheel_speeds(2.0, 20.0, 0.065, 2.0)
    assert max(abs(left), abs(right)) == pytest.approx(2.0)
    assert (right - left) / 0.065 / ((left + right) / 2) == pytest.approx(20.0 / 2.0)


@pytest.mark.parametrize('heading', [0.0, math.pi / 2, math.pi, -math.pi / 2, 0.7])
def test_robot_driven_into_a_wall_stays_inside_with_contact(heading):
    world = World()
    ball = Pose(-0.6 * math.cos(heading), -0.5 * math.sin(heading))
    world.reset(robot=Pose(0.0, 0.0, heading), ball=ball)
    states = drive(world, 2.0, 0.0, 600)  # 10 s at full speed
    half = world.config.robot_size / 2
    for state in states:
        assert abs(state.robot_x) < world.half_length - half * 0.9
        assert abs(state.robot_y) < world.half_width - half * 0.9
    assert states[-1].wall_contact
    assert sum(s.wall_contact for s in states) > 300


def test_no_wall_contact_in_open_field():
    world = World()
    world.reset(robot=Pose(0.0, 0.0, 0.0), ball=Pose(0.5, 0.5))
    assert not any(s.wall_contact for s in drive(world, 0.5, 0.0, 30))


def test_a_hit_moves_the_ball():
    world = World()
    world.reset(robot=Pose(-0.4, 0.0, 0.0), ball=Pose(0.0, 0.0))
    states = drive(world, 1.0, 0.0, 30)
    assert states[-1].ball_x > 0.05
    assert max(s.ball_vx for s in states) > 0.5


def test_ball_rolls_to_a_stop_and_bounces_off_walls():
    world = World()
    world.reset(robot=Pose(-0.6, -0.5, 0.0), ball=Pose(0.5, 0.0))
    world.ball_body.velocity = (1.5, 0.0)
    states = drive(world, 0.0, 0.0, 600)
    assert min(s.ball_vx for s in states) < -0.5  # came back off the east wall
    assert math.hypot(states[-1].ball_vx, states[-1].ball_vy) < 1e-3


def test_passive_ball_stays_put():
    world = World()
    world.reset(robot=Pose(-0.6, -0.5, 0.0), ball=Pose(0.3, 0.2))
    states = drive(world, 0.0, 0.0, 100)
    assert (states[-1].ball_x, states[-1].ball_y) == (0.3, 0.2)


def test_kicked_ball_moves_from_the_seed():
    world = World(WorldConfig(ball_mode='kicked', kick_rate=5.0))
    world.reset(seed=3, robot=Pose(-0.6, -0.5, 0.0), ball=Pose(0.3, 0.2))
    states = drive(world, 0.0, 0.0, 200)
    assert math.hypot(states[-1].ball_x - 0.3, states[-1].ball_y - 0.2) > 0.01


def extreme_values(setting):
    """In-range values at the edges of float range: the ends, subnormal and tiny."""
    values = {setting.low, setting.high, math.nextafter(setting.low, math.inf),
              math.nextafter(setting.high, 0.0), 5e-324, 1e-308, 1e-300}
    return sorted(int(v) if setting.integer else v for v in values
                  if setting.low <= v <= setting.high)


def test_every_world_setting_at_the_edge_of_float_range_plays_an_episode():
    # A kick rate of 5e-324 1/s once made the mean interval infinite and the next reset
    # raised OverflowError (found by the parameter fuzz target): the simulator died.
    played = 0
    for setting in WORLD_SETTINGS:
        if setting.choices or isinstance(setting.default, bool):
            continue
        for value in extreme_values(setting):
            overrides = {'ball_mode': 'kicked', 'kick_rate': 100.0, setting.name: value}
            try:
                world = World(WorldConfig(**overrides))
                world.reset(seed=1, max_steps=60)
            except ValueError:
                continue  # refused with a reason (a ResetError is one): a clear error
            for step in range(60):
                state, _ = world.step(2.0 * math.sin(step), 20.0 * math.cos(step / 7))
            assert all(math.isfinite(v) for v in state[2:14]), (setting.name, value)
            played += 1
    assert played > 100


def run_episode(seed, config=None, steps=1000, **world_options):
    world = World(config, **world_options)
    states = [world.reset(seed=seed, max_steps=steps)]
    rng = np.random.default_rng(seed + 100)
    commands = rng.uniform([-2.0, -10.0], [2.0, 10.0], size=(steps, 2))
    for linear, angular in commands:
        states.append(world.step(float(linear), float(angular))[0])
    return states


@pytest.mark.parametrize('ball_mode', ['passive', 'kicked'])
def test_same_seed_and_commands_give_identical_states(ball_mode):
    config = WorldConfig(ball_mode=ball_mode)
    first = run_episode(7, config)
    second = run_episode(7, config)
    assert first == second
    assert first[-1].done and not first[-2].done
    assert run_episode(8, config) != first


@pytest.mark.parametrize('ball_mode', ['passive', 'kicked'])
def test_direct_chipmunk_calls_give_the_states_of_pymunks_api(ball_mode):
    # The World's fast path (chipmunk_calls) must not change a number: every state of
    # episodes with wall contacts, kicks and bounces equals the public API's, bit for bit.
    assert CHIPMUNK is not None  # the pinned pymunk has them; without, the World is slower
    config = WorldConfig(ball_mode=ball_mode)
    for seed in (3, 7, 11):
        direct = run_episode(seed, config, steps=600)
        public = run_episode(seed, config, steps=600, chipmunk=None)
        assert direct == public
        assert any(state.wall_contact for state in direct)


def test_random_starts_keep_clearances():
    world = World()
    for seed in range(200):
        state = world.reset(seed=seed)
        for x, y in ((state.robot_x, state.robot_y), (state.ball_x, state.ball_y)):
            assert world.half_length - abs(x) >= 0.10
            assert world.half_width - abs(y) >= 0.10
        assert math.hypot(state.ball_x - state.robot_x, state.ball_y - state.robot_y) >= 0.30


@pytest.mark.parametrize('linear, angular', [
    (float('nan'), 0.0), (0.0, float('nan')), (float('inf'), 1.0), (-float('inf'), 0.0),
    (1e300, -1e300), (5.0, 0.0),
])
def test_bad_commands_never_reach_pymunk(linear, angular):
    world = World()
    world.reset(robot=Pose(0.0, 0.0, 0.0), ball=Pose(0.5, 0.5))
    for _ in range(30):
        state, problem = world.step(linear, angular)
        assert problem is not None
        assert all(math.isfinite(v) for v in state[2:15])
    assert abs(state.command_linear) <= world.config.max_linear_speed
    assert abs(state.command_angular) <= world.config.max_angular_speed


def test_sanitise_command():
    assert sanitise_command(1.0, -2.0, 2.0, 20.0) == (1.0, -2.0, None)
    assert sanitise_command(float('nan'), 30.0, 2.0, 20.0)[:2] == (0.0, 20.0)
    assert sanitise_command(-3.0, float('-inf'), 2.0, 20.0)[:2] == (-2.0, 0.0)


@pytest.mark.parametrize('robot, ball, reason', [
    (Pose(0.9, 0.0, 0.0), Pose(0.0, 0.0), 'robot'),
    (Pose(0.0, 0.0, 0.0), Pose(0.0, 0.66), 'ball'),
    (Pose(0.73, 0.0, math.pi / 4), Pose(0.0, 0.0), 'robot'),
    (Pose(0.0, 0.0, 0.0), Pose(0.03, 0.0), 'overlaps'),
    (Pose(float('nan'), 0.0, 0.0), Pose(0.3, 0.0), 'finite'),
    (Pose(0.0, 0.0, float('inf')), Pose(0.3, 0.0), 'finite'),
])
def test_impossible_poses_are_refused_with_the_reason(robot, ball, reason):
    world = World()
    with pytest.raises(ResetError, match=reason):
        world.reset(robot=robot, ball=ball)


def test_a_refused_reset_keeps_the_previous_episode():
    world = World()
    world.reset(robot=Pose(0.0, 0.0, 0.0), ball=Pose(0.5, 0.5))
    drive(world, 1.0, 0.0, 30)
    before = world.last_state
    with pytest.raises(ResetError):
        world.reset(robot=Pose(0.0, 0.0, 0.0), ball=Pose(0.0, 0.0))
    assert world.last_state == before
    state, _ = world.step(1.0, 0.0)
    assert state.step == 31
    assert state.robot_x > before.robot_x > 0.2


def test_pose_touching_the_wall_is_allowed():
    world = World()
    state = world.reset(robot=Pose(0.75 - 0.0376, 0.0, 0.0), ball=Pose(0.0, 0.0))
    assert state.robot_x == pytest.approx(0.7124)


def test_fresh_space_per_episode():
    world = World()
    world.reset(seed=1)
    first = world.space
    world.reset(seed=1)
    assert world.space is not first


def test_random_starts_keep_clear_of_the_corner_triangles():
    config = WorldConfig(corner_triangles=True, corner_size=0.3)
    world = World(config)
    limit = world.half_length + world.half_width - config.corner_size
    for seed in range(300):
        state = world.reset(seed=seed)
        for x, y in ((state.robot_x, state.robot_y), (state.ball_x, state.ball_y)):
            assert (limit - abs(x) - abs(y)) / math.sqrt(2) >= config.start_wall_clearance


def test_corner_triangles_keep_the_robot_out_of_the_corner():
    world = World(WorldConfig(corner_triangles=True))
    world.reset(robot=Pose(0.5, 0.4, math.atan2(1.3, 1.5)), ball=Pose(-0.5, -0.5))
    states = drive(world, 1.0, 0.0, 240)
    corner_distance = abs(states[-1].robot_x - 0.75) + abs(states[-1].robot_y - 0.65)
    assert corner_distance > 0.07
    assert any(s.wall_contact for s in states)


WALL_DIRECTIONS = {'east': 0.0, 'north': math.pi / 2, 'west': math.pi, 'south': -math.pi / 2}


@pytest.mark.parametrize('turn', [(0.5, 20.0), (0.0, 20.0)], ids=['forward', 'on-the-spot'])
@pytest.mark.parametrize('speed', [1.0, 2.0])
@pytest.mark.parametrize('oblique', [0.0, 0.5, 1.0])
@pytest.mark.parametrize('wall', sorted(WALL_DIRECTIONS))
def test_robot_pressed_on_a_wall_turns_away(wall, oblique, speed, turn):
    # A real two-wheeled robot spins free of a wall: the turn comes from the wheel forces,
    # which a wall contact cannot hold back. Driven into the wall for 1 s, it then turns
    # at least 90 degrees within 1 s.
    direction = WALL_DIRECTIONS[wall]
    world = World()
    robot = Pose(0.2 * math.cos(direction), 0.2 * math.sin(direction), direction + oblique)
    ball = Pose(-0.4 * math.cos(direction), -0.4 * math.sin(direction) + 0.1)
    world.reset(robot=robot, ball=ball)
    pressing = drive(world, speed, 0.0, 60)
    assert any(state.wall_contact for state in pressing)
    previous = pressing[-1].robot_theta
    turned = 0.0
    for state in drive(world, *turn, 60):
        turned += math.remainder(state.robot_theta - previous, 2 * math.pi)
        previous = state.robot_theta
    assert turned > math.pi / 2


def test_flush_robot_spins_on_the_spot():
    # Face flush with the east wall, pushing into it, then a turn on the spot.
    world = World()
    half = 0.5 * world.config.robot_size
    world.reset(robot=Pose(world.half_length - half - 1e-4, 0.0, 0.0), ball=Pose(0.0, 0.0))
    drive(world, 1.0, 0.0, 30)
    states = drive(world, 0.0, 10.0, 30)
    assert all(abs(state.robot_x) < world.half_length for state in states)
    turned = sum(math.remainder(b.robot_theta - a.robot_theta, 2 * math.pi)
                 for a, b in zip(states, states[1:]))
    assert turned > math.pi / 2


LEAK_PROBE = """
from fgnp_sim.heap import release_free_memory
from fgnp_sim.world import World

def rss_mb():
    with open('/proc/self/status') as status:
        return next(int(line.split()[1]) for line in status if line.startswith('VmRSS')) / 1024

world = World()
marks = {}
for k in range(1, 12001):
    world.reset(seed=k)
    world.step(1.0, 2.0)
    if k in (3000, 12000):
        # Live memory: a collection, and free heap pages returned (glibc's malloc_trim), so
        # that how the heap happens to be fragmented is not counted; a kept space still is.
        release_free_memory()
        marks[k] = rss_mb()
print(marks[3000], marks[12000])
"""


def test_resets_do_not_grow_memory():
    # A fresh space per episode must not keep the old ones alive: after 3,000 resets,
    # 9,000 more add less than 15 MB of live memory (the leak of issue 13, ~4 MB a thousand
    # resets, would add 36; without the trim a loaded machine once measured 15.2 MB of
    # fragmentation). In a process of its own, so that no other test's memory counts.
    import subprocess
    import sys
    out = subprocess.run([sys.executable, '-c', LEAK_PROBE], capture_output=True, text=True,
                         timeout=300, check=True).stdout.split()
    warm, later = float(out[0]), float(out[1])
    assert later - warm < 15.0, (warm, later)
