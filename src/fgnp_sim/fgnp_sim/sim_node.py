"""
The `sim` node: the field simulator on ROS topics and services.

Publishes (relative names, so a namespace makes an independent simulator):
  world_state  fgnp_msgs/WorldState, reliable, transient local depth 1 (a late joiner that asks
               for it gets the pending state; nothing is ever sent twice)
  robot/pose, ball/pose  geometry_msgs/PoseStamped in frame `field`
  odom         nav_msgs/Odometry, `field` -> `base_link`
  tf           tf2_msgs/TFMessage: `field` -> `base_link` (odom's pose) and `field` -> `ball`
               (relative, as odom: a namespaced simulator has its own tree, as Nav2's robots)
  /clock       rosgraph_msgs/Clock, the simulation time: by default only a simulator in the
               root namespace publishes it (publish_clock), so side by side time never goes back
Subscribes: cmd_vel (geometry_msgs/Twist). Service: ~/reset (fgnp_msgs/ResetEpisode).
"""

import math
import sys

from fgnp_msgs.msg import WorldState
from fgnp_msgs.srv import ResetEpisode
from geometry_msgs.msg import PoseStamped, Twist, TwistStamped
from nav_msgs.msg import Odometry
from rclpy.clock import Clock as RosClock, ClockType
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from .heap import release_free_memory
from .parameters import node_settings, WORLD_SETTINGS, WorldConfig
from .ros_main import spin_node
from .ros_parameters import applying_callback, declare_settings, validating_callback
from .ros_qos import clock_qos, command_qos, latched_qos, tf_qos, world_state_publisher_qos
from .ros_velocity import watch_velocity_types
from .ros_views import (field_markers, fill_odometry, fill_transforms, move_markers, odometry,
                        transforms)
from .ros_world_state import fill_world_state
from .world import Pose, ResetError, World

FRAME_ID = 'field'
RESET_QUEUE = 4096  # sim/reset requests waiting to be served
PUBLISHER_CHECK_EVERY = 100  # lockstep commands between two looks for extra cmd_vel publishers
RELEASE_EVERY = 25  # resets between two collections (a collection costs milliseconds)


def _fill_pose(msg, stamp, x, y, theta):
    msg.header.stamp = stamp
    msg.pose.position.x = x
    msg.pose.position.y = y
    msg.pose.orientation.z = math.sin(0.5 * theta)
    msg.pose.orientation.w = math.cos(0.5 * theta)


class SimNode(Node):
    """Translate between ROS and the `World` core; lockstep or realtime."""

    def __init__(self, **kwargs):
        """Declare parameters, start the first episode, create the interfaces."""
        super().__init__('sim', **kwargs)
        settings = WORLD_SETTINGS + node_settings(self.get_namespace())
        self.settings = declare_settings(self, settings)
        self.add_on_set_parameters_callback(validating_callback(settings, self._check_change))
        self.add_post_set_parameters_callback(applying_callback(settings, self._apply_change))
        self.world = World(WorldConfig.from_mapping(self.settings))
        self.world_config_dirty = False
        self.resets = 0
        self.period_ns = round(self.world.config.control_period * 1e9)
        # Simulation time runs on across episodes, so /clock never goes backwards.
        self.clock_ns = 0
        self.episode_start_ns = 0

        # In lockstep the simulator waits for a command per state: a controller that joins
        # after a state was published gets it as a late joiner (transient local, depth 1).
        self.state_pub = self.create_publisher(WorldState, 'world_state',
                                               world_state_publisher_qos())
        self.robot_pub = self.create_publisher(PoseStamped, 'robot/pose', 10)
        self.ball_pub = self.create_publisher(PoseStamped, 'ball/pose', 10)
        self.clock_pub = None  # created when publish_clock is first true: one owner shows
        # The simulator is the source of /clock: its own loop and watchdog run on steady
        # time, whatever use_sim_time says (on the ROS clock they would wait for themselves).
        self.steady = RosClock(clock_type=ClockType.STEADY_TIME)
        self.odom_pub = self.create_publisher(Odometry, 'odom', 10)
        self.tf_pub = self.create_publisher(TFMessage, 'tf', tf_qos())
        self.markers_pub = self.create_publisher(MarkerArray, 'field/markers', latched_qos())
        stamped = self.settings['use_stamped_velocity']
        if stamped:
            self.create_subscription(TwistStamped, 'cmd_vel',
                                     lambda msg: self._on_command(msg.twist), command_qos())
        else:
            self.create_subscription(Twist, 'cmd_vel', self._on_command, command_qos())
        # A controller speaking the other type reaches nothing, silently: say it.
        watch_velocity_types(self, stamped, self.get_publishers_info_by_topic)
        # Requests queue up to RESET_QUEUE deep (the default 10 dropped a burst silently).
        self.create_service(ResetEpisode, '~/reset', self._on_reset,
                            qos_profile=QoSProfile(depth=RESET_QUEUE,
                                                   reliability=ReliabilityPolicy.RELIABLE))
        self._state_msg = WorldState()
        self._state_msg.header.frame_id = FRAME_ID
        self._robot_msg = PoseStamped()
        self._robot_msg.header.frame_id = FRAME_ID
        self._ball_msg = PoseStamped()
        self._ball_msg.header.frame_id = FRAME_ID
        self._clock_msg = Clock()
        self._odom_msg = odometry(FRAME_ID)
        self._tf_msg = transforms(FRAME_ID)
        self._markers = field_markers(FRAME_ID, self.world.config)

        self.latest_command = (0.0, 0.0)
        self.last_command_ns = None
        self.commands_seen = 0
        self.timer = None
        self.world.reset(seed=self.settings['seed'], max_steps=self.settings['max_steps'])
        self._apply_mode(self.settings['mode'])
        self._publish(self.world.last_state)
        self._publish_markers(self.world.last_state)
        config = self.world.config
        mode = self.settings['mode']
        self.get_logger().info(
            f'simulating a {config.field_length} m x {config.field_width} m field in {mode} '
            f'mode, control period {config.control_period:.4f} s')
        if not self.settings['publish_clock']:
            self.get_logger().info(
                f'not publishing /clock (namespace {self.get_namespace()}): of several '
                'simulators side by side, the one started with publish_clock:=true owns it')

    # -- parameters ------------------------------------------------------------------------

    def _check_change(self, changes):
        try:
            WorldConfig.from_mapping(dict(self.settings, **changes))
        except ValueError as error:
            return str(error)
        return None

    def _apply_change(self, changes):
        self.settings = dict(self.settings, **changes)
        if any(name in WorldConfig.__dataclass_fields__ for name in changes):
            self.world_config_dirty = True  # applied at the next reset
        if 'mode' in changes:
            self._apply_mode(changes['mode'])
        if changes.get('publish_clock') is False and self.clock_pub is not None:
            self.destroy_publisher(self.clock_pub)  # no longer an owner of /clock
            self.clock_pub = None

    def _apply_mode(self, mode):
        if self.timer is not None:
            self.destroy_timer(self.timer)
            self.timer = None
        if mode == 'realtime':
            self.timer = self.create_timer(self.world.config.control_period, self._on_timer,
                                           clock=self.steady)

    # -- stepping --------------------------------------------------------------------------

    def _on_command(self, msg):
        command = (msg.linear.x, msg.angular.z)
        if self.settings['mode'] == 'lockstep':
            self.commands_seen += 1
            if self.commands_seen % PUBLISHER_CHECK_EVERY == 1 and \
                    self.count_publishers('cmd_vel') > 1:
                # Each command advances one step: two controllers would advance two a state.
                self.get_logger().warning(
                    f"{self.count_publishers('cmd_vel')} publishers on cmd_vel in lockstep: "
                    'every command advances a step, so the episode runs faster than any '
                    'one of them answers', throttle_duration_sec=10.0)
            if not self.world.done:
                self._step(*command)
        else:
            self.latest_command = command
            self.last_command_ns = self.steady.now().nanoseconds

    def _on_timer(self):
        if self.world.done:
            return
        now = self.steady.now().nanoseconds
        timeout_ns = self.settings['command_timeout'] * 1e9
        if self.last_command_ns is None or now - self.last_command_ns > timeout_ns:
            self.latest_command = (0.0, 0.0)  # no command for a while: stop the robot
        self._step(*self.latest_command)

    def _step(self, linear, angular):
        state, problem = self.world.step(linear, angular)
        if problem:
            self.get_logger().warning(problem, throttle_duration_sec=1.0)
        self.clock_ns += self.period_ns
        self._publish(state)

    def _publish(self, state):
        self._state_msg = fill_world_state(self._state_msg, state, self.clock_ns)
        self.state_pub.publish(self._state_msg)
        stamp = self._state_msg.header.stamp
        # The pose topics are for viewers: no work for them while nobody listens.
        if self.robot_pub.get_subscription_count():
            _fill_pose(self._robot_msg, stamp, state.robot_x, state.robot_y, state.robot_theta)
            self.robot_pub.publish(self._robot_msg)
        if self.ball_pub.get_subscription_count():
            _fill_pose(self._ball_msg, stamp, state.ball_x, state.ball_y, 0.0)
            self.ball_pub.publish(self._ball_msg)
        if self.odom_pub.get_subscription_count():
            self.odom_pub.publish(fill_odometry(self._odom_msg, state, stamp))
        if self.tf_pub.get_subscription_count():
            self.tf_pub.publish(fill_transforms(self._tf_msg, state, stamp))
        if self.markers_pub.get_subscription_count():
            self.markers_pub.publish(move_markers(self._markers, state, stamp))
        if self.settings['publish_clock'] and self.clock_ns > 0:
            # Time 0 means "not set yet" to a node on sim time: the first tick is step 1.
            if self.clock_pub is None:
                self.clock_pub = self.create_publisher(Clock, '/clock', clock_qos())
            self._clock_msg.clock = stamp
            self.clock_pub.publish(self._clock_msg)

    # -- reset -----------------------------------------------------------------------------

    def _on_reset(self, request, response):
        # A world with changed parameters is built aside and replaces the running one only
        # when its reset succeeds: a refused reset leaves the node exactly as it was.
        world = self.world
        if self.world_config_dirty:
            try:
                world = World(WorldConfig.from_mapping(self.settings))
            except ValueError as error:
                return self._refuse(response, str(error))
        poses = {}
        if request.use_poses:
            poses = {'robot': Pose(request.robot.x, request.robot.y, request.robot.theta),
                     'ball': Pose(request.ball.x, request.ball.y)}
        try:
            state = world.reset(seed=request.seed, episode=request.episode,
                                max_steps=request.max_steps, **poses)
        except ResetError as error:
            return self._refuse(response, str(error))
        if world is not self.world:
            self.world = world
            self.period_ns = round(world.config.control_period * 1e9)
            self.world_config_dirty = False
            self._apply_mode(self.settings['mode'])
            self._markers = field_markers(FRAME_ID, world.config)
        self.latest_command = (0.0, 0.0)
        self.last_command_ns = None
        # The new episode's first state is one period after the last one published: stamps
        # (and /clock) strictly increase, so no instant has two poses.
        self.clock_ns += self.period_ns
        self._publish(state)
        self._publish_markers(state)  # latched: a viewer that joins later gets this field
        self.resets += 1
        if self.resets % RELEASE_EVERY == 0:
            release_free_memory()  # the finished episodes' spaces: see fgnp_sim.heap
        response.success = True
        response.message = f'episode {request.episode} started'
        response.state = fill_world_state(WorldState(), state, self.clock_ns)
        response.state.header.frame_id = FRAME_ID
        return response

    def _publish_markers(self, state):
        self.markers_pub.publish(move_markers(self._markers, state,
                                              self._state_msg.header.stamp))

    def _refuse(self, response, reason):
        response.success = False
        response.message = reason
        self.get_logger().warning(f'reset refused: {reason}')
        return response


def main(args=None):
    """Run the sim node until shut down."""
    return spin_node(SimNode, args)


if __name__ == '__main__':
    sys.exit(main())
