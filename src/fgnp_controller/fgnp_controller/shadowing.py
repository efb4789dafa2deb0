"""
Shadowing the ball: circle it close without touching it, keeping the circle off the walls.

Algorithm 1 rewards a robot that stays within Db1 (10 cm) of the ball and never lets the
distance grow, and punishes every step within Dw2 (15 cm) of a wall. A pursuer that touches
the ball pushes it (it sticks to the robot's face) into a wall; what scores is an orbit
(issue 11). `Orbit` is that behaviour from the observations a GNP node sees:

1. the ball's bearing is held at +-90 deg by a feed-forward turn rate v sin(bearing) /
   distance plus `gain` (1/s) times the error. The wanted bearing is
   90 - atan(20 (distance - radius)) deg on the way in; once inside the radius, the radius
   is the least distance reached so far (not below `MIN_RADIUS`): the tyres slip outward on
   the circle (about 2 deg at S1), and a bearing of exactly 90 deg lets the distance creep;
2. where the orbit point 0.6 rad ahead would come within `clearance` (m) of a wall: stop,
   turn on the spot (the distance stays) and orbit the other way;
3. a ball behind the robot (more than about 115 deg off near it, 70 deg from afar), or a
   bearing error over 0.8 rad near the ball, turns the robot on the spot until the error
   is under 0.3 rad;
4. a ball the orbit cannot circle off the walls (the robot spent more than half of the last
   second within Dw2 of one near the ball): the robot waits beside it instead, at the
   nearest point `PARK_CLEARANCE` from every wall and at least `PARK_GAP` from the ball,
   until the ball moves.

`Shadowing` adds the approach speed (S4, S3, then S1 within 0.4 m of the ball) and a wall
guard (a wall within 0.20 m ahead turns the robot away at S1 at the full turn rate). It is
arm (d), the shadowing rules (`fgnp_evolver.baselines.RuleController`), and the `orbit`
processing node of the orbit variant. ROS-free; SI units.
"""

import math

ORBIT_ZONE = 0.15  # m: within this of the ball the orbit may change direction
SIDE_ZONE = 0.3  # m: the orbit's direction is chosen when the ball first comes this near
FLIP_PAUSE = 15  # control steps between two changes of orbit direction
STOP_STEPS = 6  # control steps of standing still before turning on the spot
APPROACH_SHARPNESS = 20.0  # 1/m: how fast the wanted bearing swings to 90 deg near the orbit
MIN_RADIUS = 0.078  # m: the orbit holds no nearer (a spin nearer sweeps a corner into the ball)
LOOK_AHEAD = 0.6  # rad around the ball: where the orbit is checked against the walls
SPIN_BEARING = 2.0  # rad: a ball this far off near it turns the robot on the spot
FAR_SPIN_BEARING = 1.2  # rad: ... and from afar (a fast turning start runs into walls)
SPIN_ERROR = 0.8  # rad: a bearing error this large near the ball starts a turn on the spot
SPIN_DONE = 0.3  # rad: ... which goes on until the error is below this
WALL_GUARD = 0.20  # m: a wall this near ahead turns the robot away
WALL_BAND = 0.15  # m: Dw2, the band whose steps Algorithm 1 punishes
BAND_WINDOW = 60  # control steps (1 s) over which time in the band is counted near the ball
PARK_CLEARANCE = 0.17  # m: the waiting point's distance from every wall
PARK_GAP = 0.08  # m: the waiting point's least distance from the ball
PARK_SPEED = 0.5  # m/s: the fastest drive to the waiting point
PARK_SLOWING = 10.0  # 1/s: within 5 cm of the waiting point the speed falls with the distance
PARK_ARRIVED = 0.01  # m: this near the waiting point the robot stands and faces the ball
BALL_MOVED = 0.02  # m: a ball moved this far since the robot began to wait is circled again


BRAKE_DISTANCE = 0.40  # m: within this of the ball the approach is at S1 (turning radius)
SLOWING_DISTANCE = 0.50  # m: within this, S3; beyond, S4


def approach_speed(distance, levels):
    """Return the approach speed (m/s) at `distance` (m) from the ball: S4, S3, then S1."""
    if distance < BRAKE_DISTANCE:
        return levels[0]
    if distance < SLOWING_DISTANCE:
        return levels[max(len(levels) - 2, 0)]
    return levels[-1]


def _ball_offset(o):
    # The ball relative to the robot in the field's axes (m).
    angle = o.heading + o.angle_to_ball
    return o.distance_to_ball * math.cos(angle), o.distance_to_ball * math.sin(angle)


def _clearance(o, x, y):
    # Distance (m) from the nearest wall of a point given relative to the robot.
    north, east, south, west = o.wall_distances
    return min(north - y, east - x, south + y, west + x)


class Orbit:
    """The orbit's state over an episode: direction, stop, spin, radius held, waiting point."""

    def __init__(self, radius=0.085, gain=12.0, clearance=0.17):
        """Keep the orbit radius (m), the bearing gain (1/s) and the wall clearance (m)."""
        self.radius = radius
        self.gain = gain
        self.clearance = clearance
        self.reset()

    def reset(self):
        """Start an episode: no direction chosen yet, standing, not waiting."""
        self.side = 0  # +1: the ball kept on the left (counter-clockwise orbit), -1: right
        self.since_flip = FLIP_PAUSE
        self.stopping = 0
        self.spinning = False
        self.hold = self.radius  # m: the least distance reached inside the radius
        self.band = []  # near the ball: was the robot within WALL_BAND of a wall, per step
        self.parked_at = None  # the ball's wall distances when the robot began to wait

    @property
    def parking(self):
        """Whether the robot waits beside a ball it cannot circle."""
        return self.parked_at is not None

    def step(self, observation, speed):
        """
        Return (linear m/s, angular rad/s) that orbit at `speed` (m/s) for an Observation.

        The linear speed is `speed`, or less while the robot stops, turns on the spot or
        drives to its waiting point.
        """
        o = observation
        bearing, distance = o.angle_to_ball, o.distance_to_ball
        if self.side == 0 and distance < SIDE_ZONE:
            self.side = 1 if bearing >= 0 else -1
        side = self.side or (1 if bearing >= 0 else -1)
        self.since_flip += 1
        if self._waits(o):
            return self._park(o)
        if distance < ORBIT_ZONE and self.since_flip > FLIP_PAUSE and \
                self._blocked(o, side):
            self.side = side = -side
            self.since_flip = 0
            self.stopping = STOP_STEPS
        if self.stopping:
            # Stop before turning on the spot: a spin at speed slides off the circle.
            self.stopping -= 1
            return 0.0, 0.0
        wanted = math.pi / 2 - math.atan(APPROACH_SHARPNESS * self._radius_error(distance))
        # In the orbit's frame (ball wanted on the left) the bearing is wrapped so that a
        # change of side turns the ball behind the robot, never across its nose.
        local = side * bearing
        if local <= -math.pi / 6:
            local += 2 * math.pi
        error = local - wanted
        turn = side * (speed * math.sin(local) / max(distance, 0.03) + self.gain * error)
        spin_bearing = FAR_SPIN_BEARING if distance > SIDE_ZONE else SPIN_BEARING
        spin_error = SPIN_DONE if self.spinning else SPIN_ERROR
        self.spinning = abs(bearing) > spin_bearing or (
            distance < ORBIT_ZONE and abs(error) > spin_error)
        if self.spinning:
            speed = 0.0  # turn on the spot: the distance to the ball stays as it is
        return speed, turn

    def _radius_error(self, distance):
        # The distance (m) beyond the least distance reached inside the radius (the radius
        # itself until then), so the orbit holds where it is instead of creeping outward.
        if distance < self.radius:
            self.hold = min(self.hold, distance)
        elif distance > ORBIT_ZONE:
            self.hold = self.radius
        return distance - max(self.hold, MIN_RADIUS)

    def _waits(self, o):
        # Begin to wait after more than half of BAND_WINDOW steps near the ball in the
        # wall band; stop waiting once the ball has moved.
        ball_x, ball_y = _ball_offset(o)
        north, east, south, west = o.wall_distances
        ball_walls = (north - ball_y, east - ball_x, south + ball_y, west + ball_x)
        if self.parking:
            if max(abs(a - b) for a, b in zip(ball_walls, self.parked_at)) <= BALL_MOVED:
                return True
            self.parked_at = None
            self.band = []
        if o.distance_to_ball < ORBIT_ZONE:
            self.band.append(o.distance_to_wall < WALL_BAND)
            del self.band[:-BAND_WINDOW]
            if 2 * sum(self.band) > BAND_WINDOW:
                self.parked_at = ball_walls
                return True
        return False

    def _park(self, o):
        # The nearest point PARK_CLEARANCE from every wall, at least PARK_GAP from the ball.
        ball_x, ball_y = _ball_offset(o)
        north, east, south, west = o.wall_distances
        x = min(max(ball_x, PARK_CLEARANCE - west), east - PARK_CLEARANCE)
        y = min(max(ball_y, PARK_CLEARANCE - south), north - PARK_CLEARANCE)
        gap = math.hypot(x - ball_x, y - ball_y)
        if gap < PARK_GAP:
            if gap < 1e-9:  # the ball itself is clear: wait on the robot's side of it
                x, y, gap = 0.0, 0.0, max(o.distance_to_ball, 1e-9)
            x = ball_x + (x - ball_x) * PARK_GAP / gap
            y = ball_y + (y - ball_y) * PARK_GAP / gap
        to_go = math.hypot(x, y)
        if to_go < PARK_ARRIVED:
            return 0.0, 0.5 * self.gain * o.angle_to_ball  # stand and face the ball
        heading_error = math.remainder(math.atan2(y, x) - o.heading, 2 * math.pi)
        if abs(heading_error) > 1.0:
            return 0.0, self.gain * heading_error
        return min(PARK_SPEED, PARK_SLOWING * to_go), self.gain * heading_error

    def _blocked(self, o, side):
        # The robot's angle around the ball and the orbit points LOOK_AHEAD rad ahead and
        # behind: is ahead too near a wall, and behind no worse?
        ball_x, ball_y = _ball_offset(o)
        around = math.atan2(-ball_y, -ball_x)

        def clearance(angle):
            return _clearance(o, ball_x + self.radius * math.cos(angle),
                              ball_y + self.radius * math.sin(angle))
        ahead = clearance(around + side * LOOK_AHEAD)
        return ahead < self.clearance and clearance(around - side * LOOK_AHEAD) >= ahead


class Shadowing:
    """Approach, orbit and wall guard: (linear m/s, angular rad/s) for an Observation."""

    def __init__(self, speed_levels, orbit_radius=0.085, gain=12.0, clearance=0.17,
                 max_angular_speed=20.0):
        """Keep the speed levels (m/s), the orbit's constants and the turn-rate limit (rad/s)."""
        self.levels = tuple(speed_levels)
        self.orbit = Orbit(orbit_radius, gain, clearance)
        self.limit = max_angular_speed

    def reset(self):
        """Start an episode."""
        self.orbit.reset()

    def step(self, observation):
        """Return (linear m/s, angular rad/s), the turn rate within the limit."""
        o = observation
        speed, turn = self.orbit.step(o, approach_speed(o.distance_to_ball, self.levels))
        # The guard leaves a waiting robot alone: its point keeps PARK_CLEARANCE from walls.
        if not self.orbit.parking and o.distance_to_wall < WALL_GUARD and \
                abs(o.angle_from_wall) < math.pi / 2:
            away = o.angle_from_wall if o.angle_from_wall else 1.0
            turn, speed = math.copysign(self.limit, away), self.levels[0]
        return speed, max(-self.limit, min(self.limit, turn))
