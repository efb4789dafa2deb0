"""
Shadowing the ball: circle it close without touching it, keeping the circle off the walls.

Algorithm 1 rewards a robot that stays within Db1 (10 cm) of the ball and never lets the
distance grow, and punishes every step within Dw2 (15 cm) of a wall. A pursuer that touches
the ball pushes it (it sticks to the robot's face) into a wall; what scores is an orbit
(issue 11). `Orbit` is that behaviour from the observations a GNP node sees:

1. the ball's bearing is held at +-90 deg by a feed-forward turn rate v sin(bearing) /
   distance plus `gain` (1/s) times the error, the wanted bearing being
   90 - atan(20 (distance - radius)) deg, so the distance never grows on the way in;
2. where the orbit point 0.6 rad ahead would come within `clearance` (m) of a wall: stop,
   turn on the spot (the distance stays) and orbit the other way;
3. a ball behind the robot (more than about 115 deg off), or a bearing error over 0.8 rad
   near the ball, turns the robot on the spot.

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
LOOK_AHEAD = 0.6  # rad around the ball: where the orbit is checked against the walls
SPIN_BEARING = 2.0  # rad: a ball this far off turns the robot on the spot
SPIN_ERROR = 0.8  # rad: a bearing error this large near the ball too
WALL_GUARD = 0.20  # m: a wall this near ahead turns the robot away


BRAKE_DISTANCE = 0.40  # m: within this of the ball the approach is at S1 (turning radius)
SLOWING_DISTANCE = 0.50  # m: within this, S3; beyond, S4


def approach_speed(distance, levels):
    """Return the approach speed (m/s) at `distance` (m) from the ball: S4, S3, then S1."""
    if distance < BRAKE_DISTANCE:
        return levels[0]
    if distance < SLOWING_DISTANCE:
        return levels[max(len(levels) - 2, 0)]
    return levels[-1]


class Orbit:
    """The orbit's state over an episode: its direction and a stop before a change of it."""

    def __init__(self, radius=0.085, gain=12.0, clearance=0.21):
        """Keep the orbit radius (m), the bearing gain (1/s) and the wall clearance (m)."""
        self.radius = radius
        self.gain = gain
        self.clearance = clearance
        self.reset()

    def reset(self):
        """Start an episode: no direction chosen yet."""
        self.side = 0  # +1: the ball kept on the left (counter-clockwise orbit), -1: right
        self.since_flip = FLIP_PAUSE
        self.stopping = 0

    def step(self, observation, speed):
        """
        Return (linear m/s, angular rad/s) that orbit at `speed` (m/s) for an Observation.

        The linear speed is `speed`, or 0 while the robot stops or turns on the spot.
        """
        o = observation
        bearing, distance = o.angle_to_ball, o.distance_to_ball
        if self.side == 0 and distance < SIDE_ZONE:
            self.side = 1 if bearing >= 0 else -1
        side = self.side or (1 if bearing >= 0 else -1)
        self.since_flip += 1
        if distance < ORBIT_ZONE and self.since_flip > FLIP_PAUSE and \
                self._blocked(o, side):
            self.side = side = -side
            self.since_flip = 0
            self.stopping = STOP_STEPS
        if self.stopping:
            # Stop before turning on the spot: a spin at speed slides off the circle.
            self.stopping -= 1
            return 0.0, 0.0
        wanted = math.pi / 2 - math.atan(APPROACH_SHARPNESS * max(distance - self.radius, 0.0))
        # In the orbit's frame (ball wanted on the left) the bearing is wrapped so that a
        # change of side turns the ball behind the robot, never across its nose.
        local = side * bearing
        if local <= -math.pi / 6:
            local += 2 * math.pi
        error = local - wanted
        turn = side * (speed * math.sin(local) / max(distance, 0.03) + self.gain * error)
        if abs(bearing) > SPIN_BEARING or (distance < ORBIT_ZONE and abs(error) > SPIN_ERROR):
            speed = 0.0  # turn on the spot: the distance to the ball stays as it is
        return speed, turn

    def _blocked(self, o, side):
        # The ball relative to the robot, the robot's angle around the ball, and the orbit
        # points LOOK_AHEAD rad ahead and behind: is ahead too near a wall, behind better?
        ball_x = o.distance_to_ball * math.cos(o.heading + o.angle_to_ball)
        ball_y = o.distance_to_ball * math.sin(o.heading + o.angle_to_ball)
        around = math.atan2(-ball_y, -ball_x)

        def clearance(angle):
            x = ball_x + self.radius * math.cos(angle)
            y = ball_y + self.radius * math.sin(angle)
            north, east, south, west = o.wall_distances
            return min(north - y, east - x, south + y, west + x)
        ahead = clearance(around + side * LOOK_AHEAD)
        return ahead < self.clearance and clearance(around - side * LOOK_AHEAD) >= ahead


class Shadowing:
    """Approach, orbit and wall guard: (linear m/s, angular rad/s) for an Observation."""

    def __init__(self, speed_levels, orbit_radius=0.085, gain=12.0, clearance=0.21,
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
        if o.distance_to_wall < WALL_GUARD and abs(o.angle_from_wall) < math.pi / 2:
            away = o.angle_from_wall if o.angle_from_wall else 1.0
            turn, speed = math.copysign(self.limit, away), self.levels[0]
        return speed, max(-self.limit, min(self.limit, turn))
