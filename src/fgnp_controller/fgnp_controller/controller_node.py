"""
The `controller` node: a GNP individual driving the simulator over ROS.

`ros2 run fgnp_controller run --genome best.json [--epsilon E] [--no-learn] [--seed S]`

Subscribes `world_state`, publishes `cmd_vel` (Twist, or TwistStamped with
`use_stamped_velocity`, as the simulator's parameter of that name): exactly one command for
each state that is not `done` (so it drives a lockstep simulator, and follows a realtime one);
a command made before the simulator's subscription is matched waits for it, so a start at the
same instant never stalls. Publishes `~/active_node` at every step. Service `~/load_genome`
swaps the genome between episodes.

Started with a genome (`--genome`) and `auto_reset` on (the default) it also plays episode
after episode on its own: when an episode is done, or when no state has come for
`idle_reset` s while `sim/reset` is there, it asks the simulator for the next episode
(`episode_steps` steps, placement seed drawn from `seed` and the episode number). Without a
start-up genome (the evolver's worker pairs), or with `auto_reset:=false` (a program that
runs the episodes itself), it never resets. The reset service is `sim/reset`: for a simulator
named otherwise (`-r __node:=field_sim`) remap it (`-r sim/reset:=field_sim/reset`); when none
answers, the node says so in one line.
"""

import argparse
import os
import sys

from fgnp_msgs.msg import ActiveNode, WorldState
from fgnp_msgs.srv import LoadGenome, ResetEpisode
from fgnp_sim.observation import observe
from fgnp_sim.parameters import Setting, world_setting
from fgnp_sim.recorder import Recorder
from fgnp_sim.ros_main import spin_node
from fgnp_sim.ros_parameters import applying_callback, declare_settings, validating_callback
from fgnp_sim.ros_qos import command_qos, world_state_publisher_qos, world_state_qos
from fgnp_sim.ros_velocity import VELOCITY_TYPES, watch_velocity_types
import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.event_handler import PublisherEventCallbacks
from rclpy.node import Node
from rclpy.parameter import Parameter
import rclpy.utilities

from . import genome as genomes
from .interpreter import MAX, Program, SAMPLE

SETTINGS = (
    Setting('genome', '', '', 'Genome JSON file run from start-up; empty: wait for '
            '~/load_genome (which swaps genomes at run time).', read_only=True),
    Setting('epsilon', 0.05, '', "Exploration rate of the start-up genome's Fuzzy-RL "
            'nodes when learning (~/load_genome gives its own).', low=0.0, high=1.0,
            read_only=True),
    Setting('learn', True, '', 'Online Fuzzy-RL learning of the start-up genome (test '
            'mode); false: greedy (~/load_genome gives its own).', read_only=True),
    Setting('seed', 0, '', 'Base seed of branch draws and exploration, per episode.',
            low=0, high=2 ** 63 - 1, integer=True),
    Setting('branch_mode', SAMPLE, '', 'sample: draw fuzzy branches; max: largest degree '
            '(a change applies to the genomes loaded after it).', choices=(SAMPLE, MAX)),
    Setting('max_angular_speed', 20.0, 'rad/s', 'Turn-rate limit of the commands (a change '
            'applies to the genomes loaded after it).', low=0.01, high=200.0),
    world_setting('field_length', 'Field length, for the wall observations.'),
    world_setting('field_width', 'Field width, for the wall observations.'),
    Setting('save_model', '', '', 'Write the online-learned Fuzzy-RL model here after '
            'every episode; empty: do not.'),
    Setting('record', '', '', 'Record the default topics of this namespace into a new '
            'rosbag2/MCAP bag here, from start-up; empty: do not.', read_only=True),
    Setting('auto_reset', True, '', 'With a start-up genome: ask sim/reset for the next '
            'episode when one is done or none runs.', read_only=True),
    Setting('episode_steps', 1000, '', 'With a start-up genome: steps of each episode it asks '
            'sim/reset for.', low=1, high=2 ** 31 - 1, integer=True),
    Setting('idle_reset', 2.0, 's', 'With a start-up genome: ask for an episode when no state '
            'has come for this long.', low=0.1, high=3600.0),
    Setting('use_stamped_velocity', False, '', 'cmd_vel is geometry_msgs/TwistStamped (as the '
            "simulator's parameter of that name), not Twist.", read_only=True),
)


def _start_key(msg):
    # A repeated step 0 is the same message; a new reset has another stamp or placement.
    return (msg.header.stamp.sec, msg.header.stamp.nanosec, msg.robot.x, msg.robot.y,
            msg.robot.theta, msg.ball.x, msg.ball.y)


class ControllerNode(Node):
    """Translate world_state into cmd_vel through a Program (the ROS-free interpreter)."""

    def __init__(self, **kwargs):
        """Declare parameters, load the start-up genome if one is given, create interfaces."""
        super().__init__('controller', **kwargs)
        self.settings = declare_settings(self, SETTINGS)
        self.add_on_set_parameters_callback(validating_callback(SETTINGS))
        self.add_post_set_parameters_callback(applying_callback(SETTINGS, self._on_change))
        self.half_length = 0.5 * self.settings['field_length']
        self.half_width = 0.5 * self.settings['field_width']
        self.program = None
        self.loaded = None  # (genome_json, learn, epsilon) of the last ~/load_genome
        self.pending_seed = None
        self.pending_episode = None
        self.episode = None
        self.episode_start = None  # what identifies the step 0 of the running episode
        self.episode_done = False  # its last state (done) answered
        self.last_step = -1
        if self.settings['genome']:
            document = genomes.load(self.settings['genome'])
            self.program = self._build(document, self.settings['learn'],
                                       self.settings['epsilon'])
        self.stamped = self.settings['use_stamped_velocity']
        command_type = VELOCITY_TYPES[self.stamped][0]
        # A command sent before the simulator's subscription is matched is lost, and a
        # lockstep simulator would wait for it for ever: until a reader is matched the
        # command waits (`held`) and goes out when one is.
        self.cmd_readers = 0
        self.held = None
        self.cmd_pub = self.create_publisher(
            command_type, 'cmd_vel', command_qos(),
            event_callbacks=PublisherEventCallbacks(matched=self._on_cmd_matched))
        self.active_pub = self.create_publisher(ActiveNode, '~/active_node', 100)
        self.create_subscription(WorldState, 'world_state', self._on_state,
                                 world_state_qos(late_join=True))
        self.create_service(LoadGenome, '~/load_genome', self._on_load_genome)
        self.reset_client = None
        if self.program is not None and self.settings['auto_reset']:
            self.reset_client = self.create_client(ResetEpisode, 'sim/reset')
            self.reset_pending = False
            self.said_no_reset = False
            # Idle time on the steady clock: with use_sim_time a stopped simulator also
            # stops /clock.
            self.steady = Clock(clock_type=ClockType.STEADY_TIME)
            self.last_state_time = self.steady.now()
            self.create_timer(0.25, self._on_idle_timer, clock=self.steady)
        self._cmd = command_type()
        self._twist = self._cmd.twist if self.stamped else self._cmd
        if self.stamped:
            self._cmd.header.frame_id = 'base_link'
        self._active = ActiveNode()
        watch_velocity_types(self, self.stamped, self.get_subscriptions_info_by_topic,
                             self.get_publishers_info_by_topic)
        self.recorder = None
        if self.settings['record']:
            if os.path.exists(self.settings['record']):
                raise ValueError(f"{self.settings['record']} exists: a bag is never "
                                 'overwritten')
            # The states it acts on and the commands it sends go into the bag from here, so
            # the bag has them from the first (a subscription of the recorder's own would be
            # matched later) and never twice.
            self.recorder = Recorder(self, self.settings['record'], fed={
                'world_state': ('fgnp_msgs/msg/WorldState', world_state_publisher_qos()),
                'cmd_vel': (VELOCITY_TYPES[self.stamped][1], command_qos())})
            self.state_topic = self.resolve_topic_name('world_state')
            self.cmd_topic = self.resolve_topic_name('cmd_vel')
        if self.program is None:
            self.get_logger().info('no genome yet: waiting for ~/load_genome')
        else:
            path = self.settings['genome']
            self.get_logger().info(f'running {path} ({len(self.program.ids)} nodes)')

    def destroy_node(self):
        """Finish the bag being recorded, then destroy the node."""
        if self.recorder is not None:
            self.recorder.close()
        super().destroy_node()

    def _on_change(self, changes):
        # seed, save_model, episode_steps and idle_reset are read where they are used.
        self.settings = dict(self.settings, **changes)
        self.half_length = 0.5 * self.settings['field_length']
        self.half_width = 0.5 * self.settings['field_width']

    def _build(self, document, learn, epsilon):
        return Program(document, learn=learn, epsilon=epsilon,
                       branch_mode=self.settings['branch_mode'],
                       max_angular_speed=self.settings['max_angular_speed'],
                       record_trace=False)

    def _on_load_genome(self, request, response):
        problem = None
        loaded = (request.genome_json, request.learn, request.epsilon)
        if not 0.0 <= request.epsilon <= 1.0:  # also false for NaN
            problem = f'epsilon must be in [0, 1], got {request.epsilon}'
        elif request.keep_learned:
            # The next episode of the same genome in test mode: what its nodes learned online
            # carries over, as it does when one Program plays episodes in process.
            program = self.program
            if program is None or loaded != self.loaded:
                problem = ('keep_learned asks to keep the loaded genome, but '
                           + ('none is loaded' if program is None else
                              "this genome_json, learn or epsilon is not the loaded one's"))
        else:
            try:
                document = genomes.loads(request.genome_json)
                program = self._build(document, request.learn, request.epsilon)
            except (genomes.GenomeError, ValueError) as error:
                problem = str(error)
        if problem:
            response.success = False
            response.message = problem
            self.get_logger().warning(f'genome refused, keeping the old one: {problem}')
            return response
        last = request.last_state
        if request.keep_learned and last.done and last.episode == self.episode and \
                not self.episode_done:
            # The last state of the episode before is on its way still (a topic, not this
            # service), or lost to a newer one: the kept Program learns from the request's
            # copy, so it learns from that state once whichever comes first.
            self.episode_done = True
            program.finish(self._observe(last))
            self._save_model()
        self.program = program
        self.loaded = loaded
        # The next episode that starts (step 0) draws from exactly this seed; states of an
        # episode that was running before the load are not answered any more. Bound to an
        # episode, only that episode's step 0 starts it: a simulator that repeats an older
        # pending state to a new subscriber cannot take the seed.
        self.pending_seed = request.seed
        self.pending_episode = request.episode if request.bind_episode else None
        self.episode = None
        response.success = True
        response.message = (f'kept the genome of {len(program.ids)} nodes and what it learned'
                            if request.keep_learned else
                            f'loaded a genome of {len(program.ids)} nodes')
        return response

    # -- episodes of a start-up genome --------------------------------------------------------

    def _on_idle_timer(self):
        idle = (self.steady.now() - self.last_state_time).nanoseconds * 1e-9
        if idle >= self.settings['idle_reset']:
            self._request_episode(0 if self.episode is None else self.episode + 1)

    def _request_episode(self, episode):
        if self.reset_pending:
            return
        if not self.reset_client.service_is_ready():
            if not self.said_no_reset:
                self.said_no_reset = True
                self.get_logger().warning(
                    f"no reset service at {self.resolve_service_name('sim/reset')}: no next "
                    'episode until one answers (a simulator named otherwise: '
                    '-r sim/reset:=<its name>/reset)')
            return
        self.said_no_reset = False
        seed = np.random.SeedSequence([self.settings['seed'], episode]).generate_state(
            1, dtype=np.uint64)[0]
        request = ResetEpisode.Request(episode=episode % 2 ** 32, seed=int(seed),
                                       max_steps=self.settings['episode_steps'])
        self.reset_pending = True
        self.last_state_time = self.steady.now()
        self.reset_client.call_async(request).add_done_callback(self._on_reset_done)

    def _on_reset_done(self, future):
        self.reset_pending = False
        response = future.result()
        if response is not None and not response.success:
            self.get_logger().warning(f'sim/reset refused: {response.message}',
                                      throttle_duration_sec=5.0)

    # -- commands ----------------------------------------------------------------------------

    def _on_cmd_matched(self, status):
        self.cmd_readers = status.current_count
        if self.cmd_readers > 0 and self.held is not None:
            held, self.held = self.held, None
            self._send(*held)

    def _send(self, linear, angular, stamp):
        self._twist.linear.x = linear
        self._twist.angular.z = angular
        if self.stamped:
            self._cmd.header.stamp = stamp
        self.cmd_pub.publish(self._cmd)
        if self.recorder is not None:
            self.recorder.feed(self.cmd_topic, self._cmd)

    # -- stepping ----------------------------------------------------------------------------

    def _on_state(self, msg):
        program = self.program
        if self.reset_client is not None:
            self.last_state_time = self.steady.now()
        if program is None:
            return
        if self.pending_episode is not None and msg.episode != self.pending_episode:
            return  # not the episode the loaded genome is for
        if msg.step == 0 or msg.episode != self.episode:
            start = _start_key(msg)
            if msg.episode == self.episode and start == self.episode_start and \
                    self.pending_seed is None:
                return  # this step 0 again (a simulator repeats it to a new subscriber)
            if msg.step != 0 and self.pending_seed is not None:
                return  # an episode from before ~/load_genome: abandoned
            self._start_episode(msg.episode)
            self.episode_start = start if msg.step == 0 else None
        elif msg.step <= self.last_step:
            return  # answered already, or a stale state
        self.last_step = msg.step
        if self.recorder is not None:
            self.recorder.feed(self.state_topic, msg)
        observation = self._observe(msg)
        if msg.done:
            self.episode_done = True
            program.finish(observation)
            self._save_model()
            if self.reset_client is not None:
                self._request_episode(msg.episode + 1)
            return
        linear, angular = program.step(observation)
        if self.cmd_readers > 0:
            self._send(linear, angular, msg.header.stamp)
        else:
            self.held = (linear, angular, msg.header.stamp)
        if not self.active_pub.get_subscription_count():
            return  # ~/active_node is for debugging and pictures: skip it when unheard
        active = self._active
        active.header = msg.header
        active.episode = msg.episode
        active.step = msg.step
        active.node_id, active.node_type = program.active_node()
        self.active_pub.publish(active)

    def _observe(self, msg):
        return observe(msg.robot.x, msg.robot.y, msg.robot.theta, msg.ball.x, msg.ball.y,
                       self.half_length, self.half_width)

    def _start_episode(self, episode):
        self.pending_episode = None
        self.episode_done = False
        if self.pending_seed is not None:
            seed, self.pending_seed = self.pending_seed, None
        else:
            seed = np.random.SeedSequence([self.settings['seed'], episode])
        self.program.reset(seed)
        self.episode = episode
        self.last_step = -1

    def _save_model(self):
        path = self.settings['save_model']
        if path and self.program is not None and self.program.learn_online:
            try:
                self.program.model.save(path)
            except OSError as error:
                # The node keeps serving; the next episode's end tries again.
                self.get_logger().error(f'cannot save the Fuzzy-RL model to {path}: '
                                        f'{error.strerror or error}')
                return
            self.get_logger().info(f'saved the learned Fuzzy-RL model to {path}')


def parse_arguments(argv):
    """Parse the command-line options (the ROS arguments are left to rclpy)."""
    parser = argparse.ArgumentParser(
        prog='ros2 run fgnp_controller run',
        description='Drive the simulator with a GNP genome.')
    parser.add_argument('--genome', help='genome JSON file (e.g. best.json)')
    parser.add_argument('--epsilon', type=float, help='exploration rate when learning, [0, 1]')
    parser.add_argument('--no-learn', action='store_true',
                        help='greedy, frozen Fuzzy-RL nodes (as during evolution)')
    parser.add_argument('--seed', type=int, help='base seed of branch draws and exploration')
    parser.add_argument('--save-model', help='write the online-learned model here')
    parser.add_argument('--record', metavar='DIR',
                        help='record world_state, cmd_vel, poses, active_node and /clock '
                        'of this namespace into a new bag')
    return parser.parse_args(argv)


def main(args=None):
    """Run the controller node until shut down."""
    argv = sys.argv if args is None else args
    options = parse_arguments(rclpy.utilities.remove_ros_args(argv)[1:])
    overrides = []
    if options.genome is not None:
        overrides.append(Parameter('genome', value=options.genome))
    if options.epsilon is not None:
        overrides.append(Parameter('epsilon', value=float(options.epsilon)))
    if options.no_learn:
        overrides.append(Parameter('learn', value=False))
    if options.seed is not None:
        overrides.append(Parameter('seed', value=options.seed))
    if options.save_model is not None:
        overrides.append(Parameter('save_model', value=options.save_model))
    if options.record is not None:
        overrides.append(Parameter('record', value=options.record))
    return spin_node(lambda: ControllerNode(parameter_overrides=overrides), argv)


if __name__ == '__main__':
    sys.exit(main())
