"""
`ros2 run fgnp_evolver bench`: throughput against the limits, all measured in one run.

Because these machines are shared and noisy, every figure is a ratio against a limit taken in
the same run:

* engine limit: raw pymunk stepping of the same scene and substeps, control steps/s;
* local evaluation (simulator, interpreter with an evolved-size genome, Fuzzy-RL inference,
  fitness) on 1 process and on every core, and its ratio to the engine limit per core;
* DDS limit: the lockstep round trip between two rclpy processes (one WorldState out, one
  Twist back, the project's QoS), and the ros backend's episode steps/s per worker pair with
  1, 2 and 4 pairs, as a ratio of it;
* peak memory of an evolver process at population 200;
* the wall-clock of a paper-scale evolution (200 x 50 x 1000 steps), extrapolated exactly
  from one measured generation and labelled as such, unless --paper-run runs it whole.
"""

import argparse
import json
import os
import subprocess
import sys
import time

from fgnp_controller import genome as genomes
import numpy as np

from ..config import load_config
from ..evaluation import episodes_for, EvaluationSettings, TRAIN_STREAM
from ..settings import RunSettings
from ..signals import interrupt_on_sigterm, INTERRUPTED


def sample_genomes(count, seed=0, instances=None):
    """Return `count` random genomes of the paper config's size (24 nodes by default)."""
    genome = RunSettings.from_config(load_config()).genome
    rng = np.random.default_rng(seed)
    return [genomes.random_genome(instances or genome.instances, rng, genome.time_range)
            for _ in range(count)]


def engine_limit(steps):
    """Return control steps/s of raw pymunk stepping of the scene (no other Python work)."""
    from fgnp_sim.world import CHIPMUNK, World
    world = World()
    world.reset(seed=1)
    for wheel in world.drive:  # both wheels rolling forward at 0.5 m/s
        wheel.velocity = (0.5, 0.0)
    dt, substeps = world.substep_dt, world.config.substeps
    started = time.perf_counter()
    if CHIPMUNK is None:
        space_step = world.space.step
        for _ in range(steps * substeps):
            space_step(dt)
    else:  # chipmunk's step, as the World calls it (fgnp_sim.world.chipmunk_calls)
        space_step, handle = CHIPMUNK.cpSpaceStep, world.space._space
        for _ in range(steps * substeps):
            space_step(handle, dt)
    return steps / (time.perf_counter() - started)


def local_rate(genome_list, steps, workers):
    """Return control steps/s of local evaluation with `workers` processes."""
    from ..evaluation.local import LocalEvaluator
    episodes = episodes_for(0, TRAIN_STREAM, 0, 1, steps)
    with LocalEvaluator(workers) as evaluator:
        evaluator.evaluate(genome_list[:max(1, workers)], episodes, EvaluationSettings())
        started = time.perf_counter()
        evaluator.evaluate(genome_list, episodes, EvaluationSettings())
        elapsed = time.perf_counter() - started
    return len(genome_list) * steps / elapsed


def dds_limit(round_trips, namespace='/fgnp_bench_echo'):
    """Return lockstep round trips/s between this process and an echo process."""
    import rclpy
    from fgnp_msgs.msg import WorldState
    from geometry_msgs.msg import Twist
    from fgnp_sim.ros_main import fast_executor
    from fgnp_sim.ros_qos import command_qos, world_state_publisher_qos
    echo = subprocess.Popen([sys.executable, '-m', 'fgnp_evolver.commands.bench_echo',
                             namespace], start_new_session=True)
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('bench_ping', namespace=namespace, context=context)
    executor = fast_executor(context=context)
    executor.add_node(node)
    try:
        replies = []
        pub = node.create_publisher(WorldState, 'world_state', world_state_publisher_qos())
        node.create_subscription(Twist, 'cmd_vel', replies.append, command_qos())
        deadline = time.monotonic() + 60
        while pub.get_subscription_count() == 0 or node.count_publishers('cmd_vel') == 0:
            if time.monotonic() > deadline:
                raise RuntimeError('the echo process did not come up')
            executor.spin_once(timeout_sec=0.05)
        msg = WorldState()
        pub.publish(msg)  # one warm-up round trip
        while not replies:
            executor.spin_once(timeout_sec=0.1)
        started = time.perf_counter()
        for k in range(round_trips):
            msg.step = k
            want = len(replies) + 1
            pub.publish(msg)
            while len(replies) < want:
                executor.spin_once(timeout_sec=1.0)
        return round_trips / (time.perf_counter() - started)
    finally:
        executor.remove_node(node)
        node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown(context=context)
        echo.send_signal(2)
        echo.wait(timeout=20)


def ros_rates(pairs_list, steps, episodes_per_pair):
    """Return {pairs: control steps/s in total} of the ros backend with spawned pairs."""
    import rclpy

    from ..evolver_node import EvolverNode
    from ..evaluation.ros import RosEvaluator
    rates = {}
    genome = sample_genomes(1)[0]
    for pairs in pairs_list:
        context = rclpy.Context()
        rclpy.init(context=context)
        node = EvolverNode(namespace='/fgnp_bench', context=context)
        evaluator = RosEvaluator(node, pairs, spawn=True, prefix='fgnp_bench_w')
        try:
            count = pairs * episodes_per_pair
            episodes = episodes_for(0, TRAIN_STREAM, 1, count, steps)
            evaluator.evaluate([genome], episodes[:pairs], EvaluationSettings())  # warm up
            started = time.perf_counter()
            evaluator.evaluate([genome], episodes, EvaluationSettings())
            rates[pairs] = count * steps / (time.perf_counter() - started)
        finally:
            evaluator.close()
            node.destroy_node()
            rclpy.try_shutdown(context=context)
    return rates


def genome_load_seconds(count=None, seed=0):
    """Return (nodes, bytes, s) to parse, check and build a genome of network nodes."""
    from fgnp_controller.interpreter import Program
    from fgnp_controller.nodes.network import WEIGHT_COUNT
    count = count or genomes.MAX_NODES
    rng = np.random.default_rng(seed)
    document = genomes.empty_genome()
    document['nodes'] = [{'id': 0, 'type': 'start', 'next': 1}] + [
        {'id': k, 'type': 'network', 'time': 1, 'next': k % (count - 1) + 1,
         'params': {'weights': rng.uniform(-1.0, 1.0, WEIGHT_COUNT).round(3).tolist()}}
        for k in range(1, count)]
    text = json.dumps(document)
    started = time.perf_counter()
    Program(genomes.loads(text))  # what ~/load_genome does before it answers
    return count, len(text), time.perf_counter() - started


def evolver_peak_rss(population, steps, generations=1):
    """Return the peak RSS (MB) of an `evolve` process at `population` (no ROS, 1 worker)."""
    import tempfile
    with tempfile.TemporaryDirectory() as where:
        command = [sys.executable, '-m', 'fgnp_evolver.commands.evolve', '--no-ros',
                   '--workers', '1', '--population', str(population),
                   '--generations', str(generations), '--steps', str(steps),
                   '--out', os.path.join(where, 'run')]
        child = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        # wait4 gives this child's own resource use (RUSAGE_CHILDREN would mix in others).
        _, status, usage = os.wait4(child.pid, 0)
        child.returncode = os.waitstatus_to_exitcode(status)
        if child.returncode != 0:
            raise RuntimeError(f'evolve exited with status {child.returncode}')
    return usage.ru_maxrss / 1024.0


def generation_seconds(population, steps, instances=None, workers=1, seed=5):
    """
    Return the wall-clock (s) of one generation: evaluation and breeding.

    Random genomes of `instances` (the paper's by default) on one training episode of
    `steps`, on `workers` processes started and warmed up before the clock starts.
    """
    from ..evaluation.local import LocalEvaluator
    from .. import ga
    genome_list = sample_genomes(population, seed=seed, instances=instances)
    episodes = episodes_for(0, TRAIN_STREAM, 0, 1, steps)
    with LocalEvaluator(workers) as evaluator:
        evaluator.evaluate(genome_list[:workers], episodes, EvaluationSettings())
        started = time.perf_counter()
        scores = evaluator.evaluate(genome_list, episodes, EvaluationSettings())
        ga.next_population(genome_list, [x.fitness for x in scores], np.random.default_rng(0))
        return time.perf_counter() - started


def scaling(population_sizes, step_counts, genome_factors, workers):
    """
    Return rows of (what, size, seconds per generation) for the README's cost table.

    One generation (evaluation and breeding) on `workers` processes, varying one size at a
    time around population 100, 500 steps and the paper genome (25 nodes).
    """
    base = RunSettings.from_config(load_config()).genome.instances
    rows = []

    def generation(population, steps, instances):
        return generation_seconds(population, steps, instances, workers)
    for population in population_sizes:
        rows.append(('population', population, generation(population, 500, base)))
    for steps in step_counts:
        rows.append(('episode steps', steps, generation(100, steps, base)))
    for factor in genome_factors:
        instances = {k: max(1, round(v * factor)) for k, v in base.items()}
        rows.append(('genome nodes', 1 + sum(instances.values()),
                     generation(100, 500, instances)))
    return rows


def run(args):
    """Measure everything; return the figures as a dict."""
    cores = os.cpu_count() or 1
    figures = {'machine': {'cores': cores, 'python': sys.version.split()[0]}}
    figures['engine_limit_steps_per_s'] = engine_limit(args.engine_steps)
    genome_list = sample_genomes(args.genomes)
    one = local_rate(genome_list, args.steps, 1)
    every = local_rate(genome_list * max(1, cores), args.steps, cores)
    figures['local'] = {
        'steps_per_s_1_process': one, f'steps_per_s_{cores}_processes': every,
        'ratio_to_engine_per_core': one / figures['engine_limit_steps_per_s'],
        'scaling_1_to_all_cores': every / one}
    if not args.no_ros:
        dds = dds_limit(args.round_trips)
        rates = ros_rates(args.pairs, args.steps, args.ros_episodes)
        figures['ros'] = {'dds_limit_round_trips_per_s': dds,
                          'steps_per_s_per_pair': {str(k): v / k for k, v in rates.items()},
                          'ratio_to_dds_limit_per_pair': {str(k): v / k / dds
                                                          for k, v in rates.items()},
                          'steps_per_s_total': {str(k): v for k, v in rates.items()}}
    figures['evolver_peak_rss_mb_population_200'] = evolver_peak_rss(200, args.rss_steps)
    nodes, size, seconds = genome_load_seconds()
    figures['genome_load'] = {'nodes': nodes, 'bytes': size, 'seconds': seconds}
    generation = generation_seconds(args.paper_population, args.paper_steps, workers=cores,
                                    seed=3)
    scale = (1000 / args.paper_steps) * (200 / args.paper_population)
    if args.scaling:
        figures['scaling'] = [{'vary': what, 'size': size, 'seconds_per_generation': sec}
                              for what, size, sec in scaling(
                                  (50, 100, 200), (250, 500, 1000), (0.5, 1, 2), cores)]
    figures['paper_scale'] = {
        'measured': f'one generation of {args.paper_population} x {args.paper_steps} steps '
                    f'on {cores} processes: {generation:.2f} s',
        'extrapolated_s': 50 * generation * scale,
        'label': 'extrapolated: 50 x one measured generation (evaluation and breeding), '
                 'without the held-out test'}
    return figures


def table(figures):
    """Return the figures as a Markdown table."""
    engine = figures['engine_limit_steps_per_s']
    local = figures['local']
    cores = figures['machine']['cores']
    rows = [('engine limit (raw pymunk, 4 substeps)', f'{engine:,.0f} steps/s', 'limit'),
            ('local evaluation, 1 process', f"{local['steps_per_s_1_process']:,.0f} steps/s",
             f"{100 * local['ratio_to_engine_per_core']:.0f} % of the engine limit"),
            (f'local evaluation, {cores} processes',
             f"{local[f'steps_per_s_{cores}_processes']:,.0f} steps/s",
             f"scaling x{local['scaling_1_to_all_cores']:.2f}")]
    if 'ros' in figures:
        ros = figures['ros']
        rows.append(('DDS limit (lockstep round trip, 2 processes)',
                     f"{ros['dds_limit_round_trips_per_s']:,.0f} round trips/s", 'limit'))
        for pairs, rate in ros['steps_per_s_per_pair'].items():
            rows.append((f'ros backend, {pairs} worker pair(s)',
                         f'{rate:,.0f} steps/s per pair '
                         f"({ros['steps_per_s_total'][pairs]:,.0f} in total)",
                         f"{100 * ros['ratio_to_dds_limit_per_pair'][pairs]:.0f} % of the "
                         'DDS limit per pair'))
    rows.append(('evolver peak RSS, population 200',
                 f"{figures['evolver_peak_rss_mb_population_200']:.0f} MB", 'target 500 MB'))
    load = figures['genome_load']
    rows.append((f"genome load, {load['nodes']:,} network nodes ({load['bytes'] / 1e6:.1f} MB)",
                 f"{load['seconds']:.2f} s", 'the node limit; ~/load_genome answers after it'))
    paper = figures['paper_scale']
    rows.append(('paper-scale evolution (200 x 50 x 1000)', f"{paper['extrapolated_s']:.0f} s",
                 paper['label'] + '; ' + paper['measured']))
    lines = ['| measure | value | against |', '| --- | ---: | --- |']
    lines += [f'| {a} | {b} | {c} |' for a, b, c in rows]
    if 'scaling' in figures:
        lines += ['', '| varied (others: population 100, 500 steps, 25 nodes) | size '
                  '| s per generation |', '| --- | ---: | ---: |']
        lines += [f"| {r['vary']} | {r['size']} | {r['seconds_per_generation']:.2f} |"
                  for r in figures['scaling']]
    return '\n'.join(lines)


def main(argv=None):
    """Parse arguments, measure, print the table (and write JSON)."""
    p = argparse.ArgumentParser(prog='ros2 run fgnp_evolver bench', description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--json', help='also write the figures as JSON here')
    p.add_argument('--tiny', action='store_true', help='tiny sizes: a smoke test')
    p.add_argument('--no-ros', action='store_true', help='skip the DDS measures')
    p.add_argument('--scaling', action='store_true',
                   help='also measure how a generation grows with population, episode '
                   'length and genome size (three sizes each)')
    args = p.parse_args(sys.argv[1:] if argv is None else argv)
    sizes = {'engine_steps': 20000, 'genomes': 8, 'steps': 1000, 'round_trips': 3000,
             'pairs': [1, 2, 4], 'ros_episodes': 2, 'rss_steps': 50, 'paper_steps': 1000,
             'paper_population': 200}
    if args.tiny:
        sizes = {'engine_steps': 200, 'genomes': 2, 'steps': 50, 'round_trips': 50,
                 'pairs': [1, 2], 'ros_episodes': 1, 'rss_steps': 5, 'paper_steps': 20,
                 'paper_population': 10}
    for key, value in sizes.items():
        setattr(args, key, value)
    interrupt_on_sigterm()
    try:
        figures = run(args)
    except KeyboardInterrupt:
        print('\ninterrupted: no figures', file=sys.stderr)
        return INTERRUPTED
    figures['sizes'] = sizes
    print(table(figures))
    if args.json:
        from fgnp_controller.jsonio import write_json_atomic
        write_json_atomic(args.json, figures)
    return 0


if __name__ == '__main__':
    sys.exit(main())
