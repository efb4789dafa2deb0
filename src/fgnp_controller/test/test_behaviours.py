"""
The learned behaviours: their recipes give the shipped models, which learnt their behaviour.

Each trained afresh by its recipe is the shipped model (shadow_ball's, about 12 minutes,
approach_field's, about 8, and stand_off's, about 7, by `make models`; here their recipes are
checked to be what the shipped models record, and their training to be seeded), and does its
behaviour measurably
better than untrained, against a bar stated per node.

The bars are on 20 (pursuit: 10) held-out episodes of the behaviour's own start distribution,
greedy, a decision every control step as in a GNP (`train_behaviour.figures`).
"""

import dataclasses
import math
import re

from fgnp_controller import behaviours, genome, train_behaviour
from fgnp_controller.fql import FuzzyQModel
from fgnp_controller.train_behaviour import figures, HELD_OUT_SEEDS, train, untrained_model
from fgnp_sim.world import Pose
import numpy as np
import pytest

# The module trains four behaviours afresh in one fixture (about 3 minutes on two idle
# cores): its guard against a hang is longer than the package's 600 s, so that a loaded
# machine (measured: beside an experiment, over 600 s) does not fail it on setup.
pytestmark = pytest.mark.timeout(1800)

NAMES = ('pursuit', 'approach_ball', 'hold_ball', 'escape_wall')
WARM_STARTED = ('shadow_ball', 'approach_field', 'stand_off')  # from another's model, at length


@pytest.fixture(scope='module')
def trained():
    # The shipped recipe (seed 0), trained afresh: the longest is hold_ball, about 80 s.
    return {name: train(behaviours.BEHAVIOURS[name], seed=0) for name in NAMES}


@pytest.mark.parametrize('name', NAMES)
def test_the_recipe_trained_afresh_is_the_shipped_model(trained, name):
    behaviour = behaviours.BEHAVIOURS[name]
    shipped = genome.installed_model(behaviour.default_model
                                     if name != 'pursuit' else genome.DEFAULT_MODEL)
    assert np.array_equal(trained[name].q, shipped.q)
    assert trained[name].candidates == shipped.candidates
    assert shipped.training['behaviour'] == name and shipped.training['seed'] == 0
    assert shipped.learning_rate == behaviour.training.online_learning_rate


@pytest.mark.parametrize('speed', [0.5, 1.0, 1.5, 2.0])
def test_pursuit_learns_to_face_the_ball_at_every_speed_level(trained, speed):
    seeds = HELD_OUT_SEEDS[:10]
    before = figures(behaviours.PURSUIT, untrained_model(behaviours.PURSUIT), seeds,
                     speed=speed)['mean_abs_angle']
    after = figures(behaviours.PURSUIT, trained['pursuit'], seeds, speed=speed)['mean_abs_angle']
    assert before > math.radians(85)  # untrained: all q equal, it spins at -90 degrees
    # Above S1 even an ideal pursuit law (steer = angle to the ball) averages 55 to 75
    # degrees here: within its grip the robot cannot turn tightly enough to keep facing a
    # ball it has just hit, so it circles it. The bar is clearly better than untrained.
    assert after < before - math.radians(10)
    if speed == 0.5:
        assert after < math.radians(25)


def test_pursuit_steers_straight_at_a_ball_dead_ahead_and_towards_one_aside(trained):
    model = trained['pursuit']
    assert abs(model.greedy((0.0,))[0]) <= math.radians(5)
    assert model.greedy((math.radians(60),))[0] > 0.0
    assert model.greedy((math.radians(-60),))[0] < 0.0


def test_approach_ball_arrives_beside_the_ball_at_s1_without_touching_it(trained):
    behaviour = behaviours.APPROACH_BALL
    before = figures(behaviour, untrained_model(behaviour), HELD_OUT_SEEDS)
    after = figures(behaviour, trained['approach_ball'], HELD_OUT_SEEDS)
    # Bar: 90 % of the episodes arrive within 12 cm at S1 untouched (untrained: 5 %).
    assert before['arrived'] <= 0.1 and after['arrived'] >= 0.9
    assert after['touched'] <= 0.05 and after['contact'] <= before['contact']


def test_hold_ball_keeps_beside_the_ball_without_touching_it(trained):
    behaviour = behaviours.HOLD_BALL
    before = figures(behaviour, untrained_model(behaviour), HELD_OUT_SEEDS)
    after = figures(behaviour, trained['hold_ball'], HELD_OUT_SEEDS)
    # Bar: within 10 cm on 80 % of the steps of episodes that start beside the ball, the
    # distance growing on at most 2 % of them, and no episode touches the ball.
    assert before['near'] < 0.1 and after['near'] >= 0.8
    assert after['grew'] <= 0.02 and after['touched'] == 0.0


def test_hold_ball_narrow_is_the_recipe_exploring_among_two_and_grows_the_distance_less(trained):
    # hold_ball_narrow: hold_ball's recipe with `--candidates 2`, the same greedy policy.
    narrow = genome.installed_model('hold_ball_narrow')
    default = genome.installed_model('hold_ball_default')
    kept = trained['hold_ball'].copy()
    kept.keep_best(2)
    assert np.array_equal(narrow.q, trained['hold_ball'].q)
    assert narrow.candidates == kept.candidates != default.candidates
    assert '--candidates 2' in narrow.training['command'] and narrow.training['candidates'] == 2
    # Bar, exploring at epsilon 0.05 as in test mode: the distance grows on under 3/4 of the
    # steps it grows on with 3 candidates (measured: 3.8 % against 7.1 %), and it holds as
    # greedy play does (within 10 cm on 80 % of the steps, no touch).
    explored = {name: figures(behaviours.HOLD_BALL, model, HELD_OUT_SEEDS, epsilon=0.05)
                for name, model in (('narrow', narrow), ('default', default))}
    assert explored['narrow']['grew'] < 0.75 * explored['default']['grew']
    assert explored['narrow']['near'] >= 0.8 and explored['narrow']['touched'] == 0.0


def test_escape_wall_turns_away_and_leaves_the_band(trained):
    behaviour = behaviours.ESCAPE_WALL
    before = figures(behaviour, untrained_model(behaviour), HELD_OUT_SEEDS)
    after = figures(behaviour, trained['escape_wall'], HELD_OUT_SEEDS)
    # Bar: 85 % of the episodes face away 20 cm out within 1 s (untrained: 15 %), never
    # more wall contacts than untrained (a robot run in at 2 m/s from 19 cm cannot stop).
    assert before['escaped'] <= 0.3 and after['escaped'] >= 0.85
    assert after['contact'] <= before['contact']


def test_the_ball_and_wall_behaviours_explore_only_among_their_best_actions():
    for name in NAMES[1:] + WARM_STARTED:
        model = genome.installed_model(behaviours.BEHAVIOURS[name].default_model)
        kept = behaviours.KEPT_CANDIDATES
        trained_rules = [k for k, row in enumerate(model.q) if np.any(row)]
        assert trained_rules and all(len(model.candidates[k]) == kept for k in trained_rules)
        assert all(int(np.argmax(model.q[k])) in model.candidates[k] for k in trained_rules)
    # The paper's pursuit node explores among all its actions, as the paper's does.
    assert genome.installed_model(genome.DEFAULT_MODEL).candidates is None


def _algorithm_1_per_step(figures):
    # Algorithm 1's step terms as the figures count them: +6 within Db1 (at S1, as
    # shadow_ball always is), -15 moving away, -50 within Dw2 of a wall.
    return 6.0 * figures['near'] - 15.0 * figures['grew'] - 50.0 * figures['band']


def test_shadow_ball_keeps_beside_the_ball_and_off_the_walls_on_the_real_field():
    behaviour = behaviours.SHADOW_BALL
    shipped = genome.installed_model(behaviour.default_model)
    start = train_behaviour.warm_model(behaviour,
                                       genome.installed_model(behaviour.training.warm_start))
    before = figures(behaviour, untrained_model(behaviour), HELD_OUT_SEEDS)
    blind = figures(behaviour, start, HELD_OUT_SEEDS)  # hold_ball's policy: walls unseen
    after = figures(behaviour, shipped, HELD_OUT_SEEDS)
    # Episodes from its own starts: beside the ball, pressed against a wall, against the
    # ball. Bar: within 10 cm on 55 % of the steps (untrained 2 %); under 0.6 of the
    # wall-band steps and 0.7 of the episodes with a wall contact of hold_ball's policy it
    # started from, which keeps nearer the ball but does not see the walls; and better by
    # Algorithm 1's step terms, by 3 a step. Measured: 60 % near, 16 % in the band against
    # 37 %, 3 episodes of 20 with a contact against 7 (untrained 5), the terms -6.3 a step
    # against -13.4 (on 60 episodes: 64 %, 18 % against 36 %, 12 against 18, -7.1 against
    # -12.7).
    assert before['near'] < 0.1 and after['near'] >= 0.55
    assert after['band'] < 0.6 * blind['band'] and after['contact'] <= 0.7 * blind['contact']
    assert after['contact'] < before['contact']
    assert _algorithm_1_per_step(after) > _algorithm_1_per_step(blind) + 3.0


def test_shadow_balls_starts_are_of_their_kind():
    from fgnp_sim.world import World
    behaviour = behaviours.SHADOW_BALL
    world = World(behaviour.world)
    for seed in range(30):
        pressed = behaviours.observation_of(
            world, behaviours.shadow_start_of('pressed')(world, seed))
        assert 0.002 - 1e-9 <= behaviours.wall_gap(pressed) <= 0.02 + 1e-9
        assert 0.078 - 1e-9 <= pressed.distance_to_ball <= 0.5 + 1e-9
        touching = behaviours.observation_of(
            world, behaviours.shadow_start_of('touching')(world, seed))
        assert 0.0 < behaviours.ball_gap(touching) <= 0.005 + 1e-9
        assert abs(touching.angle_to_ball) <= 0.5 + 1e-9  # in front of it
        beside = behaviours.observation_of(
            world, behaviours.shadow_start_of('beside')(world, seed))
        # Its centre 7 cm or more from the walls: a corner 1.7 cm at least.
        assert behaviours.wall_gap(beside) > 0.016 and beside.distance_to_ball >= 0.078 - 1e-9
    with pytest.raises(ValueError, match='no shadow_ball start'):
        behaviours.shadow_start_of('anywhere')


def test_stand_off_keeps_beside_a_ball_by_a_wall_out_of_the_band():
    behaviour = behaviours.STAND_OFF
    others = {name: figures(dataclasses.replace(behaviours.BEHAVIOURS[name],
                                                start=behaviour.start, world=behaviour.world),
                            genome.installed_model(f'{name}_default'), HELD_OUT_SEEDS)
              for name in ('hold_ball', 'shadow_ball')}
    before = figures(behaviour, untrained_model(behaviour), HELD_OUT_SEEDS)
    after = figures(behaviour, genome.installed_model(behaviour.default_model), HELD_OUT_SEEDS)
    # From its own starts: the ball within 25 cm of a wall, the robot 7.8 to 50 cm from it;
    # against hold_ball's and shadow_ball's policies from the same starts. Bar: within 20 cm
    # of the ball out of the 15 cm band on 65 % of the steps and more than either, in the
    # band on under half as many steps as either, a wall touched in fewer episodes than
    # either. Measured: kept 70 % (hold_ball 39 %, shadow_ball 46 %, untrained 2 %), band 6 %
    # (19 and 43 %), a wall touched in 0 of 20 episodes (8 and 8; untrained 4).
    assert after['kept'] >= 0.65 and before['kept'] < 0.1
    assert all(after['kept'] > other['kept'] for other in others.values())
    assert all(after['band'] < 0.5 * other['band'] for other in others.values())
    assert all(after['contact'] < other['contact'] for other in others.values())


def test_stand_offs_starts_put_the_ball_by_a_wall_and_it_judges_the_balls_wall():
    from fgnp_sim.world import World
    world = World(behaviours.STAND_OFF.world)
    for seed in range(30):
        state = behaviours.STAND_OFF.start(world, seed)
        o = behaviours.observation_of(world, state)
        true = min(world.half_length - abs(state.ball_x), world.half_width - abs(state.ball_y))
        assert behaviours.ball_wall_distance(o) == pytest.approx(true, abs=1e-9)
        assert behaviours.BALL_RADIUS < true <= behaviours.BY_WALL + 1e-9
        assert 0.078 - 1e-9 <= o.distance_to_ball <= 0.5 + 1e-9
        assert not behaviours.STAND_OFF.done(o)
    # Past its job: the ball in the open (55 cm from the east wall, its nearest).
    o = behaviours.observation_of(world, world.reset(seed=0, robot=Pose(0.0, 0.0, 0.0),
                                                     ball=Pose(0.2, 0.0)))
    assert behaviours.ball_wall_distance(o) == pytest.approx(world.half_length - 0.2)
    assert behaviours.STAND_OFF.done(o)


def test_stand_off_pays_only_beside_the_ball():
    from fgnp_sim.observation import observe
    change = behaviours.CommandChange(speed=0.0, steering=0.0)
    # Standing 17 cm from the north wall facing away, the ball 10 cm off the wall: 15 cm
    # from the ball Fa1 is paid, 40 cm from it, beyond 20 cm, it costs 1 a decision more.
    beside = observe(0.0, 0.65 - 0.17, -math.pi / 2, 0.14, 0.55, 0.75, 0.65)
    far = observe(0.0, 0.65 - 0.17, -math.pi / 2, 0.40, 0.55, 0.75, 0.65)
    assert behaviours.stand_off_reward(beside, beside, change) == (pytest.approx(20 / 15), False)
    assert behaviours.stand_off_reward(far, far, change) == (pytest.approx(20 / 15 - 1), False)


@pytest.mark.parametrize('kind', ['mix', 'facing_wall'])
def test_approach_field_arrives_and_keeps_off_the_walls_approach_ball_drives_into(kind):
    behaviour = behaviours.APPROACH_FIELD
    if kind != 'mix':
        behaviour = dataclasses.replace(behaviour, start=behaviours.field_approach_start_of(kind))
    blind = train_behaviour.warm_model(  # approach_ball's policy: walls unseen, no reverse
        behaviour, genome.installed_model(behaviour.training.warm_start))
    before = figures(behaviour, untrained_model(behaviour), HELD_OUT_SEEDS)
    unseen = figures(behaviour, blind, HELD_OUT_SEEDS)
    after = figures(behaviour, genome.installed_model(behaviour.default_model), HELD_OUT_SEEDS)
    # From its own starts (4 in 10 anywhere, 3 with the ball by a wall, 3 facing a wall 2 mm
    # to 10 cm off it), and from the last kind alone. Bar: it arrives at least as often as
    # approach_ball's policy, never touches the ball, touches a wall in under half as many
    # episodes and on under a tenth of the steps. Measured: arrived 100 % and 90 % (blind 95
    # and 85 %, untrained 5 %); a wall touched in 5 and 15 % of the episodes (blind 30 and
    # 45 %), on 0.03 and 0.4 % of the steps (blind 5.5 and 16.5 %, untrained 79 and 92 %).
    assert before['arrived'] <= 0.1 and after['arrived'] >= unseen['arrived']
    assert after['touched'] == 0.0
    assert after['contact'] < 0.5 * unseen['contact'] and after['contact'] < before['contact']
    assert after['at_wall'] < 0.1 * unseen['at_wall']


def test_approach_fields_starts_are_of_their_kind():
    from fgnp_sim.world import World
    world = World(behaviours.APPROACH_FIELD.world)
    for seed in range(30):
        by_wall = behaviours.observation_of(
            world, behaviours.field_approach_start_of('ball_by_wall')(world, seed))
        x, y = behaviours.ball_position(by_wall)
        ball_to_wall = min(world.half_length - abs(x), world.half_width - abs(y))
        assert behaviours.BALL_RADIUS < ball_to_wall <= 0.25 + 1e-9
        assert 0.13 - 1e-9 <= by_wall.distance_to_ball <= 0.6 + 1e-9
        facing = behaviours.observation_of(
            world, behaviours.field_approach_start_of('facing_wall')(world, seed))
        assert 0.002 - 1e-9 <= behaviours.wall_gap(facing) <= 0.10 + 1e-9
        assert abs(facing.angle_from_wall) <= 1.2 + 1e-9
        assert 0.13 - 1e-9 <= facing.distance_to_ball <= 0.8 + 1e-9
    with pytest.raises(ValueError, match='no approach_field start'):
        behaviours.field_approach_start_of('anywhere else')


@pytest.mark.parametrize('name', WARM_STARTED)
def test_a_warm_started_recipe_is_what_its_shipped_model_records_and_it_is_seeded(name):
    behaviour = behaviours.BEHAVIOURS[name]
    shipped = genome.installed_model(behaviour.default_model)
    recipe = dataclasses.asdict(behaviour.training)
    assert {k: shipped.training[k] for k in recipe} == {**recipe, 'speeds': []}
    assert shipped.training['seed'] == 0
    assert shipped.learning_rate == behaviour.training.online_learning_rate
    one, two = (train(behaviour, seed=0, episodes=40) for _ in range(2))
    assert np.array_equal(one.q, two.q) and one.candidates == two.candidates
    start = train_behaviour.warm_model(behaviour,
                                       genome.installed_model(behaviour.training.warm_start))
    assert not np.array_equal(one.q, start.q)  # it learnt from its 40 episodes


def test_a_warm_start_holds_for_every_set_of_the_inputs_it_lacks():
    behaviour = behaviours.SHADOW_BALL
    hold = genome.installed_model('hold_ball_default')
    start = train_behaviour.warm_model(behaviour, hold)
    for x in ((0.3, 0.09), (1.5, 0.2), (2.5, 0.07)):
        for wall in ((0.05, -3.0), (0.17, 0.4), (0.6, 2.0)):
            assert start.greedy(x + wall) == pytest.approx(hold.greedy(x))
    with pytest.raises(ValueError, match='other inputs or actions'):
        train_behaviour.warm_model(behaviour, genome.installed_model('escape_wall_default'))


@pytest.mark.parametrize('name', NAMES[1:] + WARM_STARTED)
def test_a_learned_node_learns_online_from_its_own_reward_in_test_mode(name):
    from fgnp_controller.interpreter import Program
    from fgnp_controller.episode import run_episode
    from fgnp_sim.world import World
    document = genome.empty_genome()
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 1},
                         {'id': 1, 'type': name, 'time': 1, 'next': 1}]
    genome.validate(document)
    behaviour = behaviours.BEHAVIOURS[name]
    world = World(behaviour.world)
    program = Program(document, learn=True, epsilon=0.05)
    shipped = genome.installed_model(behaviour.default_model)
    state = behaviour.start(world, 5)
    run_episode(world, program, 5, 6, 60, poses=(
        (state.robot_x, state.robot_y, state.robot_theta), (state.ball_x, state.ball_y)))
    learnt = program.models[name]
    assert learnt is not shipped and not np.array_equal(learnt.q, shipped.q)
    frozen = Program(document)
    run_episode(world, frozen, 5, 6, 60)
    assert np.array_equal(frozen.models[name].q, shipped.q)


@pytest.mark.parametrize('name', ['approach_ball', 'hold_ball'])
def test_learning_where_seen_a_ball_node_learns_nothing_in_the_wall_band(name):
    from fgnp_controller.interpreter import Program
    from fgnp_controller.episode import run_episode
    from fgnp_sim.world import World
    document = genome.empty_genome(online_learning=genome.LEARN_WHERE_SEEN)
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 1},
                         {'id': 1, 'type': name, 'time': 1, 'next': 1}]
    genome.validate(document)
    shipped = genome.installed_model(behaviours.BEHAVIOURS[name].default_model)
    world = World()
    edge = 0.5 * world.config.field_length
    # Along the east wall, 6 cm from it, the ball 30 cm ahead in the band too: 12 steps at
    # most 2 m/s go 40 cm, all of them within the band.
    band = ((edge - 0.06, -0.2, math.pi / 2), (edge - 0.05, 0.1))
    where_seen = Program(document, learn=True, epsilon=0.5)
    states = run_episode(world, where_seen, 5, 6, 12, poses=band)
    assert all(edge - s.robot_x < behaviours.WALL_BAND for s in states)
    assert np.array_equal(where_seen.models[name].q, shipped.q)
    everywhere = Program(dict(document, online_learning=genome.LEARN_EVERYWHERE), learn=True,
                         epsilon=0.5)
    run_episode(world, everywhere, 5, 6, 12, poses=band)
    assert not np.array_equal(everywhere.models[name].q, shipped.q)
    # Out of the band it learns as before: the same updates as learning everywhere.
    state = behaviours.BEHAVIOURS[name].start(World(behaviours.OPEN_FIELD), 5)
    open_field = ((state.robot_x, state.robot_y, state.robot_theta), (state.ball_x, state.ball_y))
    learnt = []
    for mode in genome.ONLINE_LEARNING_MODES:
        program = Program(dict(document, online_learning=mode), learn=True, epsilon=0.05)
        run_episode(World(behaviours.OPEN_FIELD), program, 5, 6, 60, poses=open_field)
        learnt.append(program.models[name].q)
    assert not np.array_equal(learnt[0], shipped.q)
    assert np.array_equal(learnt[0], learnt[1])


def test_a_frozen_type_plays_greedily_and_learns_nothing_while_the_others_learn():
    from fgnp_controller.interpreter import Program
    from fgnp_controller.episode import run_episode
    from fgnp_sim.world import World
    document = genome.empty_genome()
    # hold_ball and escape_wall take turns, a step each, so both act in every episode.
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 1},
                         {'id': 1, 'type': 'hold_ball', 'time': 1, 'next': 2},
                         {'id': 2, 'type': 'escape_wall', 'time': 1, 'next': 1}]
    genome.validate(dict(document, frozen_types=['hold_ball']))
    world = World()
    start = ((0.55, 0.0, 0.0), (0.63, 0.02))  # beside the ball, 12 to 20 cm off the east wall

    def played(frozen_types, learn=True):
        program = Program(dict(document, frozen_types=frozen_types), learn=learn, epsilon=0.5)
        states = run_episode(world, program, 5, 6, 80, poses=start)
        return program, [(s.command_linear, s.command_angular) for s in states]

    everything, _ = played([])
    one, _ = played(['hold_ball'])
    both, commands = played(['hold_ball', 'escape_wall'])
    greedy, greedy_commands = played([], learn=False)
    for kind in ('hold_ball', 'escape_wall'):
        shipped = genome.installed_model(behaviours.BEHAVIOURS[kind].default_model)
        assert not np.array_equal(everything.models[kind].q, shipped.q)
        assert np.array_equal(both.models[kind].q, shipped.q)
    assert np.array_equal(one.models['hold_ball'].q,
                          genome.installed_model('hold_ball_default').q)
    assert not np.array_equal(one.models['escape_wall'].q,
                              genome.installed_model('escape_wall_default').q)
    assert commands == greedy_commands  # every learned type frozen: the greedy play


def test_a_type_that_stops_at_its_goal_stands_still_there_and_acts_as_before_elsewhere():
    from fgnp_controller.interpreter import Program
    from fgnp_controller.episode import run_episode
    from fgnp_sim.world import World
    document = genome.empty_genome()
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 1},
                         {'id': 1, 'type': 'approach_field', 'time': 1, 'next': 1}]
    stopping = dict(document, stop_at_goal=['approach_field'])
    assert genome.validate(stopping)['stop_at_goal'] == ['approach_field']

    def played(doc, poses, learn=False):
        program = Program(doc, learn=learn, epsilon=0.05)
        return program, run_episode(World(), program, 3, 4, 60, poses=poses)

    # Beside the ball (10 cm, facing it) the approach has arrived: with the key it stands
    # still, learns nothing and never touches the ball; without it, it drives on at S1 into
    # the ball.
    beside = ((0.0, 0.0, 0.0), (0.10, 0.0))
    program, states = played(stopping, beside, learn=True)
    assert {(s.command_linear, s.command_angular) for s in states[1:]} == {(0.0, 0.0)}
    assert (states[-1].ball_x, states[-1].ball_y) == (0.10, 0.0)
    assert np.array_equal(program.models['approach_field'].q,
                          genome.installed_model('approach_field_default').q)
    _, driven = played(document, beside)
    assert driven[1].command_linear == pytest.approx(behaviours.S1)
    assert abs(driven[-1].ball_x - 0.10) > 0.01  # pushed
    # From 60 cm it approaches as before, exploring and learning too, until it arrives; then
    # it stands still on every step that starts within 12 cm of the ball (coasting out of
    # it, it approaches again).

    def arrived(state):
        return math.hypot(state.ball_x - state.robot_x,
                          state.ball_y - state.robot_y) < behaviours.ARRIVED

    far = ((-0.5, 0.1, 0.0), (0.1, 0.1))
    for learn in (False, True):
        _, plain = played(document, far, learn)
        _, stopped = played(stopping, far, learn)
        arrival = next(k for k, s in enumerate(plain) if arrived(s))
        assert [s.command_linear for s in plain[:arrival + 1]] == \
            [s.command_linear for s in stopped[:arrival + 1]]
        commands_there = {(after.command_linear, after.command_angular)
                          for before, after in zip(stopped, stopped[1:]) if arrived(before)}
        assert commands_there == {(0.0, 0.0)}
        assert any(after.command_linear > 0.0
                   for before, after in zip(plain, plain[1:]) if arrived(before))


@pytest.mark.parametrize('key, kinds, words', [
    ('frozen_types', ['ball_angle'], "frozen_types[0]: 'ball_angle' is not a learned node type"),
    ('frozen_types', ['hold_ball', 'warp_drive'], "frozen_types[1]: 'warp_drive' is not a"),
    ('frozen_types', ['hold_ball', 'hold_ball'], 'frozen_types'),
    ('frozen_types', 'hold_ball', 'frozen_types'),
    ('stop_at_goal', ['fuzzy_rl'], "stop_at_goal[0]: 'fuzzy_rl' has no goal"),
    ('stop_at_goal', ['hold_ball', 'ball_angle'],
     "stop_at_goal[1]: 'ball_angle' is not a learned node type"),
    ('stop_at_goal', ['warp_drive'], "stop_at_goal[0]: 'warp_drive' is not a learned node"),
    ('stop_at_goal', ['hold_ball', 'hold_ball'], 'stop_at_goal'),
    ('stop_at_goal', 'hold_ball', 'stop_at_goal'),
])
def test_the_lists_of_learned_types_name_learned_types(key, kinds, words):
    # frozen_types: any learned type; stop_at_goal: one whose behaviour has a goal.
    document = genome.empty_genome()
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 1},
                         {'id': 1, 'type': 'hold_ball', 'time': 1, 'next': 1}]
    with pytest.raises(genome.GenomeError, match=re.escape(words)):
        genome.validate(dict(document, **{key: kinds}))


def test_every_reward_reads_contact_from_the_observations():
    from fgnp_sim.observation import observe
    # A robot facing a wall squarely, its face 0.5 mm from it; and one 10 cm off.
    touching = observe(0.0, 0.65 - 0.0375 - 0.0005, math.pi / 2, 0.3, 0.0, 0.75, 0.65)
    clear = observe(0.0, 0.65 - 0.0375 - 0.1, math.pi / 2, 0.3, 0.0, 0.75, 0.65)
    change = behaviours.CommandChange(speed=0.5, steering=0.0)
    assert behaviours.escape_reward(clear, touching, change) == (-20.0, True)
    assert behaviours.escape_reward(clear, clear, change)[1] is False
    # approach_field goes on at a wall, to learn to back off it.
    assert behaviours.field_approach_reward(clear, touching, change) == (-20.0, False)
    # The ball 0.5 mm from the robot's front face.
    ball = observe(0.0, 0.0, 0.0, 0.0375 + behaviours.BALL_RADIUS + 0.0005, 0.0, 0.75, 0.65)
    assert behaviours.ball_gap(ball) == pytest.approx(0.0005)
    assert behaviours.hold_reward(ball, ball, change) == (-3.0, True)
    assert behaviours.field_approach_reward(ball, ball, change) == (-3.0, True)


def test_a_model_that_does_not_fit_its_node_type_is_refused():
    document = genome.empty_genome()
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 1},
                         {'id': 1, 'type': 'hold_ball', 'time': 1, 'next': 1}]
    document['behaviour_models'] = {
        'hold_ball': genome.installed_model('escape_wall_default').to_dict()}
    with pytest.raises(genome.GenomeError, match=r'\$\.behaviour_models\.hold_ball: a hold_ball '
                       'model reads'):
        genome.validate(document)
    document['behaviour_models'] = {'orbit': 'hold_ball_default'}
    with pytest.raises(genome.GenomeError, match='not a learned node type'):
        genome.validate(document)


def test_a_genome_can_embed_a_behaviour_model():
    document = genome.empty_genome()
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 1},
                         {'id': 1, 'type': 'escape_wall', 'time': 1, 'next': 1}]
    model = FuzzyQModel.from_dict(genome.installed_model('escape_wall_default').to_dict())
    model.q[:] = 0.0
    document['behaviour_models'] = {'escape_wall': model.to_dict()}
    assert np.array_equal(genome.resolve_models(genome.validate(document))['escape_wall'].q,
                          model.q)


@pytest.mark.parametrize('argv, words', [
    (['--behaviour', 'hold_ball', '--candidates', '19'], 'candidates must be 0 to 18'),
    (['--behaviour', 'hold_ball', '--candidates', '-1'], 'candidates must be 0 to 18'),
    (['--behaviour', 'hold_ball', '--seed', '-3'], 'seed must be >= 0'),
])
def test_the_trainer_refuses_settings_it_cannot_train_with_one_line(
        tmp_path, capsys, argv, words):
    output = tmp_path / 'model.json'
    with pytest.raises(SystemExit) as stopped:
        train_behaviour.main(argv + ['-o', str(output)])
    assert stopped.value.code == 2 and words in capsys.readouterr().err
    assert not output.exists()
