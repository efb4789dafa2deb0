"""
Baseline controllers for the experiment, played by the same episode runner and fitness.

* `fuzzy_rl_only_genome()`: the pre-trained Fuzzy-RL pursuit system alone, with the speed rule
  and no wall avoidance, written as a genome (start -> speed -> fuzzy_rl -> speed ...).
* `RuleController`: hand-written rules that shadow the ball without touching it, the best
  rules found for Algorithm 1 in this simulator (issue 11). From the observations a GNP node
  sees:

  1. approach at S4 / S3 and brake to S1 within `brake` (0.40 m) of the ball;
  2. orbit the ball at `orbit_radius` (8.5 cm): the bearing of the ball is held at +-90 deg by
     a feed-forward turn rate v sin(bearing) / distance plus `gain` (12 1/s) times the error,
     the wanted bearing being 90 - atan(20 (distance - radius)) deg, so the distance never
     grows on the way in;
  3. where the orbit point 0.6 rad ahead would come within `clearance` (0.21 m) of a wall:
     stop, turn on the spot (the distance stays) and orbit the other way;
  4. a ball behind the robot (more than about 115 deg off) turns it on the spot; a wall
     within 0.20 m ahead turns it away at S1.

  On the experiment's 50 first held-out episodes: 4,425 mean, zero wall contacts, 0.13 m
  from the ball on average (the old pursuit-and-avoid rules: -33,807).
"""

import math

from fgnp_controller import genome as genomes

ORBIT_ZONE = 0.15  # m: within this of the ball the orbit rules apply
FLIP_PAUSE = 15  # control steps between two changes of orbit direction
STOP_STEPS = 6  # control steps of standing still before turning on the spot
APPROACH_SHARPNESS = 20.0  # 1/m: how fast the wanted bearing swings to 90 deg near the orbit
LOOK_AHEAD = 0.6  # rad around the ball: where the orbit is checked against the walls
SPIN_BEARING = 2.0  # rad: a ball this far off turns the robot on the spot
SPIN_ERROR = 0.8  # rad: a bearing error this large near the ball too
WALL_GUARD = 0.20  # m: a wall this near ahead turns the robot away


def fuzzy_rl_only_genome(model=genomes.DEFAULT_MODEL):
    """Return the genome of the Fuzzy-RL pursuit system alone with the speed rule."""
    document = genomes.empty_genome(model=model)
    document['nodes'] = [
        {'id': 0, 'type': 'start', 'next': 1},
        {'id': 1, 'type': 'speed', 'time': 1, 'next': 2},
        {'id': 2, 'type': 'fuzzy_rl', 'time': 1, 'next': 1},
    ]
    document['provenance'] = {'description': 'arm (c): the Fuzzy-RL pursuit system alone, '
                              'with the speed rule and no wall avoidance'}
    return genomes.validate(document)


class RuleController:
    """The hand-written baseline (arm d); it has the interface the episode runner uses."""

    learn_online = False

    def __init__(self, speed_levels=genomes.PAPER_SPEED_LEVELS, orbit_radius=0.085,
                 brake=0.40, gain=12.0, clearance=0.21, max_angular_speed=20.0):
        """Keep the rule constants (SI units; gain in 1/s)."""
        self.levels = tuple(speed_levels)
        self.radius = orbit_radius
        self.brake = brake
        self.gain = gain
        self.clearance = clearance
        self.limit = max_angular_speed

    def reset(self, seed):
        """Start an episode (the rules draw nothing)."""
        self.side = 0  # +1: the ball kept on the left (counter-clockwise orbit), -1: right
        self.since_flip = FLIP_PAUSE
        self.stopping = 0

    def finish(self, observation):
        """End an episode (the rules learn nothing)."""

    def step(self, observation):
        """Return (linear m/s, angular rad/s) for an Observation."""
        o = observation
        bearing, distance = o.angle_to_ball, o.distance_to_ball
        if self.side == 0 and distance < 0.3:
            self.side = 1 if bearing >= 0 else -1
        side = self.side or (1 if bearing >= 0 else -1)
        self.since_flip += 1
        if distance < ORBIT_ZONE and self.since_flip > FLIP_PAUSE and \
                self._orbit_blocked(o, side):
            self.side = side = -side
            self.since_flip = 0
            self.stopping = STOP_STEPS
        if self.stopping:
            # Stop before turning on the spot: a spin at speed slides off the circle.
            self.stopping -= 1
            return 0.0, 0.0
        wanted = math.pi / 2 - math.atan(APPROACH_SHARPNESS * max(distance - self.radius, 0.0))
        if distance < self.brake:
            speed = self.levels[0]
        elif distance < 0.5:
            speed = self.levels[2]
        else:
            speed = self.levels[3]
        # In the orbit's frame (ball wanted on the left) the bearing is wrapped so that a
        # change of side turns the ball behind the robot, never across its nose.
        local = side * bearing
        if local <= -math.pi / 6:
            local += 2 * math.pi
        error = local - wanted
        turn = side * (speed * math.sin(local) / max(distance, 0.03) + self.gain * error)
        if abs(bearing) > SPIN_BEARING or (distance < ORBIT_ZONE and abs(error) > SPIN_ERROR):
            speed = 0.0  # turn on the spot: the distance to the ball stays as it is
        if o.distance_to_wall < WALL_GUARD and abs(o.angle_from_wall) < math.pi / 2:
            away = o.angle_from_wall if o.angle_from_wall else 1.0
            turn, speed = math.copysign(self.limit, away), self.levels[0]
        return speed, max(-self.limit, min(self.limit, turn))

    def _orbit_blocked(self, o, side):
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
