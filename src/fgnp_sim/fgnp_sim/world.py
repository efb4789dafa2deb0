"""
The MiroSot field in pymunk: a differential-drive robot, a ball and four walls.

Coordinates (REP 103): origin at the field centre, x along the length, y along the width,
yaw counter-clockwise, every quantity in SI units. Top-down, so there is no gravity: the
robot's wheels and the ball's rolling resistance are velocity servos with bounded force
between the body and the static ground (pymunk's `examples/tank.py` does the same).

A `World` is reset for each episode and builds a fresh `pymunk.Space` each time, so that no
cached contact impulse carries over (pymunk #181): the same seed and the same commands give
bit-identical states.
"""

import math
from typing import NamedTuple

import numpy as np
import pymunk

from .observation import wrap_angle
from .parameters import WorldConfig

ROBOT, BALL, WALL = 1, 2, 3
GRAVITY = 9.81  # m/s^2, only for the ball's rolling resistance
# Walls are thick, so that nothing tunnels through them at any speed the robot reaches.
WALL_THICKNESS = 0.05  # m
COLLISION_SLOP = 1e-4  # m of overlap the solver leaves uncorrected
_CHIPMUNK_CALLS = ('cpSpaceStep', 'cpBodySetVelocity', 'cpBodyGetAngle', 'cpBodyGetPosition',
                   'cpBodyGetVelocity', 'cpBodyGetAngularVelocity')


def chipmunk_calls():
    """
    Return pymunk's chipmunk library (`pymunk._chipmunk.lib`), or None where it differs.

    Why: on this small scene pymunk's Python wrappers (Space.step's bookkeeping, property
    setters through a `__setattr__` mixin, a Vec2d per read) cost more than chipmunk's own
    stepping. A World steps and reads its bodies by the same chipmunk calls those wrappers
    make, with the same numbers (test_world checks the two ways agree bit for bit); with a
    pymunk build that lacks them it uses the public API.
    """
    try:
        from pymunk._chipmunk import lib
    except ImportError:
        return None
    if not all(hasattr(lib, name) for name in _CHIPMUNK_CALLS) or not all(
            hasattr(kind, handle) for kind, handle in ((pymunk.Space(), '_space'),
                                                       (pymunk.Body(), '_body'))):
        return None
    return lib


CHIPMUNK = chipmunk_calls()


class State(NamedTuple):
    """
    The world after a control step, flat so that a list of them is one numpy matrix.

    Poses in m and rad (field frame), velocities in m/s and rad/s, `time` in s. `command_*`
    is the (sanitised) command applied during the step that produced this state.
    """

    episode: int
    step: int
    time: float
    robot_x: float
    robot_y: float
    robot_theta: float
    robot_vx: float
    robot_vy: float
    robot_omega: float
    ball_x: float
    ball_y: float
    ball_vx: float
    ball_vy: float
    command_linear: float
    command_angular: float
    wall_contact: bool
    done: bool


STATE_FIELDS = State._fields
STATE_INDEX = {name: i for i, name in enumerate(STATE_FIELDS)}


class Pose(NamedTuple):
    """A planar pose: x, y in m, theta in rad."""

    x: float
    y: float
    theta: float = 0.0


class ResetError(ValueError):
    """A reset that cannot be done (for instance poses off the field or overlapping)."""


def sanitise_command(linear, angular, max_linear, max_angular):
    """
    Return (linear, angular, problem): non-finite values become 0, others are clamped.

    `problem` is None for a command within limits, else a short description of the fix.
    """
    if -max_linear <= linear <= max_linear and -max_angular <= angular <= max_angular:
        return linear, angular, None
    fixed = []
    for value, limit in ((linear, max_linear), (angular, max_angular)):
        if not math.isfinite(value):
            fixed.append(0.0)
        else:
            fixed.append(min(max(value, -limit), limit))
    return fixed[0], fixed[1], (
        f'command (linear {linear!r} m/s, angular {angular!r} rad/s) is not finite or out of '
        f'range; applied (linear {fixed[0]!r}, angular {fixed[1]!r})')


def wheel_speeds(linear, angular, wheel_base, max_wheel_speed):
    """Left and right wheel speeds (m/s) for a command, scaled into the wheel limit."""
    left = linear - 0.5 * angular * wheel_base
    right = linear + 0.5 * angular * wheel_base
    largest = max(abs(left), abs(right))
    if largest > max_wheel_speed:
        scale = max_wheel_speed / largest
        left *= scale
        right *= scale
    return left, right


class _Bodies(NamedTuple):
    space: pymunk.Space
    robot_body: pymunk.Body
    robot_shape: pymunk.Shape
    ball_body: pymunk.Body
    ball_shape: pymunk.Shape
    drive: tuple  # the kinematic wheel bodies, left and right


def _overlap_problem(space, robot_shape, ball_shape):
    """Why the robot or ball overlaps something in a fresh space, or None."""
    names = {ROBOT: 'robot', BALL: 'ball', WALL: 'a wall'}
    for shape, name in ((robot_shape, 'robot'), (ball_shape, 'ball')):
        for hit in space.shape_query(shape):
            return f'the {name} overlaps {names[hit.shape.collision_type]}'
    return None


class World:
    """The simulated field. `reset` starts an episode, `step` advances one control period."""

    def __init__(self, config=None, chipmunk=CHIPMUNK):
        """Create a world; call `reset` before `step`. `chipmunk=None`: pymunk's API only."""
        self.chipmunk = chipmunk
        self.config = config if config is not None else WorldConfig()
        c = self.config
        self.half_length = 0.5 * c.field_length
        self.half_width = 0.5 * c.field_width
        self.substep_dt = c.control_period / c.substeps
        self.ball_radius = 0.5 * c.ball_diameter
        self._robot_half_diagonal = c.robot_size / math.sqrt(2.0)
        self.space = None
        self.episode = 0
        self.step_count = 0
        self.max_steps = 0
        self.time = 0.0
        self.command = (0.0, 0.0)
        self.wall_contact = False
        self.last_state = None

    # -- episode set-up ------------------------------------------------------------------

    def reset(self, seed=0, robot=None, ball=None, episode=0, max_steps=0):
        """
        Start an episode; return its step-0 state.

        Without poses, robot and ball are placed at random from `seed`: centres at least
        `start_wall_clearance` from the walls and `start_separation` apart, random heading.
        Given poses (`Pose`) must lie on the field without overlap, else `ResetError`.
        The seed also drives the ball kicks of `ball_mode = kicked`.
        """
        c = self.config
        rng = np.random.default_rng(seed)
        if (robot is None) != (ball is None):
            raise ResetError('give both robot and ball poses, or neither')
        given = robot is not None
        if not given:
            robot, ball = self._random_poses(rng)
        else:
            robot, ball = Pose(*robot), Pose(*ball)
            problem = self._pose_problem(robot, ball)
            if problem:
                raise ResetError(problem)
        bodies = self._build_space(robot, ball)
        if given:
            problem = _overlap_problem(bodies.space, bodies.robot_shape, bodies.ball_shape)
            if problem:
                raise ResetError(problem)
        # Only a reset that succeeds replaces the running episode.
        self.space = bodies.space
        self.robot_body = bodies.robot_body
        self.ball_body = bodies.ball_body
        self.drive = bodies.drive
        # The chipmunk handles of the space, the robot, its wheels and the ball
        # (_substeps_direct, _state): pymunk keeps them alive with the objects above.
        self._handles = None if self.chipmunk is None else (
            bodies.space._space, bodies.robot_body._body,
            *(wheel._body for wheel in bodies.drive), bodies.ball_body._body)
        self.rng = rng
        self.episode = int(episode)
        self.max_steps = int(max_steps)
        self.step_count = 0
        self.time = 0.0
        self.command = (0.0, 0.0)
        self.wall_contact = False
        self._next_kick = self._draw_kick_interval() if c.ball_mode == 'kicked' else -1
        self.last_state = self._state()
        return self.last_state

    def _random_poses(self, rng):
        c = self.config
        margin = c.start_wall_clearance
        low = (-self.half_length + margin, -self.half_width + margin)
        high = (self.half_length - margin, self.half_width - margin)
        for _ in range(10000):
            rx, ry, bx, by = rng.uniform(low * 2, high * 2)
            if math.hypot(bx - rx, by - ry) >= c.start_separation and \
                    self._clear_of_corners(rx, ry) and self._clear_of_corners(bx, by):
                heading = rng.uniform(-math.pi, math.pi)
                return Pose(float(rx), float(ry), float(heading)), Pose(float(bx), float(by))
        raise ResetError('the field is too small for start_separation')

    def _clear_of_corners(self, x, y):
        # With corner triangles, a random start keeps start_wall_clearance from their long
        # side too: the line |x| + |y| = half length + half width - corner size.
        c = self.config
        if not c.corner_triangles:
            return True
        gap = self.half_length + self.half_width - c.corner_size - abs(x) - abs(y)
        return gap / math.sqrt(2.0) >= c.start_wall_clearance

    def _pose_problem(self, robot, ball):
        values = (robot.x, robot.y, robot.theta, ball.x, ball.y)
        if not all(isinstance(v, (int, float)) and math.isfinite(v) for v in values):
            return f'poses must be finite numbers, got robot {tuple(robot)}, ball {tuple(ball)}'
        half = 0.5 * self.config.robot_size
        cos, sin = abs(math.cos(robot.theta)), abs(math.sin(robot.theta))
        extent_x = half * (cos + sin)
        extent_y = half * (sin + cos)
        if abs(robot.x) + extent_x > self.half_length or \
                abs(robot.y) + extent_y > self.half_width:
            return (f'robot at ({robot.x:.3f}, {robot.y:.3f}) m is not inside the field '
                    f'({2 * self.half_length:.2f} m x {2 * self.half_width:.2f} m)')
        r = self.ball_radius
        if abs(ball.x) + r > self.half_length or abs(ball.y) + r > self.half_width:
            return (f'ball at ({ball.x:.3f}, {ball.y:.3f}) m is not inside the field '
                    f'({2 * self.half_length:.2f} m x {2 * self.half_width:.2f} m)')
        return None

    def _build_space(self, robot, ball):
        c = self.config
        space = pymunk.Space()
        space.iterations = 10
        # pymunk's default slop (0.1) is in its length unit, here metres: 10 cm of allowed
        # overlap. A tenth of a millimetre suits bodies of centimetres.
        space.collision_slop = COLLISION_SLOP
        static = space.static_body
        hl, hw, t = self.half_length, self.half_width, WALL_THICKNESS
        # Segment centre lines lie outside the field, so the inner faces are the boundary.
        walls = [
            pymunk.Segment(static, (-hl - 2 * t, hw + t), (hl + 2 * t, hw + t), t),
            pymunk.Segment(static, (hl + t, -hw - 2 * t), (hl + t, hw + 2 * t), t),
            pymunk.Segment(static, (-hl - 2 * t, -hw - t), (hl + 2 * t, -hw - t), t),
            pymunk.Segment(static, (-hl - t, -hw - 2 * t), (-hl - t, hw + 2 * t), t),
        ]
        if c.corner_triangles:
            s = c.corner_size
            for sx in (-1, 1):
                for sy in (-1, 1):
                    corner = (sx * hl, sy * hw)
                    walls.append(pymunk.Poly(static, [
                        corner, (sx * (hl - s), sy * hw), (sx * hl, sy * (hw - s))]))
        for wall in walls:
            wall.elasticity = c.wall_elasticity
            wall.friction = c.friction
            wall.collision_type = WALL
        space.add(*walls)

        size = c.robot_size
        moment = pymunk.moment_for_box(c.robot_mass, (size, size))
        robot_body = pymunk.Body(c.robot_mass, moment)
        robot_body.position = (robot.x, robot.y)
        robot_body.angle = robot.theta
        robot_shape = pymunk.Poly.create_box(robot_body, (size, size))
        robot_shape.elasticity = c.robot_elasticity
        robot_shape.friction = c.friction
        robot_shape.collision_type = ROBOT
        # The drive: two wheels, each a ground contact that grips with at most half the
        # traction force (robot_mass x max_acceleration / 2), in any direction together (a
        # friction circle). A kinematic body per wheel carries that wheel's commanded rolling
        # velocity; a velocity-only pivot joint at the wheel pulls the body to it within the
        # force limit, which also keeps the wheel from sliding sideways. The turning torque is
        # the two wheel forces times their lever arm, so a robot pressed against a wall can
        # always spin free: wheels saturated in opposite directions hold nothing back.
        grip = 0.5 * c.robot_mass * c.max_acceleration
        wheels = []
        for side in (1.0, -1.0):  # left (+y in the body frame), right
            wheel = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            wheel.position = robot_body.local_to_world((0.0, side * 0.5 * c.wheel_base))
            joint = pymunk.PivotJoint(wheel, robot_body, (0, 0), (0.0, side * 0.5 * c.wheel_base))
            joint.max_bias = 0.0
            joint.error_bias = 0.0
            joint.max_force = grip
            wheels.append((wheel, joint))
        space.add(robot_body, robot_shape, *(part for pair in wheels for part in pair))
        drive = tuple(wheel for wheel, _ in wheels)

        r = self.ball_radius
        ball_body = pymunk.Body(c.ball_mass, pymunk.moment_for_circle(c.ball_mass, 0, r))
        ball_body.position = (ball.x, ball.y)
        ball_shape = pymunk.Circle(ball_body, r)
        ball_shape.elasticity = c.ball_elasticity
        ball_shape.friction = c.friction
        ball_shape.collision_type = BALL
        rolling = pymunk.PivotJoint(static, ball_body, (0, 0), (0, 0))
        rolling.max_bias = 0.0
        rolling.max_force = c.ball_rolling_resistance * c.ball_mass * GRAVITY
        space.add(ball_body, ball_shape, rolling)

        space.on_collision(ROBOT, WALL, pre_solve=self._on_wall_contact)
        space.reindex_shapes_for_body(robot_body)
        space.reindex_shapes_for_body(ball_body)
        return _Bodies(space, robot_body, robot_shape, ball_body, ball_shape, drive)

    def _on_wall_contact(self, arbiter, space, data):
        self.wall_contact = True

    def _draw_kick_interval(self):
        c = self.config
        if c.kick_rate <= 0.0:
            return -1
        steps = self.rng.exponential(1.0 / c.kick_rate) / c.control_period
        if not math.isfinite(steps):
            # A rate so small (subnormal) that its mean interval overflows: no kick comes.
            return -1
        return self.step_count + max(1, int(round(steps)))

    def _kick(self):
        c = self.config
        direction = self.rng.uniform(-math.pi, math.pi)
        speed = self.rng.uniform(0.0, c.kick_speed)
        impulse = c.ball_mass * speed
        self.ball_body.apply_impulse_at_local_point(
            (impulse * math.cos(direction), impulse * math.sin(direction)))
        self._next_kick = self._draw_kick_interval()

    # -- stepping --------------------------------------------------------------------------

    @property
    def done(self):
        """Tell whether the episode has reached max_steps (never when max_steps is 0)."""
        return 0 < self.max_steps <= self.step_count

    def step(self, linear, angular):
        """
        Advance one control period under a (linear m/s, angular rad/s) command.

        Returns (state, problem): `problem` is None, or why the command was changed (it is
        sanitised first, so NaN, infinite or huge values never reach pymunk).
        """
        c = self.config
        linear, angular, problem = sanitise_command(
            linear, angular, c.max_linear_speed, c.max_angular_speed)
        left, right = wheel_speeds(linear, angular, c.wheel_base, c.max_wheel_speed)
        if self._next_kick == self.step_count:
            self._kick()
        self.wall_contact = False
        if self.chipmunk is None:
            self._substeps(left, right)
        else:
            self._substeps_direct(left, right)
        self.step_count += 1
        self.time = self.step_count * c.control_period
        self.command = (linear, angular)
        self.last_state = self._state()
        return self.last_state, problem

    def _substeps(self, left, right):
        # Each wheel rolls along the heading at its own speed and grips sideways.
        body = self.robot_body
        left_wheel, right_wheel = self.drive
        space_step = self.space.step
        dt = self.substep_dt
        for _ in range(self.config.substeps):
            heading = body.angle
            cos, sin = math.cos(heading), math.sin(heading)
            left_wheel.velocity = (left * cos, left * sin)
            right_wheel.velocity = (right * cos, right * sin)
            space_step(dt)

    def _substeps_direct(self, left, right):
        # As _substeps, by the chipmunk calls pymunk's wrappers make (chipmunk_calls). The
        # space is locked as Space.step locks it, but Space.step's work after the step (adds,
        # removals and post-step callbacks a collision callback deferred) is not done: the
        # World's one callback, _on_wall_contact, only sets a flag.
        lib = self.chipmunk
        get_angle, set_velocity, space_step = (lib.cpBodyGetAngle, lib.cpBodySetVelocity,
                                               lib.cpSpaceStep)
        cos, sin = math.cos, math.sin
        handle, body, left_wheel, right_wheel, _ = self._handles
        dt = self.substep_dt
        space = self.space
        space._locked = True
        try:
            for _ in range(self.config.substeps):
                heading = get_angle(body)
                c, s = cos(heading), sin(heading)
                set_velocity(left_wheel, (left * c, left * s))
                set_velocity(right_wheel, (right * c, right * s))
                space_step(handle, dt)
        finally:
            space._locked = False

    def _state(self):
        lib = self.chipmunk
        if lib is None:
            robot = self.robot_body
            ball = self.ball_body
            rx, ry = robot.position
            rvx, rvy = robot.velocity
            bx, by = ball.position
            bvx, bvy = ball.velocity
            angle, omega = robot.angle, robot.angular_velocity
        else:
            _, robot, _, _, ball = self._handles
            position, velocity = lib.cpBodyGetPosition, lib.cpBodyGetVelocity
            rp, rv, bp, bv = position(robot), velocity(robot), position(ball), velocity(ball)
            rx, ry, rvx, rvy, bx, by, bvx, bvy = rp.x, rp.y, rv.x, rv.y, bp.x, bp.y, bv.x, bv.y
            angle, omega = lib.cpBodyGetAngle(robot), lib.cpBodyGetAngularVelocity(robot)
        return State(self.episode, self.step_count, self.time, rx, ry, wrap_angle(angle),
                     rvx, rvy, omega, bx, by, bvx, bvy, self.command[0], self.command[1],
                     self.wall_contact, self.done)
