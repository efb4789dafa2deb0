"""Faults: killed worker pairs, a killed evolver, signals, a lost cluster worker."""

import contextlib
import csv
import json
import os
import random
import signal
import subprocess
import sys
import time

from conftest import interrupt_when, reclaim_shared_memory, SHM, wait_for
from fgnp_evolver.evaluation import episodes_for, EvaluationSettings, TRAIN_STREAM
from fgnp_evolver.evaluation.local import LocalEvaluator
import pytest
import rclpy
from test_evolver_backends import sample_genomes

EPISODES = episodes_for(9, TRAIN_STREAM, 0, 2, 200)
SETTINGS = EvaluationSettings()


@pytest.fixture(scope='module')
def local_scores():
    with LocalEvaluator(1) as evaluator:
        return evaluator.evaluate(sample_genomes(2), EPISODES, SETTINGS)


@contextlib.contextmanager
def evolver_node(namespace):
    """Yield an EvolverNode in a context of its own; destroy both after."""
    from fgnp_evolver.evolver_node import EvolverNode
    context = rclpy.Context()
    rclpy.init(context=context)
    node = EvolverNode(namespace=namespace, context=context)
    try:
        yield node
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def assert_equal_to_local(scores, local_scores):
    for ros, local in zip(scores, local_scores):
        assert ros.fitness == pytest.approx(local.fitness, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize('victim', [0, 1], ids=['simulator', 'controller'])
def test_a_worker_killed_mid_episode_is_noticed_respawned_and_the_result_unchanged(
        victim, local_scores):
    from fgnp_evolver.evaluation.ros import RosEvaluator
    with evolver_node('/t_fault') as node:
        _kill_mid_episode(RosEvaluator(node, workers=2, spawn=True, episode_timeout=5.0,
                                       prefix='fgnp_tf'), victim, local_scores)


def _kill_mid_episode(evaluator, victim, local_scores):
    try:
        pair = evaluator.pairs[0]
        doomed = evaluator.spawned_processes()[pair.namespace][victim]
        original = pair._loaded

        def kill_as_the_episode_starts(future):
            # Right after the reset is asked for: the episode cannot end on this pair (a
            # kill at step 50 of what the evolver had seen came, on a busy machine, after
            # the simulator had played all 120 steps).
            original(future)
            if doomed.poll() is None:
                doomed.send_signal(signal.SIGKILL)
        pair._loaded = kill_as_the_episode_starts
        scores = evaluator.evaluate(sample_genomes(2), EPISODES, SETTINGS)
        assert doomed.poll() == -signal.SIGKILL
        assert evaluator.reruns >= 1
        assert evaluator.spawned_processes()[pair.namespace][victim] is not doomed  # respawned
        assert_equal_to_local(scores, local_scores)
    finally:
        evaluator.close()


def test_a_worker_killed_while_the_pairs_start_is_started_again(local_scores):
    from fgnp_evolver.evaluation.ros import RosEvaluator
    spawn, killed = RosEvaluator._spawn, []

    def spawn_then_kill_the_first_simulator(self, namespace):
        children = spawn(self, namespace)
        if not killed:  # at once: before it could answer, whatever the machine's speed
            killed.append(children[0])
            os.killpg(children[0].pid, signal.SIGKILL)
        return children
    RosEvaluator._spawn = spawn_then_kill_the_first_simulator
    try:
        with evolver_node('/t_start_fault') as node:
            evaluator = RosEvaluator(node, workers=2, spawn=True, prefix='fgnp_ts')
            try:
                assert killed[0].poll() is not None  # it did die while starting
                first = evaluator.spawned_processes()[evaluator.pairs[0].namespace][0]
                assert first is not killed[0]  # and was started again
                assert_equal_to_local(
                    evaluator.evaluate(sample_genomes(2), EPISODES, SETTINGS), local_scores)
            finally:
                evaluator.close()
    finally:
        RosEvaluator._spawn = spawn


def test_a_worker_frozen_mid_episode_has_its_episode_moved(local_scores):
    from fgnp_evolver.evaluation.ros import RosEvaluator, WorkerPair
    receive, frozen, running = WorkerPair.receive, [], {}

    def freeze_in_the_middle(self, msg):
        receive(self, msg)
        if self.namespace == '/fgnp_tz0' and msg.step == 20 and not frozen:
            simulator = running['evaluator'].spawned_processes()[self.namespace][0]
            os.killpg(simulator.pid, signal.SIGSTOP)
            frozen.append(simulator)
    # Patched before the pairs subscribe: their callbacks are bound as they are made.
    WorkerPair.receive = freeze_in_the_middle
    try:
        with evolver_node('/t_freeze') as node:
            # episode_timeout far beyond the test's limit: only the stall rule ends the wait.
            evaluator = running['evaluator'] = RosEvaluator(
                node, workers=2, spawn=True, episode_timeout=3600.0, stall_timeout=2.0,
                prefix='fgnp_tz')
            try:
                scores = evaluator.evaluate(sample_genomes(2), EPISODES, SETTINGS)
                assert frozen and evaluator.reruns >= 1
                assert evaluator.spawned_processes()['/fgnp_tz0'][0] is not frozen[0]
                assert_equal_to_local(scores, local_scores)
            finally:
                evaluator.close()
    finally:
        WorkerPair.receive = receive
        for child in frozen:
            if child.poll() is None:  # never left stopped behind
                os.killpg(child.pid, signal.SIGKILL)
                child.wait()


def evolve(*args, cwd):
    return subprocess.Popen([sys.executable, '-m', 'fgnp_evolver.commands.evolve', '--no-ros',
                             '--workers', '1', *args], cwd=cwd, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True)


# Long enough per generation (20 x 1000 steps) that kills land in evaluations and in
# checkpoint writes, not only in the start-up.
RUN = ['--generations', '8', '--population', '20', '--steps', '1000', '--seed', '5']


KILLS = 5  # then the run may finish


def best_of(directory):
    best = json.loads((directory / 'best.json').read_text())
    return best['provenance']['fitness'], {k: v for k, v in best.items() if k != 'provenance'}


def test_an_evolver_killed_at_random_moments_resumes_to_the_same_result(tmp_path):
    # Validation selection included, at a size that keeps generations about a second long.
    (tmp_path / 'small.yaml').write_text('validation: {top: 3, episodes: 2}\n')
    args = RUN + ['--episodes', '1', '--config', str(tmp_path / 'small.yaml')]
    whole = evolve(*args, '--out', str(tmp_path / 'whole'), cwd=tmp_path)
    assert whole.wait(timeout=600) == 0, whole.stderr.read()
    rng = random.Random(3)
    run = tmp_path / 'killed'
    kills = 0
    child = evolve(*args, '--out', str(run), cwd=tmp_path)
    # The first kill comes soon after the first checkpoint, so that there is always one
    # however fast the machine; the later ones at random moments.
    wait_for(lambda: (run / 'checkpoint.json').is_file() or child.poll() is not None,
             'the first checkpoint', timeout=300)
    delay = rng.uniform(0.0, 0.3)
    while True:
        try:
            code = child.wait(timeout=delay)
        except subprocess.TimeoutExpired:
            child.send_signal(signal.SIGKILL)  # anywhere: evaluation or a checkpoint write
            child.wait()
            kills += 1
            delay = rng.uniform(0.5, 3.0) if kills < KILLS else 600
            if (run / 'checkpoint.json').is_file():
                from fgnp_evolver.run_directory import load_checkpoint
                load_checkpoint(run)  # never corrupt
                child = evolve('--resume', str(run), cwd=tmp_path)
            else:
                child = evolve(*args, '--out', str(run), '--force', cwd=tmp_path)
            continue
        assert code == 0, child.stderr.read()
        break
    assert kills >= 1
    assert best_of(run) == best_of(tmp_path / 'whole')
    rows = list(csv.DictReader((run / 'history.csv').open()))
    assert [int(r['generation']) for r in rows] == list(range(8))


def test_a_run_that_cannot_write_its_files_stops_in_one_line_and_resumes(tmp_path):
    # A file-size limit (RLIMIT_FSIZE) makes a write fail as a full disk does (EFBIG there,
    # ENOSPC here: the same OSError path), set below the last checkpoint's size (by more than
    # its elapsed-time digits vary) so that the run fails late, earlier checkpoints written.
    import resource
    (tmp_path / 'small.yaml').write_text('validation: {top: 2, episodes: 1}\n')
    args = ['--generations', '4', '--population', '8', '--steps', '200', '--seed', '5',
            '--episodes', '1', '--config', str(tmp_path / 'small.yaml')]
    whole = evolve(*args, '--out', str(tmp_path / 'whole'), cwd=tmp_path)
    assert whole.wait(timeout=600) == 0, whole.stderr.read()
    size = (tmp_path / 'whole' / 'checkpoint.json').stat().st_size
    run = tmp_path / 'full'

    def limit_file_size():
        resource.setrlimit(resource.RLIMIT_FSIZE, (size - 100, size - 100))
    limited = subprocess.run(
        [sys.executable, '-m', 'fgnp_evolver.commands.evolve', '--no-ros', '--workers', '1',
         *args, '--out', str(run)], cwd=tmp_path, capture_output=True, text=True,
        preexec_fn=limit_file_size, timeout=600)
    assert limited.returncode == 1, limited.stderr
    assert 'Traceback' not in limited.stderr
    line = limited.stderr.strip().splitlines()[-1]
    assert line.startswith('error: cannot write ') and 'File too large' in line
    assert f'--resume {run}' in line
    left = [p.name for p in run.rglob('*') if p.is_file()]
    assert left and not [name for name in left if name.startswith('.tmp-')]
    for path in run.rglob('*.json'):
        json.loads(path.read_text())  # every file there is whole
    resumed = evolve('--resume', str(run), cwd=tmp_path)
    assert resumed.wait(timeout=600) == 0, resumed.stderr.read()
    assert best_of(run) == best_of(tmp_path / 'whole')


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_a_signal_stops_the_evolver_and_its_spawned_workers(tmp_path, sig):
    run = subprocess.Popen(['ros2', 'run', 'fgnp_evolver', 'evolve', '--generations', '50',
                            '--restarts', '1', '--population', '6', '--steps', '100',
                            '--backend', 'ros', '--spawn-workers', '1',
                            '--out', str(tmp_path / 'run')],
                           cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           text=True)
    err = interrupt_when(run, (tmp_path / 'run' / 'checkpoint.json').is_file,
                         'the first generation', sig)
    assert run.returncode == 130, err
    assert 'resume with --resume' in err and 'Traceback' not in err
    listed = subprocess.run(['ps', '-eo', 'args'], capture_output=True, text=True).stdout
    assert '__ns:=/fgnp_w0' not in listed  # the spawned pair is gone
    from fgnp_evolver.run_directory import load_checkpoint
    _, state = load_checkpoint(tmp_path / 'run')
    assert state.generation >= 1


def _descendants(pid):
    # Every process below `pid` (the local backend's workers are the fork server's children).
    children = {}
    for name in os.listdir('/proc'):
        if name.isdigit():
            try:
                with open(f'/proc/{name}/stat') as stream:
                    parent = int(stream.read().rsplit(')', 1)[1].split()[1])
            except (OSError, ValueError, IndexError):
                continue
            children.setdefault(parent, []).append(int(name))
    found, todo = [], [pid]
    while todo:
        for child in children.get(todo.pop(), []):
            found.append(child)
            todo.append(child)
    return found


def _running(pid):
    try:
        with open(f'/proc/{pid}/stat') as stream:
            return stream.read().rsplit(')', 1)[1].split()[0] != 'Z'
    except OSError:
        return False


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_a_signal_to_the_process_group_stops_the_local_backend_in_one_line(tmp_path, sig):
    # Ctrl-C (SIGINT) and a service's stop (SIGTERM) signal the whole process group: the
    # evolver, its fork server and its workers. One line from the evolver, nothing from the
    # workers, nobody left (a Pool once waited for ever for a killed worker's task).
    run = subprocess.Popen(['ros2', 'run', 'fgnp_evolver', 'evolve', '--no-ros', '--workers',
                            '2', '--restarts', '1', '--generations', '50', '--population',
                            '40', '--steps', '300', '--out', str(tmp_path / 'run')],
                           cwd=tmp_path,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                           start_new_session=True)
    family = []
    err = interrupt_when(run, (tmp_path / 'run' / 'checkpoint.json').is_file,
                         'the first generation', sig, group=True,
                         before=lambda: family.extend(_descendants(run.pid)))
    assert run.returncode == 130, err
    assert 'resume with --resume' in err
    assert 'Traceback' not in err and 'KeyboardInterrupt' not in err and 'Process ' not in err
    assert len(family) >= 3  # the fork server and the two workers were there
    wait_for(lambda: not any(_running(pid) for pid in family), 'the workers to end',
             timeout=30)


def test_a_lost_cluster_worker_has_its_tasks_re_run(local_scores):
    from fgnp_evolver.evaluation.cluster import ClusterEvaluator
    genome_list = sample_genomes(2) * 6
    expected = [s.fitness for s in local_scores] * 6
    with ClusterEvaluator(workers=2) as evaluator:
        client = evaluator.client
        pids = client.run(os.getpid)  # the worker processes this test's cluster started
        futures = client.map(__import__('fgnp_evolver.evaluation', fromlist=['x'])
                             .evaluate_genome, genome_list, episodes=EPISODES,
                             settings=SETTINGS, pure=False)
        wait_for(lambda: any(f.status == 'finished' for f in futures), 'the first task',
                 timeout=120)
        victim = sorted(pids.values())[0]
        os.kill(victim, signal.SIGKILL)
        results = client.gather(futures)
        assert [r.fitness for r in results] == expected
        deadline = time.monotonic() + 60
        while victim in client.run(os.getpid).values():
            assert time.monotonic() < deadline
            time.sleep(0.2)


def children_of(pid):
    """Return the ids of a process's children, from /proc."""
    with open(f'/proc/{pid}/task/{pid}/children') as stream:
        return [int(child) for child in stream.read().split()]


def alive(pid):
    try:
        with open(f'/proc/{pid}/stat') as stream:
            return stream.read().split(') ')[-1][0] != 'Z'
    except FileNotFoundError:
        return False


def test_sigterm_stops_the_soak_and_its_worker_pairs(tmp_path):
    soak = subprocess.Popen([sys.executable, '-m', 'fgnp_evolver.commands.soak', '--pairs', '1',
                             '--minutes', '5', '--steps', '50'], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    pair = []
    try:
        wait_for(lambda: len(children_of(soak.pid)) >= 2 or soak.poll() is not None,
                 'the worker pair', timeout=120)
        pair = children_of(soak.pid)
        soak.send_signal(signal.SIGTERM)  # while the pair starts: the hardest moment
        out, err = soak.communicate(timeout=60)
    finally:
        if soak.poll() is None:
            soak.kill()
            soak.wait()
        leftovers = [pid for pid in pair if alive(pid)]
        for pid in leftovers:  # only if the soak failed to stop what it started
            os.kill(pid, signal.SIGKILL)
    assert soak.returncode == 130, err
    assert 'interrupted' in err and 'Traceback' not in err
    assert pair and not leftovers  # the pair stopped: no orphans


def test_what_a_killed_node_leaves_in_shared_memory_is_reclaimed_and_nothing_else(processes):
    before = set(os.listdir(SHM))
    alive = processes.start('ros2', 'run', 'fgnp_sim', 'sim', '--ros-args', '-r',
                            '__ns:=/shm_alive')
    doomed = processes.start('ros2', 'run', 'fgnp_sim', 'sim', '--ros-args', '-r',
                             '__ns:=/shm_doomed')
    wait_for(lambda: len(set(os.listdir(SHM)) - before) >= 4, 'their shared memory')
    time.sleep(2.0)  # both well up
    doomed.send_signal(signal.SIGKILL)
    doomed.wait()
    with_alive = set(os.listdir(SHM))
    removed = reclaim_shared_memory(before)
    assert removed, 'the killed node left files that were not reclaimed'
    assert not set(removed) & before
    # The live node's files are held and stay; it still works after the reclaim.
    left = set(os.listdir(SHM))
    assert left == with_alive - set(removed)
    assert alive.poll() is None
    code, _, err = processes.stop(alive)
    assert code == 0, err
    reclaim_shared_memory(before)  # what the clean exit left (shared ports), if anything
    assert not set(os.listdir(SHM)) - before, sorted(set(os.listdir(SHM)) - before)
