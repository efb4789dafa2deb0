"""`ros2 run fgnp_sim sim` as a user runs it: a client resets it, drives it, reads it."""

import signal
import time

from conftest import TIMEOUT, wait_for
from fgnp_msgs.msg import WorldState
from fgnp_msgs.srv import ResetEpisode
from geometry_msgs.msg import PoseStamped, Twist
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy


RESEND_AFTER = 5.0  # s without a reset response before the same request goes again


@pytest.fixture(scope='module')
def ros():
    rclpy.init()
    yield
    rclpy.try_shutdown()


class SimClient:
    """Reset, drive and read one simulator in a namespace, over real DDS."""

    def __init__(self, namespace):
        self.node = rclpy.create_node('system_test_client', namespace=namespace)
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.node)
        self.states = []
        self.robot_poses = []
        qos = QoSProfile(depth=2048, reliability=ReliabilityPolicy.RELIABLE)
        self.node.create_subscription(WorldState, 'world_state', self.states.append, qos)
        self.node.create_subscription(PoseStamped, 'robot/pose', self.robot_poses.append, 10)
        self.cmd = self.node.create_publisher(Twist, 'cmd_vel', 10)
        self.reset_client = self.node.create_client(ResetEpisode, 'sim/reset')

    def spin(self, timeout):
        self.executor.spin_once(timeout_sec=timeout)

    def wait(self, condition, what):
        wait_for(condition, what, spin=self.spin)

    def reset(self, episode, seed, max_steps=0):
        self.wait(self.reset_client.service_is_ready, 'sim/reset')
        self.wait(lambda: self.cmd.get_subscription_count() > 0, 'the cmd_vel subscriber')
        request = ResetEpisode.Request(episode=episode, seed=seed, max_steps=max_steps)
        deadline = time.monotonic() + TIMEOUT
        while True:
            future = self.reset_client.call_async(request)
            try:
                wait_for(future.done, 'the reset response', spin=self.spin,
                         timeout=RESEND_AFTER)
                return future.result()
            except AssertionError:
                # A DDS discovery race can lose a service's response (the server's reply
                # writer not yet matched to this client's reader: ros2/rmw_connextdds#132
                # describes it); the same reset again is harmless: it restarts the episode,
                # and `of_episode` reads the episode from its last reset on.
                self.reset_client.remove_pending_request(future)
                assert time.monotonic() < deadline, 'timed out waiting for the reset response'

    def send(self, linear, angular):
        msg = Twist()
        msg.linear.x, msg.angular.z = linear, angular
        self.cmd.publish(msg)

    def of_episode(self, episode):
        # The episode's states from its last reset (step 0) on; a topic delivers in order.
        states = [s for s in self.states if s.episode == episode]
        starts = [k for k, s in enumerate(states) if s.step == 0]
        return states[starts[-1]:] if starts else states

    def close(self):
        self.executor.remove_node(self.node)
        self.node.destroy_node()
        self.executor.shutdown()


def test_lockstep_sim_started_with_ros2_run(ros, processes):
    sim = processes.start('ros2', 'run', 'fgnp_sim', 'sim', '--ros-args',
                          '-r', '__ns:=/sys_lock', '-p', 'mode:=lockstep')
    client = SimClient('/sys_lock')
    try:
        reply = client.reset(episode=3, seed=9, max_steps=30)
        assert reply.success, reply.message
        for i in range(30):
            client.wait(lambda: len(client.of_episode(3)) > i, f'state {i}')
            client.send(1.0, 1.0)
        client.wait(lambda: len(client.of_episode(3)) == 31, 'the final state')
        states = client.of_episode(3)
        assert [s.step for s in states] == list(range(31))
        assert states[-1].done
        assert (states[-1].robot.x, states[-1].robot.y) != (states[0].robot.x, states[0].robot.y)
        client.wait(lambda: len(client.robot_poses) > 0, 'robot/pose')
        assert client.robot_poses[-1].header.frame_id == 'field'
    finally:
        client.close()
    code, _, err = processes.stop(sim, signal.SIGINT)
    assert code == 0, err
    assert 'Traceback' not in err


def test_realtime_sim_steps_by_itself_and_follows_commands(ros, processes):
    sim = processes.start('ros2', 'run', 'fgnp_sim', 'sim', '--ros-args',
                          '-r', '__ns:=/sys_rt', '-p', 'mode:=realtime')
    client = SimClient('/sys_rt')
    try:
        assert client.reset(episode=1, seed=4).success
        client.wait(lambda: len(client.of_episode(1)) > 10, 'timer steps')

        def moving():
            client.send(1.0, 0.0)
            return any(s.command.linear.x == 1.0 for s in client.of_episode(1))
        client.wait(moving, 'the command to be applied')
    finally:
        client.close()
    code, _, err = processes.stop(sim, signal.SIGTERM)
    assert code in (0, -signal.SIGTERM), err
    assert 'Traceback' not in err


@pytest.mark.parametrize('override, words', [
    ('mode:=bogus', 'mode must be one of realtime, lockstep'),
    ('substeps:=0', 'substeps'),
    ('control_period:=-1.0', 'control_period'),
])
def test_bad_parameter_at_start_up_exits_2_with_one_line(processes, override, words):
    sim = processes.start('ros2', 'run', 'fgnp_sim', 'sim', '--ros-args', '-r',
                          '__ns:=/sys_bad', '-p', override)
    _, err = sim.communicate(timeout=60)
    assert sim.returncode == 2
    assert words in err
    assert 'Traceback' not in err
