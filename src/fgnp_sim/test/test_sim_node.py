"""The sim node over real DDS: reset, lockstep, done, namespaces, /clock, bad input."""

import math
import time

from fgnp_msgs.msg import WorldState
from fgnp_msgs.srv import ResetEpisode
from fgnp_sim.ros_qos import clock_qos, world_state_qos
from fgnp_sim.sim_node import SimNode
from geometry_msgs.msg import Pose2D, Twist
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import QoSProfile
from rosgraph_msgs.msg import Clock

TIMEOUT = 20.0  # s; a failing condition gives up after this (never a measured time)


class Client:
    """A test-side node: a service client, a cmd_vel publisher and state subscribers."""

    def __init__(self, executor, namespace, command_type=Twist):
        self.node = rclpy.create_node('sim_test_client', namespace=namespace)
        executor.add_node(self.node)
        self.executor = executor
        self.states = []
        self.clocks = []
        self.node.create_subscription(WorldState, 'world_state', self.states.append,
                                      world_state_qos())
        # Best effort as /clock is offered (rclpy's time source takes depth 1; the test keeps
        # every tick it gets).
        self.node.create_subscription(Clock, '/clock', self.clocks.append,
                                      QoSProfile(depth=100, reliability=clock_qos().reliability))
        self.cmd = self.node.create_publisher(command_type, 'cmd_vel', 100)
        self.reset_client = self.node.create_client(ResetEpisode, 'sim/reset')

    def wait_for(self, condition, what):
        deadline = time.monotonic() + TIMEOUT
        while not condition():
            assert time.monotonic() < deadline, f'timed out waiting for {what}'
            self.executor.spin_once(timeout_sec=0.05)

    def wait_for_connections(self):
        self.wait_for(lambda: self.reset_client.service_is_ready(), 'the reset service')
        self.wait_for(lambda: self.cmd.get_subscription_count() > 0, 'a cmd_vel subscriber')
        self.wait_for(lambda: self.node.count_publishers('world_state') > 0, 'world_state')

    def reset(self, **fields):
        request = ResetEpisode.Request()
        for name, value in fields.items():
            setattr(request, name, value)
        future = self.reset_client.call_async(request)
        self.wait_for(future.done, 'the reset response')
        return future.result()

    def send(self, linear, angular=0.0):
        msg = Twist()
        msg.linear.x = float(linear)
        msg.angular.z = float(angular)
        self.cmd.publish(msg)

    def episode_states(self, episode):
        return [s for s in self.states if s.episode == episode]

    def drive_lockstep(self, episode, commands):
        """Send one command per state of the episode, as a lockstep controller does."""
        for i, command in enumerate(commands):
            self.wait_for(lambda: len(self.episode_states(episode)) > i, f'state {i}')
            self.send(*command)
        self.wait_for(lambda: len(self.episode_states(episode)) > len(commands),
                      'the last state')
        return self.episode_states(episode)


@pytest.fixture(scope='module')
def ros():
    rclpy.init()
    yield
    rclpy.try_shutdown()


@pytest.fixture
def executor(ros):
    executor = SingleThreadedExecutor()
    yield executor
    for node in executor.get_nodes():
        executor.remove_node(node)
        node.destroy_node()
    executor.shutdown()


def start_sim(executor, namespace, **parameters):
    overrides = [Parameter(k, value=v) for k, v in parameters.items()]
    node = SimNode(namespace=namespace, parameter_overrides=overrides)
    executor.add_node(node)
    return node


@pytest.fixture
def lockstep(executor):
    start_sim(executor, '/t_lock', mode='lockstep', publish_clock=True)
    client = Client(executor, '/t_lock')
    client.wait_for_connections()
    return client


def test_reset_random_and_given_poses(lockstep):
    first = lockstep.reset(episode=1, seed=42, max_steps=100)
    again = lockstep.reset(episode=2, seed=42, max_steps=100)
    assert first.success and again.success
    assert first.state.step == 0 and first.state.episode == 1
    assert (first.state.robot.x, first.state.robot.y, first.state.ball.x) == \
        (again.state.robot.x, again.state.robot.y, again.state.ball.x)
    assert abs(first.state.robot.x) <= 0.65 and abs(first.state.robot.y) <= 0.55
    other = lockstep.reset(episode=3, seed=43)
    assert other.state.robot.x != first.state.robot.x
    given = lockstep.reset(episode=4, use_poses=True, robot=Pose2D(x=0.1, y=-0.2, theta=1.0),
                           ball=Pose2D(x=-0.3, y=0.4))
    assert given.success, given.message
    assert (given.state.robot.x, given.state.robot.y) == pytest.approx((0.1, -0.2))
    assert given.state.robot.theta == pytest.approx(1.0)
    assert (given.state.ball.x, given.state.ball.y) == pytest.approx((-0.3, 0.4))
    assert given.state.header.frame_id == 'field'


def test_lockstep_publishes_one_state_per_command_plus_one(lockstep):
    assert lockstep.reset(episode=7, seed=1, max_steps=0).success
    states = lockstep.drive_lockstep(7, [(1.0, 0.5)] * 50)
    for _ in range(20):  # nothing more arrives without a command
        lockstep.executor.spin_once(timeout_sec=0.01)
    states = lockstep.episode_states(7)
    assert len(states) == 51
    assert [s.step for s in states] == list(range(51))
    assert states[-1].command.linear.x == 1.0 and states[-1].command.angular.z == 0.5
    assert not any(s.done for s in states)


def test_done_at_max_steps_then_commands_are_ignored(lockstep):
    assert lockstep.reset(episode=9, seed=5, max_steps=10).success
    states = lockstep.drive_lockstep(9, [(0.5, 0.0)] * 10)
    assert [s.done for s in states] == [False] * 10 + [True]
    for _ in range(5):
        lockstep.send(0.5)
    for _ in range(40):
        lockstep.executor.spin_once(timeout_sec=0.01)
    assert len(lockstep.episode_states(9)) == 11


def test_clock_advances_by_control_period_per_step(lockstep):
    assert lockstep.reset(episode=11, seed=2).success
    states = lockstep.drive_lockstep(11, [(0.2, 0.0)] * 5)
    stamps = [s.header.stamp.sec * 10**9 + s.header.stamp.nanosec for s in states]
    period = round(1e9 / 60)
    assert [b - a for a, b in zip(stamps, stamps[1:])] == [period] * 5

    def clock_stamps():
        return [c.clock.sec * 10**9 + c.clock.nanosec for c in lockstep.clocks]

    lockstep.wait_for(lambda: stamps[-1] in clock_stamps(), '/clock')
    assert [t for t in clock_stamps() if t >= stamps[0]] == [t for t in stamps if t > 0]
    assert min(clock_stamps()) > 0  # time 0 is "not set" to a node on sim time


def test_bad_poses_are_refused_and_the_node_keeps_serving(lockstep):
    bad = lockstep.reset(episode=12, use_poses=True, robot=Pose2D(x=2.0, y=0.0),
                         ball=Pose2D(x=0.0, y=0.0))
    assert not bad.success and 'not inside the field' in bad.message
    overlap = lockstep.reset(episode=12, use_poses=True, robot=Pose2D(x=0.0, y=0.0),
                             ball=Pose2D(x=0.01, y=0.0))
    assert not overlap.success and 'overlaps' in overlap.message
    nan = lockstep.reset(episode=12, use_poses=True, robot=Pose2D(x=float('nan')),
                         ball=Pose2D(x=0.3))
    assert not nan.success and 'finite' in nan.message
    good = lockstep.reset(episode=13, seed=3)
    assert good.success
    assert len(lockstep.drive_lockstep(13, [(0.3, 0.0)] * 3)) == 4


def test_a_refused_reset_after_a_world_change_leaves_the_node_as_it_was(lockstep):
    assert lockstep.reset(episode=20, seed=5).success
    client = AsyncParameterClient(lockstep.node, '/t_lock/sim')
    lockstep.wait_for(lambda: client.services_are_ready(), 'parameter services')
    # An in-range world change is pending; the reset that would apply it is refused.
    future = client.set_parameters([Parameter('start_separation', value=0.5)])
    lockstep.wait_for(future.done, 'set_parameters')
    assert future.result().results[0].successful
    bad = lockstep.reset(episode=21, use_poses=True, robot=Pose2D(x=5.0), ball=Pose2D(x=0.3))
    assert not bad.success and 'not inside the field' in bad.message
    # The running episode goes on, then a good reset applies the change.
    states = lockstep.drive_lockstep(20, [(0.3, 0.0)] * 2)
    assert [s.step for s in states] == [0, 1, 2]
    good = lockstep.reset(episode=22, seed=6)
    assert good.success
    state = good.state
    assert math.hypot(state.ball.x - state.robot.x, state.ball.y - state.robot.y) >= 0.5
    assert len(lockstep.drive_lockstep(22, [(0.3, 0.0)])) == 2


def test_nan_and_huge_commands_keep_the_state_finite(lockstep):
    assert lockstep.reset(episode=14, seed=4).success
    commands = [(float('nan'), 0.0), (float('inf'), -float('inf')), (1e308, 1e308)] * 3
    states = lockstep.drive_lockstep(14, commands)
    for state in states:
        values = (state.robot.x, state.robot.y, state.robot.theta, state.ball.x,
                  state.command.linear.x, state.command.angular.z)
        assert all(math.isfinite(v) for v in values)
        assert abs(state.command.linear.x) <= 2.0


def test_invalid_parameters_are_refused_with_the_reason(lockstep):
    client = AsyncParameterClient(lockstep.node, '/t_lock/sim')
    lockstep.wait_for(lambda: client.services_are_ready(), 'parameter services')
    future = client.set_parameters([Parameter('ball_mode', value='rolling'),
                                    Parameter('control_period', value=-1.0)])
    lockstep.wait_for(future.done, 'set_parameters')
    results = future.result().results
    assert not results[0].successful and 'one of passive, kicked' in results[0].reason
    assert not results[1].successful
    future = client.set_parameters([Parameter('command_timeout', value=0.3)])
    lockstep.wait_for(future.done, 'set_parameters')
    assert future.result().results[0].successful


def test_start_up_parameters_are_read_only_and_the_others_act(lockstep):
    client = AsyncParameterClient(lockstep.node, '/t_lock/sim')
    lockstep.wait_for(lambda: client.services_are_ready(), 'parameter services')
    for name, value in (('seed', 5), ('max_steps', 25)):
        future = client.set_parameters([Parameter(name, value=value)])
        lockstep.wait_for(future.done, 'set_parameters')
        result = future.result().results[0]
        assert not result.successful and 'read-only' in result.reason and name in result.reason
    # mode acts at once: in realtime the simulator steps on its own, without commands.
    assert lockstep.reset(episode=30, seed=2, max_steps=0).success
    future = client.set_parameters([Parameter('mode', value='realtime')])
    lockstep.wait_for(future.done, 'set_parameters')
    assert future.result().results[0].successful
    lockstep.wait_for(lambda: len(lockstep.episode_states(30)) > 5, 'steps on the timer')
    # A world parameter acts at the next reset: a longer field keeps robots farther out.
    future = client.set_parameters([Parameter('mode', value='lockstep'),
                                    Parameter('field_length', value=4.0)])
    lockstep.wait_for(future.done, 'set_parameters')
    assert all(r.successful for r in future.result().results)
    xs = [abs(lockstep.reset(episode=31 + k, seed=k).state.robot.x) for k in range(30)]
    assert max(xs) > 0.75  # beyond the default field's half length


def test_two_namespaced_simulators_do_not_interfere(executor):
    start_sim(executor, '/t_ns0', mode='lockstep')
    start_sim(executor, '/t_ns1', mode='lockstep')
    first = Client(executor, '/t_ns0')
    second = Client(executor, '/t_ns1')
    first.wait_for_connections()
    second.wait_for_connections()
    a = first.reset(episode=1, seed=10)
    b = second.reset(episode=1, seed=11)
    assert a.state.robot.x != b.state.robot.x
    states = first.drive_lockstep(1, [(1.0, 0.0)] * 20)
    assert states[-1].robot.x != states[0].robot.x or states[-1].robot.y != states[0].robot.y
    for _ in range(20):
        executor.spin_once(timeout_sec=0.01)
    assert len(second.episode_states(1)) == 1  # the other simulator did not step
    assert second.episode_states(1)[0].robot.x == b.state.robot.x


@pytest.mark.parametrize('use_sim_time', [False, True])
def test_realtime_steps_on_its_timer_and_stops_without_commands(executor, use_sim_time):
    # With use_sim_time the simulator still runs: it is the source of /clock, so its
    # loop and watchdog are on steady time.
    start_sim(executor, '/t_rt', mode='realtime', command_timeout=0.2,
              use_sim_time=use_sim_time)
    client = Client(executor, '/t_rt')
    client.wait_for_connections()
    reply = client.reset(episode=5, seed=8, max_steps=0)
    assert reply.success
    client.wait_for(lambda: len(client.episode_states(5)) > 5, 'timer steps')
    for _ in range(10):
        client.send(1.0, 0.0)
        client.executor.spin_once(timeout_sec=0.02)
    client.wait_for(lambda: any(abs(s.robot_velocity.linear.x) + abs(s.robot_velocity.linear.y)
                                > 0.1 for s in client.episode_states(5)), 'motion')
    # No command for longer than the timeout: the robot is commanded to stop.
    client.wait_for(lambda: client.episode_states(5)[-1].command.linear.x == 0.0
                    and len(client.episode_states(5)) > 60, 'the stop')
    steps = [s.step for s in client.episode_states(5)]
    assert steps == list(range(steps[0], steps[0] + len(steps)))


def test_odometry_agrees_with_world_state_at_every_step(executor):
    from nav_msgs.msg import Odometry
    start_sim(executor, '/t_odom', mode='lockstep')
    client = Client(executor, '/t_odom')
    odometry = []
    client.node.create_subscription(Odometry, 'odom', odometry.append, 100)
    client.wait_for_connections()
    client.wait_for(lambda: client.node.count_publishers('odom') > 0, 'odom')
    assert client.reset(episode=40, seed=9, max_steps=30).success
    states = client.drive_lockstep(40, [(1.0, 3.0)] * 30)
    client.wait_for(lambda: len(odometry) >= 31, 'odometry of every step')
    by_stamp = {(o.header.stamp.sec, o.header.stamp.nanosec): o for o in odometry}
    for state in states:
        o = by_stamp[(state.header.stamp.sec, state.header.stamp.nanosec)]
        assert (o.header.frame_id, o.child_frame_id) == ('field', 'base_link')
        assert o.pose.pose.position.x == state.robot.x and o.pose.pose.position.y == \
            state.robot.y
        yaw = 2.0 * math.atan2(o.pose.pose.orientation.z, o.pose.pose.orientation.w)
        assert math.remainder(yaw - state.robot.theta, 2 * math.pi) == pytest.approx(0.0)
        # REP 105: the twist is in the body frame; turned back it is the field velocity.
        c, s = math.cos(state.robot.theta), math.sin(state.robot.theta)
        vx, vy = o.twist.twist.linear.x, o.twist.twist.linear.y
        assert c * vx - s * vy == pytest.approx(state.robot_velocity.linear.x, abs=1e-12)
        assert s * vx + c * vy == pytest.approx(state.robot_velocity.linear.y, abs=1e-12)
        assert o.twist.twist.angular.z == state.robot_velocity.angular.z
    moving = [o for o in odometry if abs(o.twist.twist.linear.x) > 0.5]
    assert moving and all(abs(o.twist.twist.linear.y) < 0.1 * abs(o.twist.twist.linear.x)
                          for o in moving)  # forward along the body, hardly sideways


def test_the_latched_markers_draw_the_configured_field(executor):
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy
    from visualization_msgs.msg import Marker, MarkerArray
    start_sim(executor, '/t_markers', mode='lockstep', field_length=2.2, field_width=1.8)
    client = Client(executor, '/t_markers')
    client.wait_for_connections()
    arrays = []
    # Joins after the simulator published them: a latched topic still delivers them.
    client.node.create_subscription(MarkerArray, 'field/markers', arrays.append, QoSProfile(
        depth=1, reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL))
    client.wait_for(lambda: arrays, 'the markers')
    markers = {m.id: m for m in arrays[-1].markers}
    north, east, south, west = (markers[k] for k in range(4))
    assert all(m.header.frame_id == 'field' for m in markers.values())
    assert east.type == Marker.CUBE and markers[11].type == Marker.SPHERE
    # Inner faces on the field's edges: x = +-1.1 m, y = +-0.9 m.
    assert east.pose.position.x - east.scale.x / 2 == pytest.approx(1.1)
    assert west.pose.position.x + west.scale.x / 2 == pytest.approx(-1.1)
    assert north.pose.position.y - north.scale.y / 2 == pytest.approx(0.9)
    assert south.pose.position.y + south.scale.y / 2 == pytest.approx(-0.9)
    assert east.scale.y == pytest.approx(1.8) and north.scale.x > 2.2
    state = client.reset(episode=41, seed=3).state
    client.wait_for(lambda: arrays[-1].markers[4].pose.position.x == state.robot.x,
                    'the robot marker at the reset pose')


def test_a_stamped_command_drives_the_robot_as_a_plain_one(executor):
    from geometry_msgs.msg import TwistStamped
    start_sim(executor, '/t_plain', mode='lockstep')
    start_sim(executor, '/t_stamped', mode='lockstep', use_stamped_velocity=True)
    plain = Client(executor, '/t_plain')
    stamped = Client(executor, '/t_stamped', command_type=TwistStamped)

    def send_stamped(linear, angular=0.0):
        msg = TwistStamped()
        msg.header.frame_id = 'base_link'
        msg.twist.linear.x, msg.twist.angular.z = float(linear), float(angular)
        stamped.cmd.publish(msg)
    stamped.send = send_stamped
    commands = [(1.5, 2.0)] * 20 + [(0.5, -4.0)] * 20
    runs = []
    for client in (plain, stamped):
        client.wait_for_connections()
        assert client.reset(episode=42, seed=11, max_steps=40).success
        runs.append([(s.robot.x, s.robot.y, s.robot.theta)
                     for s in client.drive_lockstep(42, commands)])
    assert runs[0] == runs[1] and runs[0][-1] != runs[0][0]


def test_a_burst_of_resets_is_answered_in_full(lockstep):
    futures = [lockstep.reset_client.call_async(ResetEpisode.Request(episode=100 + k, seed=k))
               for k in range(500)]
    lockstep.wait_for(lambda: all(f.done() for f in futures), 'every answer')
    assert all(f.result().success for f in futures)


NODE_LEAK_PROBE = """
import rclpy
from fgnp_msgs.srv import ResetEpisode
from fgnp_sim.sim_node import SimNode
from rclpy.parameter import Parameter

def rss_mb():
    with open('/proc/self/status') as status:
        return next(int(line.split()[1]) for line in status if line.startswith('VmRSS')) / 1024

rclpy.init()
sim = SimNode(namespace='/leak_probe', parameter_overrides=[
    Parameter('mode', value='lockstep'), Parameter('publish_clock', value=False)])
marks = {}
for k in range(1, 2001):
    sim._on_reset(ResetEpisode.Request(episode=k, seed=k, max_steps=5),
                  ResetEpisode.Response())
    if k in (500, 2000):
        marks[k] = rss_mb()  # no collection here: the node must free what it drops
print(marks[500], marks[2000])
sim.destroy_node()
rclpy.shutdown()
"""


def test_resets_of_the_node_do_not_grow_its_memory():
    # The slow growth of the soak (issue 13): each finished episode's pymunk space waited
    # for the cycle collector's rare oldest generation, with its native memory. 1,500 resets
    # grew this probe by 7 MB before the node collected and trimmed every 25 resets, and by
    # less than 0.5 MB after. In a process of its own, so that no other test counts.
    import subprocess
    import sys
    out = subprocess.run([sys.executable, '-c', NODE_LEAK_PROBE], capture_output=True,
                         text=True, timeout=300, check=True).stdout.split()
    warm, later = float(out[0]), float(out[1])
    assert later - warm < 2.0, (warm, later)
