"""
The `ros` backend: episodes over services on simulator/controller worker pairs.

Each episode plays on a pair in a namespace (`/fgnp_w0`, `/fgnp_w1`, ...):
`controller/load_genome` (the genome, the episode's controller seed, greedy), then `sim/reset`
(the episode's world seed, lockstep); the simulator publishes `world_state`, the controller
answers each state with one `cmd_vel`, and the evaluator collects the same `world_state`
stream and scores it with the same Algorithm 1 function as every backend. Learning online (the
test mode), one pair plays all of a genome's episodes in order and the controller keeps what
the genome learned (`keep_learned`), as one Program does in the local backend. A missing step (a
gap), a pair that stops stepping for `stall_timeout` in the middle of an episode, or no
progress within `episode_timeout` re-runs the episode (on another pair when there is one) and
is counted. The pairs are spawned (`ros2 run` processes this evaluator owns) or found running;
either way their field must be the one the evolution scores against. A spawned pair that dies
or does not answer while it starts is started again (START_ATTEMPTS times at most), as one
that dies or stalls mid-run is.
"""

from dataclasses import fields
import json
import os
import re
import signal
import subprocess
import time

from fgnp_msgs.msg import WorldState
from fgnp_msgs.srv import LoadGenome, ResetEpisode
from fgnp_sim.parameters import WorldConfig
from fgnp_sim.ros_main import fast_executor
from fgnp_sim.ros_qos import world_state_qos
from fgnp_sim.ros_world_state import state_row
from fgnp_sim.world import World
from rcl_interfaces.srv import GetParameters
from rclpy.executors import ExternalShutdownException
from rclpy.parameter import parameter_value_to_python

from . import BackendError, Evaluator
from ..fitness import mean_score, score_episode
from ..settings import RosSettings
from ..signals import check_interrupt, deferred

WORKER_PREFIX = 'fgnp_w'
START_TIMEOUT = 10.0  # s from the reset's reply to the step-0 state before a re-run
START_ATTEMPTS = 3  # starts of a spawned pair before the run gives up on it
_EPISODE_LIMIT = 2 ** 32


FIELD_SIZE = ('field_length', 'field_width')  # what the controller needs of the world


_WORLD_TYPES = {item.name: item.type for item in fields(WorldConfig)}


def _parameter_text(name, value):
    # A ROS parameter on the command line is YAML: booleans in lower case, and a float
    # setting written as a float (an integer there would be refused as the wrong type).
    if isinstance(value, bool):
        return str(value).lower()
    if _WORLD_TYPES.get(name) in (float, 'float'):
        return repr(float(value))
    return str(value)


class WorkerPair:
    """One simulator and controller in a namespace, playing one episode at a time."""

    IDLE, LOADING, RESETTING, RUNNING = range(4)

    def __init__(self, node, namespace):
        """Create the clients and the world_state subscription of the pair."""
        self.node = node
        self.namespace = namespace
        self.load_client = node.create_client(LoadGenome, f'{namespace}/controller/load_genome')
        self.reset_client = node.create_client(ResetEpisode, f'{namespace}/sim/reset')
        self.subscription = node.create_subscription(
            WorldState, f'{namespace}/world_state', lambda msg: self.receive(msg),
            world_state_qos())
        self.phase = self.IDLE
        self.job = None
        self.episode_id = None
        self.rows = []
        self.problem = None
        self.finished = False
        self.last_state = None  # the last WorldState of the last finished episode
        self.last_progress = time.monotonic()
        self.failures = 0

    def ready(self):
        """
        Tell whether the pair can play: services up, and sim and controller connected.

        Services alone are not enough: a reset before the controller's world_state
        subscription matches the simulator would lose the step-0 state and stall lockstep.
        """
        node, ns = self.node, self.namespace
        return (self.load_client.service_is_ready() and self.reset_client.service_is_ready()
                and node.count_subscribers(f'{ns}/world_state') >= 2
                and node.count_publishers(f'{ns}/cmd_vel') >= 1)

    def start(self, job, episode_id, genome_json):
        """
        Begin the job's next episode: load the genome, then reset (continued in callbacks).

        After the job's first episode the controller keeps the genome and what it learned.
        """
        self.job, self.episode_id = job, episode_id
        self.rows, self.problem, self.finished = [], None, False
        self.phase = self.LOADING
        self.last_progress = time.monotonic()
        request = LoadGenome.Request(genome_json=genome_json, seed=job.episode.controller_seed,
                                     learn=job.learn, epsilon=job.epsilon, bind_episode=True,
                                     episode=episode_id, keep_learned=job.position > 0)
        if job.position > 0:
            request.last_state = self.last_state  # the episode before's, for its last lesson
        self.load_client.call_async(request).add_done_callback(self._loaded)

    def _loaded(self, future):
        if self.phase != self.LOADING:
            return
        reply = future.result()
        if reply is None or not reply.success:
            self.problem = f'load_genome failed: {reply.message if reply else "no reply"}'
            return
        self.phase = self.RESETTING
        self.last_progress = time.monotonic()
        request = ResetEpisode.Request(episode=self.episode_id,
                                       seed=self.job.episode.world_seed,
                                       max_steps=self.job.episode.steps)
        self.reset_client.call_async(request).add_done_callback(self._reset)

    def _reset(self, future):
        if self.phase != self.RESETTING:
            return
        reply = future.result()
        if reply is None or not reply.success:
            self.problem = f'reset failed: {reply.message if reply else "no reply"}'
            return
        self.phase = self.RUNNING
        self.last_progress = time.monotonic()

    def receive(self, msg):
        """Collect a state of the running episode; detect gaps and the end."""
        if self.episode_id is None or msg.episode != self.episode_id or self.finished:
            return
        expected = len(self.rows)
        if msg.step < expected:
            return  # a duplicate
        if msg.step != expected:
            self.problem = f'gap: step {msg.step} arrived after step {expected - 1}'
            return
        self.rows.append(state_row(msg))
        self.last_progress = time.monotonic()
        if msg.done or msg.step >= self.job.episode.steps:
            self.finished = True
            self.last_state = msg

    def release(self):
        """Forget the job (after it finished or failed)."""
        self.phase = self.IDLE
        self.job = None
        self.episode_id = None

    def destroy(self):
        """Remove the pair's ROS entities from the node."""
        self.node.destroy_client(self.load_client)
        self.node.destroy_client(self.reset_client)
        self.node.destroy_subscription(self.subscription)


class _Job:
    """
    Episodes of one genome that one pair plays in order, with one Program.

    Frozen, each episode is a job of its own (the pairs share a genome's episodes). Learning
    online (the test mode), a job is all of the genome's episodes, so what its nodes learn
    carries from one to the next as in the local backend; a failure replays them all.
    """

    def __init__(self, genome_index, episodes, learn, epsilon):
        self.genome_index = genome_index
        self.episodes = episodes  # [(index, Episode)]
        self.position = 0
        self.learn = learn
        self.epsilon = epsilon
        self.reruns = 0

    @property
    def episode_index(self):
        return self.episodes[self.position][0]

    @property
    def episode(self):
        return self.episodes[self.position][1]


class RosEvaluator(Evaluator):
    """Episodes over services on worker pairs; fitness from the world_state stream."""

    def __init__(self, node, workers=RosSettings.workers, spawn=False,
                 episode_timeout=RosSettings.episode_timeout,
                 max_reruns=RosSettings.max_reruns, prefix=WORKER_PREFIX,
                 discovery_timeout=60.0, logger=None, world=None,
                 stall_timeout=RosSettings.stall_timeout):
        """
        Spawn `workers` pairs (spawn=True), or find the running `/<prefix>K` pairs.

        Time-outs in s: `discovery_timeout` for a pair to start and answer, `stall_timeout`
        between two steps of an episode, `episode_timeout` for any progress at all.

        `world`: the run's WorldConfig values (the config's `world`; empty: the defaults).
        Spawned pairs are started with them; every pair's simulator and controller are
        asked for theirs, and a pair that runs another world is refused (BackendError).
        """
        self.world_values = dict(world or {})
        self.world_config = WorldConfig.from_mapping(self.world_values)
        self.node = node
        self.executor = fast_executor(context=node.context)
        self.executor.add_node(node)
        self.episode_timeout = episode_timeout
        self.stall_timeout = stall_timeout
        self.max_reruns = max_reruns
        self.prefix = prefix
        self.children = {}
        self.reruns = 0
        self.next_episode = int.from_bytes(os.urandom(3), 'big')  # ids differ between runs
        self.world = World(self.world_config)  # the geometry the episodes are scored in
        self.logger = logger or node.get_logger()
        self.pairs = []
        try:
            if spawn:
                namespaces = [f'/{prefix}{k}' for k in range(workers)]
                for namespace in namespaces:
                    self.children[namespace] = self._spawn(namespace)
                self.pairs = [WorkerPair(node, ns) for ns in namespaces]
                self._start_spawned(discovery_timeout)
            else:
                namespaces = self._discover(workers, discovery_timeout)
                self.pairs = [WorkerPair(node, ns) for ns in namespaces]
                self._wait(lambda: all(p.ready() for p in self.pairs), discovery_timeout,
                           'the worker pairs to answer')
                for pair in self.pairs:
                    self._check_world(pair.namespace, discovery_timeout)
        except BaseException:
            # Interrupted (or failed) while the pairs start: nobody else holds the handles.
            self.close()
            self._raise_if_interrupted()
            raise

    def _raise_if_interrupted(self):
        # rclpy's own SIGINT/SIGTERM handler shuts the context down first, and the next
        # rclpy call fails with whatever error it meets: that is an interruption.
        if not self.node.context.ok():
            raise KeyboardInterrupt from None

    def _spin(self, timeout):
        try:
            with deferred():
                self.executor.spin_once(timeout_sec=timeout)
        except ExternalShutdownException:
            raise KeyboardInterrupt from None  # rclpy's own handler took SIGINT or SIGTERM
        check_interrupt()

    # -- worker pairs ----------------------------------------------------------------------

    def _parameters(self, node_path, names, timeout):
        client = self.node.create_client(GetParameters, f'{node_path}/get_parameters')
        try:
            self._wait(client.service_is_ready, timeout, f'{node_path}/get_parameters')
            future = client.call_async(GetParameters.Request(names=list(names)))
            self._wait(future.done, timeout, f'the parameters of {node_path}')
            values = future.result().values
        finally:
            self.node.destroy_client(client)
        return {name: parameter_value_to_python(value) for name, value in zip(names, values)}

    def _check_world(self, namespace, timeout):
        """Refuse a pair whose simulator or controller runs another field than the run."""
        wanted = self.world_config.as_dict()
        sim = self._parameters(f'{namespace}/sim', list(wanted), timeout)
        controller = self._parameters(f'{namespace}/controller', FIELD_SIZE, timeout)
        differences = [f'{name} {sim[name]!r} (the run: {wanted[name]!r})'
                       for name in wanted if sim[name] != wanted[name]]
        differences += [f'controller {name} {controller[name]!r} (the run: {wanted[name]!r})'
                        for name in FIELD_SIZE if controller[name] != wanted[name]]
        if differences:
            raise BackendError(f'worker pair {namespace} runs another world: '
                               f"{', '.join(differences)}; start its simulator and "
                               "controller with the run's `world` values")

    def _spawn(self, namespace):
        common = ['--ros-args', '-r', f'__ns:={namespace}', '--log-level', 'warn']
        world = [f'{name}:={_parameter_text(name, value)}'
                 for name, value in sorted(self.world_values.items())]
        field = [item for item in world if item.split(':=')[0] in FIELD_SIZE]
        # A SIGTERM between a fork and the handle it returns would lose that child: it is
        # held here and taken by the next _spin, once the caller keeps the handles.
        with deferred():
            sim = subprocess.Popen(['ros2', 'run', 'fgnp_sim', 'sim'] + common +
                                   ['-p', 'mode:=lockstep', '-p', 'publish_clock:=false'] +
                                   [text for item in world for text in ('-p', item)],
                                   start_new_session=True)
            controller = subprocess.Popen(['ros2', 'run', 'fgnp_controller', 'run',
                                           '--no-learn'] + common +
                                          [text for item in field for text in ('-p', item)],
                                          start_new_session=True)
        return [sim, controller]

    def _start_spawned(self, timeout):
        """Wait for the spawned pairs to answer; start again one that dies or hangs."""
        attempts = {pair.namespace: 1 for pair in self.pairs}
        started = {pair.namespace: time.monotonic() for pair in self.pairs}
        waiting = {pair.namespace for pair in self.pairs}
        while waiting:
            for pair in [p for p in self.pairs if p.namespace in waiting]:
                namespace = pair.namespace
                dead = any(child.poll() is not None for child in self.children[namespace])
                late = time.monotonic() - started[namespace] > timeout
                if not (dead or late) and pair.ready():
                    try:
                        self._check_world(namespace, timeout)
                        waiting.discard(namespace)
                        continue
                    except RuntimeError:  # it stopped answering halfway: as a dead one
                        dead = True
                if not (dead or late):
                    continue
                what = 'died' if dead else f'did not answer within {timeout:.0f} s'
                if attempts[namespace] >= START_ATTEMPTS:
                    raise BackendError(f'worker pair {namespace} {what} while starting, '
                                       f'{attempts[namespace]} times: see its output above')
                attempts[namespace] += 1
                self.logger.warning(f'worker pair {namespace} {what} while starting: '
                                    'starting it again')
                self._replace_pair(pair)
                started[namespace] = time.monotonic()
            self._spin(0.05)

    def _discover(self, workers, timeout):
        pattern = re.compile(rf'^/{re.escape(self.prefix)}\d+$')
        found = []

        def enough():
            names = self.node.get_node_names_and_namespaces()
            sims = {ns for name, ns in names if name == 'sim' and pattern.match(ns)}
            controllers = {ns for name, ns in names if name == 'controller' and
                           pattern.match(ns)}
            found[:] = sorted(sims & controllers, key=lambda ns: int(ns[len(self.prefix) + 1:]))
            return len(found) >= workers
        self._wait(enough, timeout, f'{workers} worker pairs /{self.prefix}K on the domain')
        return found[:workers]

    def _wait(self, condition, timeout, what):
        deadline = time.monotonic() + timeout
        while not condition():
            if time.monotonic() > deadline:
                raise RuntimeError(f'timed out after {timeout:.0f} s waiting for {what}')
            self._spin(0.05)

    def _replace_pair(self, pair):
        """Respawn a pair this evaluator started; drop a pair that someone else runs."""
        index = self.pairs.index(pair)
        pair.destroy()
        if pair.namespace in self.children:
            self._stop(self.children.pop(pair.namespace))
            self.children[pair.namespace] = self._spawn(pair.namespace)
            self.pairs[index] = WorkerPair(self.node, pair.namespace)
            self.logger.warning(f'respawned worker pair {pair.namespace}')
        else:
            del self.pairs[index]
            self.logger.warning(f'worker pair {pair.namespace} stopped answering; '
                                f'{len(self.pairs)} left')
            if not self.pairs:
                raise RuntimeError('no worker pair is left')

    # -- evaluation ------------------------------------------------------------------------

    def evaluate(self, genomes, episodes, settings):
        """Play every (genome, episode) on the pairs; return each genome's mean score."""
        try:
            return self._evaluate(genomes, episodes, settings)
        except Exception:
            self._raise_if_interrupted()
            raise

    def _evaluate(self, genomes, episodes, settings):
        if WorldConfig.from_mapping(settings.world) != self.world_config:
            raise BackendError('the settings ask for another world than the worker pairs '
                               'run: give the ros backend the same `world` values')
        texts = [json.dumps(genome) for genome in genomes]
        numbered = list(enumerate(episodes))
        batches = [numbered] if settings.learn else [[item] for item in numbered]
        queue = [_Job(g, batch, settings.learn, settings.epsilon)
                 for g in range(len(genomes)) for batch in batches]
        queue.reverse()  # pop() from the end takes them in order
        results = {}
        total = len(genomes) * len(episodes)
        while len(results) < total:
            for pair in list(self.pairs):
                if pair.phase == WorkerPair.IDLE:
                    if queue and pair.ready():
                        job = queue.pop()
                        pair.start(job, self._episode_id(), texts[job.genome_index])
                    continue
                idle = time.monotonic() - pair.last_progress
                stalled = idle > self.episode_timeout
                if pair.rows and idle > self.stall_timeout:
                    # Steps come every millisecond or so (the states may come before the
                    # reset's reply): a pair silent this long in the middle of an episode is
                    # frozen or gone; its episode goes elsewhere and the pair is replaced.
                    pair.problem = f'no step for {self.stall_timeout:.0f} s in an episode'
                    stalled = True
                elif not pair.rows and idle > START_TIMEOUT:
                    if pair.phase == WorkerPair.RUNNING:
                        pair.problem = f'no step-0 state {START_TIMEOUT:.0f} s after the reset'
                    else:  # a load_genome or reset that a frozen node never answers
                        asked = 'load_genome' if pair.phase == WorkerPair.LOADING else 'reset'
                        pair.problem = f'no answer to {asked} in {START_TIMEOUT:.0f} s'
                        stalled = True

                if pair.finished:
                    job = pair.job
                    results[(job.genome_index, job.episode_index)] = score_episode(
                        pair.rows, settings.fitness, self.world.half_length,
                        self.world.half_width)
                    pair.failures = 0
                    job.position += 1
                    if job.position < len(job.episodes):
                        pair.start(job, self._episode_id(), texts[job.genome_index])
                    else:
                        pair.release()
                elif pair.problem or stalled:
                    job = pair.job
                    reason = pair.problem or f'no progress for {self.episode_timeout:.0f} s'
                    self._rerun(job, queue, reason, pair.namespace)
                    pair.release()
                    pair.failures += 1
                    if stalled or pair.failures >= 3:
                        self._replace_pair(pair)
            self._spin(0.01)
        return [mean_score([results[(g, e)] for e in range(len(episodes))])
                for g in range(len(genomes))]

    def _episode_id(self):
        self.next_episode = (self.next_episode + 1) % _EPISODE_LIMIT
        return self.next_episode

    def _rerun(self, job, queue, reason, namespace):
        job.position = 0  # a job learning online starts again from a fresh Program
        job.reruns += 1
        self.reruns += 1
        if job.reruns > self.max_reruns:
            what = "a genome's episodes (learning online)" if job.learn else 'an episode'
            raise RuntimeError(f'{what} failed {job.reruns} times, last on {namespace}: '
                               f'{reason}')
        self.logger.warning(f're-running an episode ({reason}, on {namespace})')
        queue.append(job)

    # -- shutdown --------------------------------------------------------------------------

    @staticmethod
    def _stop(children):
        # SIGTERM, not SIGINT: a child still starting Python ends silently on it (SIGINT
        # there prints a fatal error), and a running node exits cleanly on either.
        for child in children:
            if child.poll() is None:
                # Its own process group (`ros2 run` and the node it starts), continued too:
                # a frozen (SIGSTOPped) pair then acts on the SIGTERM at once.
                for sig in (signal.SIGTERM, signal.SIGCONT):
                    try:
                        os.killpg(child.pid, sig)
                    except ProcessLookupError:
                        pass
        for child in children:
            try:
                child.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(child.pid, signal.SIGKILL)
                child.wait()

    def spawned_processes(self):
        """Return {namespace: (simulator, controller) Popen} of the pairs this evaluator runs."""
        return dict(self.children)

    def close(self):
        """Stop the pairs this evaluator spawned (by their process handles)."""
        for pair in self.pairs:
            pair.destroy()
        self.pairs = []
        for children in self.children.values():
            self._stop(children)
        self.children = {}
        self.executor.remove_node(self.node)
        self.executor.shutdown()
