"""One episode, three ways, one answer: local, cluster and ros backends; gaps; the ros run."""

import json
import os
import subprocess

from conftest import wait_for
from fgnp_controller import genome as genomes
from fgnp_evolver.evaluation import episodes_for, EvaluationSettings, TRAIN_STREAM
from fgnp_evolver.evaluation.local import LocalEvaluator
from fgnp_evolver.fitness import mean_score
from fgnp_msgs.msg import GenerationStats
import numpy as np
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
import yaml

STEPS = 120


def sample_genomes(count=3):
    from ament_index_python.packages import get_package_share_directory
    path = os.path.join(get_package_share_directory('fgnp_evolver'), 'config', 'evolve.yaml')
    with open(path) as stream:
        config = yaml.safe_load(stream)['genome']
    rng = np.random.default_rng(42)
    example = genomes.load(os.path.join(get_package_share_directory('fgnp_controller'),
                                        'examples', 'example_pursuit_avoid.json'))
    from fgnp_controller.nodes.network import WEIGHT_COUNT
    from fgnp_evolver.neuroevolution import network_genome
    # The example, random GNPs, and a network of arm (e): every backend plays them all.
    return [example] + [genomes.random_genome(config['instances'], rng,
                                              tuple(config['time_range']))
                        for _ in range(count - 2)] + \
        [network_genome(rng.normal(0.0, 0.5, WEIGHT_COUNT))]


EPISODES = episodes_for(5, TRAIN_STREAM, 0, 2, STEPS)
SETTINGS = EvaluationSettings()


@pytest.fixture(scope='module')
def local_scores():
    with LocalEvaluator(1) as evaluator:
        return evaluator.evaluate(sample_genomes(), EPISODES, SETTINGS)


def test_local_pool_equals_in_process(local_scores):
    with LocalEvaluator(2) as evaluator:
        assert evaluator.evaluate(sample_genomes(), EPISODES, SETTINGS) == local_scores


def test_an_error_in_a_worker_is_raised_and_the_pool_goes_on_as_before(local_scores):
    broken = dict(sample_genomes()[0], steering_gain='fast')  # fails inside a worker
    with LocalEvaluator(2) as evaluator:
        with pytest.raises(ValueError, match='fast'):
            evaluator.evaluate(sample_genomes() + [broken], EPISODES, SETTINGS)
        # No reply of the failed call is taken for this one's.
        assert evaluator.evaluate(sample_genomes(), EPISODES, SETTINGS) == local_scores


def test_cluster_is_bit_identical_to_local(local_scores):
    from fgnp_evolver.evaluation.cluster import ClusterEvaluator
    with ClusterEvaluator(workers=2) as evaluator:
        scores = evaluator.evaluate(sample_genomes(), EPISODES, SETTINGS)
    assert [s.fitness for s in scores] == [s.fitness for s in local_scores]
    assert scores == local_scores


@pytest.fixture(scope='module')
def ros_evaluator():
    from fgnp_evolver.evolver_node import EvolverNode
    from fgnp_evolver.evaluation.ros import RosEvaluator
    rclpy.init()
    node = EvolverNode(namespace='/t_backend')
    evaluator = RosEvaluator(node, workers=2, spawn=True, episode_timeout=30.0,
                             prefix='fgnp_tb')
    yield evaluator
    evaluator.close()
    node.destroy_node()
    rclpy.try_shutdown()


def test_ros_equals_local_within_rounding(ros_evaluator, local_scores):
    scores = ros_evaluator.evaluate(sample_genomes(), EPISODES, SETTINGS)
    for ros, local in zip(scores, local_scores):
        assert ros.fitness == pytest.approx(local.fitness, rel=1e-9, abs=1e-9)
        for term, value in local.breakdown.items():
            assert ros.breakdown[term] == pytest.approx(value, rel=1e-9, abs=1e-9)
        assert ros.wall_contacts == local.wall_contacts
    assert ros_evaluator.reruns == 0


def test_a_dropped_world_state_is_detected_and_the_episode_re_run(
        ros_evaluator, local_scores):
    pair = ros_evaluator.pairs[0]
    original = pair.receive
    dropped = []

    def drop_step_7_once(msg):
        if msg.step == 7 and not dropped:
            dropped.append(msg.episode)
            return
        original(msg)
    pair.receive = drop_step_7_once
    before = ros_evaluator.reruns
    try:
        scores = ros_evaluator.evaluate(sample_genomes(1), EPISODES, SETTINGS)
    finally:
        pair.receive = original
    assert dropped
    assert ros_evaluator.reruns == before + 1
    assert scores[0].fitness == pytest.approx(local_scores[0].fitness, rel=1e-9)


TEST_MODE = EvaluationSettings(learn=True, epsilon=0.2)  # the held-out test's way of play
# Episodes in which what the example learns changes what it does next (not all do).
LEARNING_EPISODES = episodes_for(7, TRAIN_STREAM, 0, 3, STEPS)


@pytest.fixture(scope='module')
def learning_scores():
    """Score the example learning online locally; check that what it learns matters."""
    genome = sample_genomes()[0]
    with LocalEvaluator(1) as evaluator:
        carried = evaluator.evaluate([genome], LEARNING_EPISODES, TEST_MODE)[0]
        alone = [evaluator.evaluate([genome], [episode], TEST_MODE)[0]
                 for episode in LEARNING_EPISODES]
    # What is learned in one episode changes the next ones: this test can tell.
    assert carried.fitness != pytest.approx(mean_score(alone).fitness, rel=1e-6)
    return carried


def test_learning_online_the_ros_backend_carries_what_was_learned_as_local_does(
        ros_evaluator, learning_scores):
    score = ros_evaluator.evaluate(sample_genomes()[:1], LEARNING_EPISODES, TEST_MODE)[0]
    assert score.fitness == pytest.approx(learning_scores.fitness, rel=1e-9, abs=1e-9)
    assert score.wall_contacts == learning_scores.wall_contacts


def test_learning_online_a_failed_episode_replays_the_genome_from_a_fresh_program(
        ros_evaluator, learning_scores):
    pairs = ros_evaluator.pairs
    originals = [pair.receive for pair in pairs]
    dropped = []

    def dropping(original):
        def receive(msg):
            # Step 7 of the genome's third episode, once: two episodes were learned from.
            if msg.step == 7 and not dropped and len(seen) == 3:
                dropped.append(msg.episode)
                return
            if msg.step == 0 and msg.episode not in seen:
                seen.append(msg.episode)
            original(msg)
        return receive
    seen = []
    for pair in pairs:
        pair.receive = dropping(pair.receive)
    before = ros_evaluator.reruns
    try:
        score = ros_evaluator.evaluate(sample_genomes()[:1], LEARNING_EPISODES, TEST_MODE)[0]
    finally:
        for pair, original in zip(pairs, originals):
            pair.receive = original
    assert dropped
    assert ros_evaluator.reruns == before + 1
    assert score.fitness == pytest.approx(learning_scores.fitness, rel=1e-9, abs=1e-9)


LONG_FIELD = {'field_length': 2.2, 'field_width': 1.1}


def test_the_ros_backend_scores_on_the_field_its_pairs_run_as_local_does(ros_evaluator):
    from fgnp_evolver.evaluation import BackendError
    from fgnp_evolver.evolver_node import EvolverNode
    from fgnp_evolver.evaluation.ros import RosEvaluator
    settings = EvaluationSettings(world=LONG_FIELD)
    with LocalEvaluator(1) as evaluator:
        local = evaluator.evaluate(sample_genomes(2), EPISODES, settings)
        default = evaluator.evaluate(sample_genomes(2), EPISODES, SETTINGS)
    assert [s.fitness for s in local] != [s.fitness for s in default]  # the field matters
    node = EvolverNode(namespace='/t_field')
    try:
        # The module's pairs run the default field: refused for a run on the long one.
        with pytest.raises(BackendError, match='field_length 1.5 .the run: 2.2.'):
            RosEvaluator(node, workers=2, prefix='fgnp_tb', world=LONG_FIELD,
                         discovery_timeout=30.0)
        evaluator = RosEvaluator(node, workers=1, spawn=True, episode_timeout=30.0,
                                 prefix='fgnp_tfield', world=LONG_FIELD)
        try:
            ros = evaluator.evaluate(sample_genomes(2), EPISODES, settings)
            with pytest.raises(BackendError, match='another world'):
                evaluator.evaluate(sample_genomes(1), EPISODES, SETTINGS)
        finally:
            evaluator.close()
    finally:
        node.destroy_node()
    for ros_score, local_score in zip(ros, local):
        assert ros_score.fitness == pytest.approx(local_score.fitness, rel=1e-9, abs=1e-9)
        assert ros_score.wall_contacts == local_score.wall_contacts


def test_evolve_with_the_ros_backend_and_spawned_workers(tmp_path, processes):
    context = rclpy.Context()  # apart from the module's: its evaluator is still up
    rclpy.init(context=context)
    node = rclpy.create_node('stats_listener', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    stats, best = [], []
    node.create_subscription(GenerationStats, '/evolver/stats', stats.append, 10)
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    node.create_subscription(String, '/evolver/best_genome', best.append, latched)
    try:
        run = processes.start('ros2', 'run', 'fgnp_evolver', 'evolve', '--generations', '3',
                              '--restarts', '1', '--population', '8', '--steps', '60',
                              '--backend', 'ros',
                              '--spawn-workers', '2', '--out', str(tmp_path / 'run'),
                              cwd=str(tmp_path))
        wait_for(lambda: run.poll() is not None, 'the run to finish',
                 lambda t: executor.spin_once(timeout_sec=t), timeout=600)
        out, err = run.communicate()
        assert run.returncode == 0, err
        wait_for(lambda: len(stats) >= 3 and best, 'the stats',
                 lambda t: executor.spin_once(timeout_sec=t))
    finally:
        executor.remove_node(node)
        node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown(context=context)
    assert [s.generation for s in stats[-3:]] == [0, 1, 2]
    document = genomes.loads(best[-1].data)
    saved = json.loads((tmp_path / 'run' / 'best.json').read_text())
    saved.pop('provenance')
    assert document == saved
    assert 'best.json' in out
    # The spawned workers were stopped with the run: no pair answers any more.
    listed = subprocess.run(['ps', '-eo', 'args'], capture_output=True, text=True).stdout
    assert '__ns:=/fgnp_w0' not in listed and '__ns:=/fgnp_w1' not in listed
