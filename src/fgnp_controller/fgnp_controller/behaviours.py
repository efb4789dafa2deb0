"""
The learned behaviours: what each Fuzzy-RL node sees, does and is rewarded for.

A `Behaviour` is everything of a Fuzzy-RL node but the learner (`fql.FuzzyQModel`, the same
for all): the features it reads from an `Observation`, its default fuzzy partition, its action
set, how an action becomes a command, its reward, and the episodes it is trained on (start
poses, field, settings). `train_behaviour` trains any of them; a processing node type
(`nodes.learned`) runs any of them, greedy and frozen in evolution, epsilon-greedy and
learning online from the same reward in test mode.

Every reward is a function of two observations (before and after a decision) and the
command, so the node can learn online from exactly what it was trained on. Touching the ball
and touching a wall are read from the observations with the robot's and ball's geometry.

==============  =====================  ===================  ==============================
behaviour       features               outputs              reward (per decision)
==============  =====================  ===================  ==============================
pursuit         angle_to_ball          steering (rad)       cos(angle_to_ball)
approach_ball   |angle|, distance      speed, turn rate     Algorithm 1's speed match and
                (ball)                 (mirrored by side)   moving-away terms, -wall band;
                                                            ends +2 within 12 cm at S1, -3
                                                            on touching the ball or a wall
hold_ball       |angle|, distance      speed, turn rate     +0.4 within 10 cm at S1, -1 if
                (ball)                 (mirrored by side)   the distance grew, -1 nearer
                                                            than 7 cm, -3.3 in the wall
                                                            band; ends -3 on touching the
                                                            ball or a wall, or beyond 60 cm
escape_wall     |angle_from_wall|,     speed, turn rate     -0.2 a decision, -1 more in the
                distance_to_wall       (mirrored by side)   15 cm band; ends facing away 20
                                                            cm or more out, -20 on contact
shadow_ball     hold_ball's two,       speed, turn rate     Algorithm 1's terms over 15
                distance_to_wall,      (mirrored by side)   (Fa1 to Fa4), -1 nearer than
                angle_from_wall                             7 cm, -20 at a wall (it goes
                (mirrored by side)                          on); ends -3 on touching or
                                                            losing the ball
approach_field  approach_ball's two,   speed (-S1, 0,       approach_ball's, -20 a decision
                shadow_ball's two of   S1..S4), turn rate   at a wall (it goes on)
                the wall               (mirrored by side)
stand_off       shadow_ball's four     speed, turn rate,    Algorithm 1's terms over 15,
                                       both the strongest   -1 beyond 20 cm of the ball, -1
                                       rule's (mirrored by  nearer than 7 cm, -20 at a
                                       side): hold_ball's,  wall, -3 touching the ball (it
                                       a stop, slow turns,  goes on); ends -4 on losing it
                                       backing off          (-3, and -1 as beyond 20 cm)
==============  =====================  ===================  ==============================

hold_ball, approach_ball and escape_wall are trained on an open field or from poses near one
wall; shadow_ball and approach_field on the real field, starting from hold_ball's and
approach_ball's models (`Training.warm_start`); stand_off only where the ball lies by a wall
(within `BY_WALL`: where hold_ball's 8 cm circle crosses the 15 cm band), starting from
shadow_ball's.
After training, each rule of the five but the pursuit keeps its `KEPT_CANDIDATES` best
actions, the ones exploring in test mode may try (`Training.candidates`).

"Mirrored by side": the features use the magnitude of the angle and the turn is signed by its
side, so the ball (or wall) on the left and on the right are one case learnt once. ROS-free;
SI units (m, rad, m/s, rad/s).
"""

from dataclasses import dataclass
import itertools
import math

from fgnp_sim.observation import observe, WALL_DIRECTIONS
from fgnp_sim.parameters import WorldConfig
from fgnp_sim.world import Pose
import numpy as np

from .fql import FuzzyOutput, STEERING
from .genome import PAPER_SPEED_LEVELS, PAPER_SPEED_THRESHOLDS
from .nodes import CommandChange

S1 = PAPER_SPEED_LEVELS[0]  # m/s
GEOMETRY = WorldConfig()  # the robot's and ball's sizes the rewards judge contact with
HALF_ROBOT = 0.5 * GEOMETRY.robot_size  # m
BALL_RADIUS = 0.5 * GEOMETRY.ball_diameter  # m
# The open field of the ball behaviours: walls far from where they are learnt, which are
# the business of escape_wall and of the GNP.
OPEN_FIELD = WorldConfig(field_length=3.0, field_width=3.0, start_wall_clearance=1.0)

CONTACT_GAP = 0.001  # m: a gap this small between two bodies is a touch
BALL_MOVED = 0.001  # m: a ball moved this far since the last decision was touched
GREW = 1e-4  # m: Algorithm 1's moving-away tolerance (0.01 cm): the distance grew
WALL_BAND = 0.15  # m: Dw2, the band whose steps Algorithm 1 punishes
ARRIVED = 0.12  # m: approach_ball hands over within this of the ball
NEAR = PAPER_SPEED_THRESHOLDS[0]  # m: Db1, within this hold_ball is paid
TOO_NEAR = 0.07  # m: nearer, a corner of the robot is about to sweep the ball
LOST = 0.60  # m: hold_ball has lost the ball beyond this
KEEP_WITHIN = PAPER_SPEED_THRESHOLDS[1]  # m: Db2; stand_off keeps beside the ball within this
# m: a ball this near a wall or nearer is stand_off's: hold_ball's 8 cm circle round it
# crosses the 15 cm band (its centre within 15 + 8 cm of the wall), with 2 cm to spare.
BY_WALL = 0.25
OUT_OF_BAND = 0.20  # m: Dw1; escape_wall has done its job facing away this far from the wall
FACING_AWAY = math.radians(100)  # rad: |angle_from_wall| beyond this faces away
RUN_IN_UNTIL = 0.19  # m: escape_wall's run-in episodes start this near the wall
RUN_IN_STEPS = 120  # control steps: the longest run-in


def side(angle):
    """Return +1 for an angle (rad) on the left (ccw, >= 0), -1 on the right."""
    return 1.0 if angle >= 0.0 else -1.0


def speed_level(distance):
    """Return the level (m/s) the paper's speed rule asks for at `distance` (m) from the ball."""
    for level, threshold in zip(PAPER_SPEED_LEVELS, PAPER_SPEED_THRESHOLDS):
        if distance < threshold:
            return level
    return PAPER_SPEED_LEVELS[-1]


def ball_position(o):
    """Return the ball's (x, y) (m) in the field frame, from an observation."""
    north, east, south, west = o.wall_distances
    robot_x, robot_y = 0.5 * (west - east), 0.5 * (south - north)
    angle = o.heading + o.angle_to_ball
    return (robot_x + o.distance_to_ball * math.cos(angle),
            robot_y + o.distance_to_ball * math.sin(angle))


def ball_wall_distance(o):
    """Return the distance (m) from the ball's centre to the wall nearest it."""
    north, east, south, west = o.wall_distances
    half_length, half_width = 0.5 * (east + west), 0.5 * (north + south)
    x, y = ball_position(o)
    return min(half_width - y, half_length - x, y + half_width, x + half_length)


def ball_gap(o):
    """Return the gap (m) between the robot's square and the ball, from an observation."""
    x = abs(o.distance_to_ball * math.cos(o.angle_to_ball))
    y = abs(o.distance_to_ball * math.sin(o.angle_to_ball))
    return math.hypot(max(x - HALF_ROBOT, 0.0), max(y - HALF_ROBOT, 0.0)) - BALL_RADIUS


def wall_gap(o):
    """Return the gap (m) between the robot's square and its nearest wall."""
    a = o.angle_from_wall
    return o.distance_to_wall - HALF_ROBOT * (abs(math.cos(a)) + abs(math.sin(a)))


def touched_ball(before, after):
    """Tell whether the robot touched the ball between two observations."""
    if ball_gap(after) < CONTACT_GAP:
        return True
    (x0, y0), (x1, y1) = ball_position(before), ball_position(after)
    return math.hypot(x1 - x0, y1 - y0) > BALL_MOVED


# -- features and commands -------------------------------------------------------------------

def pursuit_features(o):
    """Return the pursuit node's input: the angle to the ball (rad)."""
    return (o.angle_to_ball,)


def ball_features(o):
    """Return the ball behaviours' inputs: |angle to the ball| (rad), distance to it (m)."""
    return (abs(o.angle_to_ball), o.distance_to_ball)


def shadow_features(o):
    """
    Return shadow_ball's and approach_field's inputs: the ball's two, the nearest wall's two.

    The ball's: |angle to it| (rad) and distance (m); the wall's: its distance (m) and angle.

    The wall's angle is `angle_from_wall` mirrored by the ball's side (rad, positive: the
    robot heads to the wall's left with the ball on its left, or the mirror image), so that
    an orbit towards a wall and one away from it are told apart, learnt once for both sides.
    """
    return (abs(o.angle_to_ball), o.distance_to_ball, o.distance_to_wall,
            side(o.angle_to_ball) * o.angle_from_wall)


def wall_features(o):
    """Return escape_wall's inputs: |angle from the nearest wall| (rad), distance to it (m)."""
    return (abs(o.angle_from_wall), o.distance_to_wall)


def steering_command(o, outputs, gain):
    """Return the pursuit's command: its steering angle (rad); the speed is left as it is."""
    return CommandChange(steering=outputs[0])


def ball_side_command(o, outputs, gain):
    """Speed (m/s) and turn rate (rad/s, to the ball's side) as a CommandChange."""
    return CommandChange(speed=outputs[0], steering=side(o.angle_to_ball) * outputs[1] / gain)


def wall_side_command(o, outputs, gain):
    """Speed (m/s) and turn rate (rad/s, away from the wall) as a CommandChange."""
    return CommandChange(speed=outputs[0],
                         steering=side(o.angle_from_wall) * outputs[1] / gain)


# -- rewards: (reward, the decision ended the episode) ------------------------------------------

def pursuit_reward(before, after, change):
    """cos(angle_to_ball) after the decision: +1 facing the ball, -1 facing away."""
    return math.cos(after.angle_to_ball), False


def _algorithm_1_terms(before, after, paid_speed):
    # Algorithm 1's speed match (+6), moving away (-15) and wall band (-50), over 15.
    grew = after.distance_to_ball - before.distance_to_ball > GREW
    return (6.0 * paid_speed - 15.0 * grew - 50.0 * (after.distance_to_wall < WALL_BAND)) / 15.0


def never_done(o):
    """Tell that a pursuit episode never reaches a goal state (it has none)."""
    return False


def anywhere(o):
    """Tell that a behaviour's reward depends only on what its features see, here too."""
    return True


def away_from_walls(o):
    """
    Tell that the robot is out of the wall band, where a ball behaviour's reward is its own.

    In the band approach_ball and hold_ball are punished for a wall their features (the
    ball's angle and distance) do not see: learnt there, the penalty lands on ball states
    that are as good anywhere else.
    """
    return o.distance_to_wall >= WALL_BAND


def arrived(o):
    """approach_ball's goal: within ARRIVED of the ball (hold_ball's business from here)."""
    return o.distance_to_ball < ARRIVED


def lost(o):
    """hold_ball's end: the ball is beyond LOST (approach_ball's business from here)."""
    return o.distance_to_ball > LOST


def off_the_wall(o):
    """stand_off's end: the ball is lost, or no longer within BY_WALL of a wall."""
    return lost(o) or ball_wall_distance(o) > BY_WALL


def escaped(o):
    """escape_wall's goal: facing away from the wall, OUT_OF_BAND or more from it."""
    return abs(o.angle_from_wall) > FACING_AWAY and o.distance_to_wall >= OUT_OF_BAND


def approach_reward(before, after, change):
    """Approach fast, brake: arriving within ARRIVED at S1 pays 2, a touch costs 3."""
    if touched_ball(before, after) or wall_gap(after) < CONTACT_GAP:
        return -3.0, True
    reward = _algorithm_1_terms(before, after,
                                change.speed == speed_level(after.distance_to_ball))
    if arrived(after):
        return reward + (2.0 if change.speed == S1 else 0.0), True
    return reward, False


def hold_reward(before, after, change):
    """Stay within NEAR at S1 and never let the distance grow; never touch the ball."""
    if touched_ball(before, after) or wall_gap(after) < CONTACT_GAP or lost(after):
        return -3.0, True
    reward = _algorithm_1_terms(before, after,
                                after.distance_to_ball < NEAR and change.speed == S1)
    return reward - (after.distance_to_ball < TOO_NEAR), False


def field_approach_reward(before, after, change):
    """approach_ball's reward on the real field: a decision at a wall costs 20 (it goes on)."""
    # A touch of the ball ends the episode (-3) as in approach_ball; a wall does not: the
    # node must learn to back off a wall it faces (a square robot flush with a wall cannot
    # turn on the spot), and 20 is more than the band costs on any way out, so a crash never
    # looks cheaper than the band.
    if touched_ball(before, after):
        return -3.0, True
    if wall_gap(after) < CONTACT_GAP:
        return -20.0, False
    reward = _algorithm_1_terms(before, after,
                                change.speed == speed_level(after.distance_to_ball))
    if arrived(after):
        return reward + (2.0 if change.speed == S1 else 0.0), True
    return reward, False


def stand_off_reward(before, after, change):
    """shadow_ball's reward, less 1 a decision beyond 20 cm of the ball."""
    # Where the ball lies by a wall, Algorithm 1 pays most for standing 15 to 20 cm out
    # facing away (Fa1, 20 a step; the band costs 50): the wall bonus shadow_ball learnt to
    # take anywhere, far from the ball too. Here it is the job, but only beside the ball.
    reward, ended = shadow_reward(before, after, change)
    return reward - (after.distance_to_ball > KEEP_WITHIN), ended


def shadow_reward(before, after, change):
    """Algorithm 1's terms near the ball, walls included; a wall costs 20 a decision, a touch 3."""
    # Fa1 (+20 within Dw1 facing away), Fa2 (+6 at S1 within Db1), Fa3 (-50 within Dw2),
    # Fa4 (-15 moving away), over 15, as the fitness pays them step by step; losing the ball
    # ends the episode (-3). A decision at a wall costs 20: more than the band costs on any
    # way out, so a crash never looks cheaper. A touch costs 3 and the episode goes on, as
    # it does at a wall: a GNP looping on shadow_ball must get off a ball it pushes (ended
    # there, training never learnt to, and a run pushed the ball into a corner).
    if lost(after):
        return -3.0, True
    if wall_gap(after) < CONTACT_GAP:
        return -20.0, False
    if ball_gap(after) < CONTACT_GAP:
        return -3.0, False
    facing_away = abs(after.angle_from_wall) > math.pi / 2
    bonus = 20.0 * (after.distance_to_wall < OUT_OF_BAND and facing_away) / 15.0
    reward = _algorithm_1_terms(before, after,
                                after.distance_to_ball < NEAR and change.speed == S1)
    return reward + bonus - (after.distance_to_ball < TOO_NEAR), False


def escape_reward(before, after, change):
    """Leave the wall band facing away, soon: every decision costs, a contact 20."""
    # Costs only, no prize for escaping: used on and on, a prize could be won again and
    # again by turning back and forth at the goal. 20: more than any way out of the band
    # costs, so a crash never looks cheaper.
    if wall_gap(after) < CONTACT_GAP:
        return -20.0, True
    return -0.2 - (after.distance_to_wall < WALL_BAND), escaped(after)


# -- training episodes: (world, seed) -> the step-0 state -----------------------------------

def random_start(world, seed):
    """Robot and ball placed by the world's own rule (start clearance and separation)."""
    return world.reset(seed=seed)


def approach_start(world, seed):
    """Half the episodes start anywhere, half 0.13 to 0.4 m from the ball (the braking)."""
    rng = np.random.default_rng(seed)
    if rng.random() < 0.5:
        return world.reset(seed=seed)
    ball_x, ball_y = rng.uniform(-0.5, 0.5, 2)
    distance, around = rng.uniform(0.13, 0.4), rng.uniform(-math.pi, math.pi)
    robot = Pose(ball_x + distance * math.cos(around), ball_y + distance * math.sin(around),
                 rng.uniform(-math.pi, math.pi))
    return world.reset(seed=seed, robot=robot, ball=Pose(ball_x, ball_y))


def hold_start(world, seed):
    """
    Place the robot near a still ball, any bearing and heading.

    Half the episodes beside it (7.8 to 13 cm), half from 13 to 50 cm (it closes in at S1
    before it circles).
    """
    rng = np.random.default_rng(seed)
    ball_x, ball_y = rng.uniform(-0.5, 0.5, 2)
    distance = rng.uniform(0.078, 0.13) if rng.random() < 0.5 else rng.uniform(0.13, 0.5)
    around = rng.uniform(-math.pi, math.pi)
    robot = Pose(ball_x + distance * math.cos(around), ball_y + distance * math.sin(around),
                 rng.uniform(-math.pi, math.pi))
    return world.reset(seed=seed, robot=robot, ball=Pose(ball_x, ball_y))


SHADOW_BALL_CLEARANCE = 0.06  # m: shadow_ball's balls start this far from every wall or more
SHADOW_ROBOT_CLEARANCE = 0.07  # m: ... and its robot (a corner just off the wall)
# shadow_ball's kinds of start and their shares of its training episodes.
SHADOW_STARTS = {'pressed': 0.3, 'touching': 0.2, 'beside': 0.5}


def shadow_start(world, seed):
    """
    Place a still ball anywhere on the real field, the robot beside it or pressed to a wall.

    The ball at least 6 cm from every wall, apart from the starts against the ball. Half the
    episodes start beside the ball (`SHADOW_STARTS`), 3 in 10 pressed against a wall, 2 in
    10 against the ball.
    """
    rng = np.random.default_rng(seed)
    draw = rng.random()
    for bound, kind in zip(itertools.accumulate(SHADOW_STARTS.values()), SHADOW_STARTS):
        if draw < bound:
            break
    return _SHADOW_PLACES[kind](world, rng, seed)


def shadow_start_of(kind):
    """Return a start function (World, seed) -> State of one of `SHADOW_STARTS`' kinds."""
    if kind not in SHADOW_STARTS:
        raise ValueError(f'no shadow_ball start of kind {kind!r}: one of {sorted(SHADOW_STARTS)}')
    place = _SHADOW_PLACES[kind]
    return lambda world, seed: place(world, np.random.default_rng(seed), seed)


def _beside_start(world, rng, seed):
    # The ball at least 6 cm from every wall (two starts in five within 25 cm of one), the
    # robot 7.8 to 50 cm from it at any bearing and heading, its centre 7 cm or more from
    # the walls (drawn again until it is).
    hl, hw = world.half_length, world.half_width
    while True:
        ball_x = rng.uniform(SHADOW_BALL_CLEARANCE - hl, hl - SHADOW_BALL_CLEARANCE)
        ball_y = rng.uniform(SHADOW_BALL_CLEARANCE - hw, hw - SHADOW_BALL_CLEARANCE)
        distance = rng.uniform(0.078, 0.13) if rng.random() < 0.5 else rng.uniform(0.13, 0.5)
        around = rng.uniform(-math.pi, math.pi)
        x, y = ball_x + distance * math.cos(around), ball_y + distance * math.sin(around)
        if abs(x) <= hl - SHADOW_ROBOT_CLEARANCE and abs(y) <= hw - SHADOW_ROBOT_CLEARANCE:
            return world.reset(seed=seed, robot=Pose(x, y, rng.uniform(-math.pi, math.pi)),
                               ball=Pose(ball_x, ball_y))


def _pressed_start(world, rng, seed):
    # The robot against a wall, anywhere along it, the ball near it: where a GNP that loops
    # on shadow_ball ended up stuck (a ball pushed off or beside it, the robot facing the
    # wall), and where shadow_ball's other starts never put it.
    hl, hw = world.half_length, world.half_width
    wall = int(rng.integers(4))
    heading = rng.uniform(-math.pi, math.pi)
    reach = HALF_ROBOT * (abs(math.cos(heading)) + abs(math.sin(heading)))
    off = reach + rng.uniform(0.002, 0.02)
    along = rng.uniform(-1.0, 1.0)
    x, y = ((along * (hl - off), hw - off), (hl - off, along * (hw - off)),
            (along * (hl - off), off - hw), (off - hl, along * (hw - off)))[wall]
    while True:
        distance, around = rng.uniform(0.078, 0.5), rng.uniform(-math.pi, math.pi)
        ball_x, ball_y = x + distance * math.cos(around), y + distance * math.sin(around)
        if (abs(ball_x) <= hl - SHADOW_BALL_CLEARANCE
                and abs(ball_y) <= hw - SHADOW_BALL_CLEARANCE):
            return world.reset(seed=seed, robot=Pose(x, y, heading),
                               ball=Pose(ball_x, ball_y))


def _touching_start(world, rng, seed):
    # The robot's front against the ball, anywhere, the ball up against a wall or not: the
    # push a GNP looping on shadow_ball must leave off.
    hl, hw = world.half_length, world.half_width
    while True:
        ball_x = rng.uniform(BALL_RADIUS + 0.002 - hl, hl - BALL_RADIUS - 0.002)
        ball_y = rng.uniform(BALL_RADIUS + 0.002 - hw, hw - BALL_RADIUS - 0.002)
        around, facing = rng.uniform(-math.pi, math.pi), rng.uniform(-0.5, 0.5)
        # The ball `facing` (rad) off the robot's axis, its front face 1 to 5 mm from it.
        distance = (HALF_ROBOT + BALL_RADIUS + rng.uniform(0.001, 0.005)) / math.cos(facing)
        x, y = ball_x + distance * math.cos(around), ball_y + distance * math.sin(around)
        heading = around + math.pi + facing
        reach = HALF_ROBOT * (abs(math.cos(heading)) + abs(math.sin(heading))) + 0.002
        if abs(x) <= hl - reach and abs(y) <= hw - reach:
            return world.reset(seed=seed, robot=Pose(x, y, heading),
                               ball=Pose(ball_x, ball_y))


_SHADOW_PLACES = {'pressed': _pressed_start, 'touching': _touching_start,
                  'beside': _beside_start}


# approach_field's kinds of start and their shares of its training episodes.
FIELD_APPROACH_STARTS = {'anywhere': 0.4, 'ball_by_wall': 0.3, 'facing_wall': 0.3}


def field_approach_start(world, seed):
    """
    Place robot and ball on the real field: 4 in 10 anywhere, 3 by a wall each way.

    'anywhere' by the world's own rule; 'ball_by_wall': the ball within 25 cm of a wall, the
    robot 13 to 60 cm from it; 'facing_wall': the robot 2 mm to 10 cm off a wall, facing it
    within 70 degrees, the ball 13 to 80 cm away (`FIELD_APPROACH_STARTS`).
    """
    rng = np.random.default_rng(seed)
    draw = rng.random()
    for bound, kind in zip(itertools.accumulate(FIELD_APPROACH_STARTS.values()),
                           FIELD_APPROACH_STARTS):
        if draw < bound:
            break
    return _FIELD_APPROACH_PLACES[kind](world, rng, seed)


def field_approach_start_of(kind):
    """Return a start function (World, seed) -> State of one of approach_field's kinds."""
    if kind not in FIELD_APPROACH_STARTS:
        raise ValueError(f'no approach_field start of kind {kind!r}: one of '
                         f'{sorted(FIELD_APPROACH_STARTS)}')
    place = _FIELD_APPROACH_PLACES[kind]
    return lambda world, seed: place(world, np.random.default_rng(seed), seed)


def _inside(world, x, y, reach):
    # Whether a body reaching `reach` (m) from (x, y) is inside the field.
    return abs(x) <= world.half_length - reach and abs(y) <= world.half_width - reach


def _robot_near(world, rng, seed, ball_x, ball_y, nearest, farthest):
    # The robot `nearest` to `farthest` (m) from a placed ball, any bearing and heading,
    # inside the field with 2 mm to spare (drawn again until it is).
    while True:
        distance, around = rng.uniform(nearest, farthest), rng.uniform(-math.pi, math.pi)
        heading = rng.uniform(-math.pi, math.pi)
        x, y = ball_x + distance * math.cos(around), ball_y + distance * math.sin(around)
        reach = HALF_ROBOT * (abs(math.cos(heading)) + abs(math.sin(heading))) + 0.002
        if _inside(world, x, y, reach):
            return world.reset(seed=seed, robot=Pose(x, y, heading), ball=Pose(ball_x, ball_y))


def _off_wall(world, wall, along, off):
    # The point `off` (m) from wall N, E, S or W, `along` (-1 to 1) of the way along it.
    hl, hw = world.half_length - off, world.half_width - off
    return ((along * hl, hw), (hl, along * hw), (along * hl, -hw), (-hl, along * hw))[wall]


def _ball_by_wall_start(world, rng, seed):
    wall = int(rng.integers(4))
    along = rng.uniform(-1.0, 1.0)
    ball_x, ball_y = _off_wall(world, wall, along, rng.uniform(BALL_RADIUS + 0.002, 0.25))
    return _robot_near(world, rng, seed, ball_x, ball_y, 0.13, 0.6)


def _facing_wall_start(world, rng, seed):
    wall = int(rng.integers(4))
    heading = WALL_DIRECTIONS[wall] + rng.uniform(-1.2, 1.2)
    reach = HALF_ROBOT * (abs(math.cos(heading)) + abs(math.sin(heading)))
    off = reach + rng.uniform(0.002, 0.10)
    x, y = _off_wall(world, wall, rng.uniform(-1.0, 1.0), off)
    while True:
        distance, around = rng.uniform(0.13, 0.8), rng.uniform(-math.pi, math.pi)
        ball_x, ball_y = x + distance * math.cos(around), y + distance * math.sin(around)
        if _inside(world, ball_x, ball_y, BALL_RADIUS + 0.002):
            return world.reset(seed=seed, robot=Pose(x, y, heading), ball=Pose(ball_x, ball_y))


_FIELD_APPROACH_PLACES = {'anywhere': lambda world, rng, seed: world.reset(seed=seed),
                          'ball_by_wall': _ball_by_wall_start,
                          'facing_wall': _facing_wall_start}


def stand_off_start(world, seed):
    """
    Place the ball within BY_WALL of a wall, anywhere along it, the robot 7.8 to 50 cm away.

    The ball 2 mm off the wall or more (corners too); the robot at any bearing and heading,
    inside the field with 2 mm to spare (in the band or out of it).
    """
    rng = np.random.default_rng(seed)
    wall = int(rng.integers(4))
    ball_x, ball_y = _off_wall(world, wall, rng.uniform(-1.0, 1.0),
                               rng.uniform(BALL_RADIUS + 0.002, BY_WALL))
    return _robot_near(world, rng, seed, ball_x, ball_y, 0.078, 0.5)


def _beside_wall(world, rng, wall, distance):
    # A point `distance` (m) from wall N, E, S or W of the field, within 0.4 m of its middle.
    along = rng.uniform(-0.4, 0.4)
    hl, hw = world.half_length, world.half_width
    return ((along, hw - distance), (hl - distance, along), (along, distance - hw),
            (distance - hl, along))[wall]


def escape_start(world, seed):
    """
    Place the robot near a wall of the real field, the ball far off; half the episodes each way.

    At rest 6 to 30 cm from the wall, any heading; or run in: from 25 to 45 cm, heading
    within 70 deg of the wall, driven straight at S1..S4 until 19 cm from it (a robot the
    GNP hands over at speed).
    """
    rng = np.random.default_rng(seed)
    wall = int(rng.integers(4))
    if rng.random() < 0.5:
        x, y = _beside_wall(world, rng, wall, rng.uniform(0.06, 0.30))
        return world.reset(seed=seed, robot=Pose(x, y, rng.uniform(-math.pi, math.pi)),
                           ball=Pose(0.0, 0.0))
    x, y = _beside_wall(world, rng, wall, rng.uniform(0.25, 0.45))
    heading = WALL_DIRECTIONS[wall] + rng.uniform(-1.2, 1.2)
    state = world.reset(seed=seed, robot=Pose(x, y, heading), ball=Pose(0.0, 0.0))
    speed = PAPER_SPEED_LEVELS[int(rng.integers(len(PAPER_SPEED_LEVELS)))]
    for _ in range(RUN_IN_STEPS):
        if observation_of(world, state).distance_to_wall < RUN_IN_UNTIL:
            break
        state, _ = world.step(speed, 0.0)
    return state


@dataclass(frozen=True)
class Training:
    """How a behaviour is trained (`train_behaviour`); speeds in m/s, times in steps."""

    episodes: int
    steps: int  # control steps per episode
    hold: int  # control steps each decision holds
    epsilon_start: float
    epsilon_end: float
    learning_rate: float  # falls linearly to a tenth of it over the episodes
    discount: float
    online_learning_rate: float  # the model's rate when it learns online in test mode
    speeds: tuple = ()  # a steering-only behaviour drives at these, cycled over episodes
    # The shipped model training starts from: its inputs are this behaviour's first ones and
    # its actions its first ones; its q-values hold for every set of the inputs it lacks, and
    # an action it lacks starts at its rule's least value (the greedy policy is kept).
    warm_start: str = ''
    # After training, each rule keeps only its `candidates` best actions (0: every action):
    # exploring in test mode then tries what training found plausible in that state, not
    # every action anywhere (`FuzzyQModel.keep_best`); the greedy policy is the same.
    candidates: int = 0
    # Whether a wall contact ends a training episode. A behaviour that goes on learns what
    # to do against a wall (a node a GNP loops on can end up there and must get out).
    ends_at_contact: bool = True


@dataclass(frozen=True)
class Behaviour:
    """A learned behaviour; see the module docstring."""

    name: str  # the node type; its shipped model is `<name>_default`
    summary: str
    inputs: tuple  # (feature name, centers) of the default partition
    outputs: tuple  # FuzzyOutput
    actions: tuple  # one tuple of output values each
    features: object  # Observation -> input values
    command: object  # (Observation, outputs, steering gain 1/s) -> CommandChange
    reward: object  # (Observation before, after, CommandChange) -> (reward, ended)
    # Observation -> whether it is past the behaviour's episode (its goal reached, or the
    # ball lost): an episode is never started there, nor is anything learnt online from it.
    done: object
    start: object  # (World, seed) -> the step-0 State
    world: WorldConfig
    training: Training
    # Observation -> whether the reward there depends only on what the features see; with
    # the genome's `online_learning: where_seen` the node learns online only there.
    sees: object = anywhere

    @property
    def default_model(self):
        """Return the name of the shipped model."""
        return f'{self.name}_default'


def _deg(*values):
    return tuple(math.radians(v) for v in values)


# The actions a learned ball or wall behaviour's rule keeps after training (measured: with
# all 18 of hold_ball's, exploring at epsilon 0.05 let the distance grow on 14 % of its
# steps, greedy on 0.4 %; see docs/controller.md).
KEPT_CANDIDATES = 3
SPEED = FuzzyOutput('speed', 'strongest')  # m/s: one of the levels, never between them
TURN_RATE = FuzzyOutput('turn_rate', 'mean')  # rad/s
_SPINS = ((0.0, 8.0), (0.0, 20.0))  # turns on the spot, rad/s
# The nearest wall's angle mirrored by the ball's side (`shadow_features`), 5 sets (rad).
SIDE_ANGLE_FROM_WALL = ('side_angle_from_wall', _deg(-180, -90, 0, 90, 180))

PURSUIT = Behaviour(
    name='pursuit', summary="the paper's ball pursuit: steer to face the ball",
    inputs=(('angle_to_ball', tuple(np.linspace(-math.pi, math.pi, 9).tolist())),),
    outputs=(STEERING,),
    actions=tuple((a,) for a in _deg(-90, -60, -30, -15, 0, 15, 30, 60, 90)),
    features=pursuit_features, command=steering_command, reward=pursuit_reward,
    done=never_done,
    start=random_start, world=OPEN_FIELD,
    training=Training(episodes=1000, steps=300, hold=6, epsilon_start=0.5, epsilon_end=0.02,
                      learning_rate=0.1, discount=0.0, online_learning_rate=0.1,
                      speeds=PAPER_SPEED_LEVELS))

APPROACH_BALL = Behaviour(
    name='approach_ball', summary='approach the ball fast and brake to S1 beside it',
    inputs=(('abs_angle_to_ball', _deg(0, 20, 45, 90, 135, 180)),
            ('distance_to_ball', (0.08, 0.12, 0.2, 0.3, 0.5, 0.8, 1.5))),
    outputs=(SPEED, TURN_RATE),
    actions=tuple((s, t) for s in PAPER_SPEED_LEVELS for t in (0.0, 2.0, 4.0, 8.0, 14.0, 20.0))
    + _SPINS,
    features=ball_features, command=ball_side_command, reward=approach_reward,
    done=arrived, sees=away_from_walls,
    start=approach_start, world=OPEN_FIELD,
    training=Training(episodes=8000, steps=300, hold=3, epsilon_start=0.3, epsilon_end=0.01,
                      learning_rate=0.1, discount=0.9, online_learning_rate=0.01,
                      candidates=KEPT_CANDIDATES))

HOLD_BALL = Behaviour(
    name='hold_ball', summary='circle the ball at about 8 cm without touching it',
    inputs=(('abs_angle_to_ball', _deg(0, 45, 70, 80, 90, 100, 110, 135, 180)),
            ('distance_to_ball', (0.065, 0.072, 0.08, 0.09, 0.10, 0.12, 0.15, 0.25, 0.5))),
    outputs=(SPEED, TURN_RATE),
    actions=tuple((S1, t) for t in (-8.0, -4.0, -2.0, 0.0, 2.0, 3.5, 4.5, 5.0, 5.5, 6.0, 6.5,
                                    7.0, 8.0, 10.0, 12.0, 16.0)) + ((0.0, 20.0), (0.0, -20.0)),
    features=ball_features, command=ball_side_command, reward=hold_reward,
    done=lost, sees=away_from_walls,
    start=hold_start, world=OPEN_FIELD,
    training=Training(episodes=20000, steps=300, hold=2, epsilon_start=0.3, epsilon_end=0.01,
                      learning_rate=0.1, discount=0.9, online_learning_rate=0.01,
                      candidates=KEPT_CANDIDATES))

ESCAPE_WALL = Behaviour(
    name='escape_wall', summary='turn away from a near wall, on the spot where it must',
    inputs=(('abs_angle_from_wall', _deg(0, 30, 60, 90, 120, 180)),
            ('distance_to_wall', (0.04, 0.08, 0.12, 0.16, 0.2, 0.3))),
    outputs=(SPEED, TURN_RATE),
    actions=((0.0, 5.0), (0.0, 10.0), (0.0, 20.0), (S1, 0.0)),
    features=wall_features, command=wall_side_command, reward=escape_reward,
    done=escaped,
    start=escape_start, world=WorldConfig(),
    training=Training(episodes=10000, steps=200, hold=2, epsilon_start=0.3, epsilon_end=0.01,
                      learning_rate=0.1, discount=0.9, online_learning_rate=0.01,
                      candidates=KEPT_CANDIDATES))

SHADOW_BALL = Behaviour(
    name='shadow_ball',
    summary='keep beside the ball anywhere on the field: circle it, turn back or wait by a wall',
    inputs=HOLD_BALL.inputs + (('distance_to_wall', (0.05, 0.10, 0.15, 0.20, 0.30)),
                               SIDE_ANGLE_FROM_WALL),
    outputs=(SPEED, TURN_RATE),
    actions=HOLD_BALL.actions,
    features=shadow_features, command=ball_side_command, reward=shadow_reward,
    done=lost,
    start=shadow_start, world=WorldConfig(),
    training=Training(episodes=20000, steps=300, hold=2, epsilon_start=0.05, epsilon_end=0.005,
                      learning_rate=0.1, discount=0.9, online_learning_rate=0.01,
                      warm_start='hold_ball_default', candidates=KEPT_CANDIDATES,
                      ends_at_contact=False))

_REVERSE = tuple((-S1, t) for t in (0.0, 8.0, -8.0))  # backing off, straight or turning

APPROACH_FIELD = Behaviour(
    name='approach_field',
    summary='approach the ball anywhere on the field: brake beside it, back off a wall it faces',
    inputs=APPROACH_BALL.inputs + (('distance_to_wall', (0.05, 0.10, 0.15, 0.25)),
                                   SIDE_ANGLE_FROM_WALL),
    outputs=(SPEED, TURN_RATE),
    actions=APPROACH_BALL.actions + _REVERSE,
    features=shadow_features, command=ball_side_command, reward=field_approach_reward,
    done=arrived,
    start=field_approach_start, world=WorldConfig(),
    training=Training(episodes=100000, steps=300, hold=3, epsilon_start=0.3, epsilon_end=0.01,
                      learning_rate=0.1, discount=0.9, online_learning_rate=0.01,
                      warm_start='approach_ball_default', candidates=KEPT_CANDIDATES,
                      ends_at_contact=False))

# stand_off's own actions: a stop, slow turns on the spot (facing away without a spin past
# it) and backing off, straight or turning.
_STAND = ((0.0, 0.0), (0.0, 4.0), (0.0, -4.0)) + _REVERSE
# Its turn rate is the strongest rule's, as the speed is: a mean over the 16 rules that fire
# left a stop turning (measured: on the spot on 81 % of the steps, never still).
STRONGEST_TURN_RATE = FuzzyOutput('turn_rate', 'strongest')  # rad/s

STAND_OFF = Behaviour(
    name='stand_off',
    summary='keep beside a ball that lies by a wall, out of the band: stand off facing away',
    inputs=SHADOW_BALL.inputs,
    outputs=(SPEED, STRONGEST_TURN_RATE),
    actions=SHADOW_BALL.actions + _STAND,
    features=shadow_features, command=ball_side_command, reward=stand_off_reward,
    done=off_the_wall,
    start=stand_off_start, world=WorldConfig(),
    training=Training(episodes=10000, steps=300, hold=2, epsilon_start=0.1, epsilon_end=0.005,
                      learning_rate=0.1, discount=0.9, online_learning_rate=0.01,
                      warm_start='shadow_ball_default', candidates=KEPT_CANDIDATES,
                      ends_at_contact=False))

BEHAVIOURS = {b.name: b for b in (PURSUIT, APPROACH_BALL, HOLD_BALL, ESCAPE_WALL,
                                  SHADOW_BALL, APPROACH_FIELD, STAND_OFF)}


def observation_of(world, state):
    """Return the Observation of a world State."""
    return observe(state.robot_x, state.robot_y, state.robot_theta, state.ball_x, state.ball_y,
                   world.half_length, world.half_width)
