"""
`ros2 run fgnp_evolver soak`: worker pairs playing episodes continuously, to find leaks.

`--pairs 4 --minutes 10` by default. It is a command, not a test.

Every episode is checked step by step (a missing step is a detected loss and the episode is
re-run); the command reports episodes and steps played, re-runs, failed service calls, and
the resident memory of the evolver and of every simulator and controller after a warm-up and
at the end.
"""

import argparse
import sys
import time

from .bench import sample_genomes
from ..evaluation import episodes_for, EvaluationSettings, TRAIN_STREAM
from ..signals import interrupt_on_sigterm, INTERRUPTED


def rss_mb(pid):
    """Return the resident memory (MB) of a process from /proc."""
    with open(f'/proc/{pid}/status') as stream:
        for line in stream:
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) / 1024.0
    return 0.0


def memory(evaluator):
    """Return {process name: RSS MB} of this process and the spawned pairs."""
    import os
    result = {'evolver': rss_mb(os.getpid())}
    for namespace, (sim, controller) in sorted(evaluator.spawned_processes().items()):
        result[f'{namespace}/sim'] = rss_mb(sim.pid)
        result[f'{namespace}/controller'] = rss_mb(controller.pid)
    return result


def main(argv=None):
    """Run the soak and print its figures."""
    p = argparse.ArgumentParser(prog='ros2 run fgnp_evolver soak', description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--pairs', type=int, default=4)
    p.add_argument('--minutes', type=float, default=10.0)
    p.add_argument('--steps', type=int, default=1000, help='control steps per episode')
    p.add_argument('--json', help='also write the figures as JSON here')
    args = p.parse_args(sys.argv[1:] if argv is None else argv)
    if args.pairs < 1 or args.minutes <= 0 or args.steps < 1:
        p.error('pairs and steps must be >= 1 and minutes > 0')
    import rclpy

    from ..evolver_node import EvolverNode
    from ..evaluation.ros import RosEvaluator
    interrupt_on_sigterm()
    rclpy.init()
    node = EvolverNode(namespace='/fgnp_soak')
    evaluator = None
    genome_list = sample_genomes(4, seed=11)
    try:
        evaluator = RosEvaluator(node, args.pairs, spawn=True, prefix='fgnp_soak_w')
        batch = 0
        episodes_played = 0
        warm = None
        started = time.monotonic()
        while time.monotonic() - started < args.minutes * 60:
            episodes = episodes_for(0, TRAIN_STREAM, batch, args.pairs, args.steps)
            evaluator.evaluate(genome_list[batch % 4:batch % 4 + 1], episodes,
                               EvaluationSettings())
            episodes_played += len(episodes)
            batch += 1
            # Warm-up: the first tenth (DDS histories and pools fill up to their depth).
            if warm is None and time.monotonic() - started >= args.minutes * 6:
                warm = memory(evaluator)
        end = memory(evaluator)
        warm = warm or end
        elapsed = time.monotonic() - started
    except KeyboardInterrupt:
        print('\ninterrupted: no figures', file=sys.stderr)
        return INTERRUPTED
    finally:
        if evaluator is not None:
            evaluator.close()
        node.destroy_node()
        rclpy.try_shutdown()
    growth = {name: 100.0 * (end[name] - warm[name]) / warm[name]
              for name in warm if name in end and warm[name]}
    figures = {'pairs': args.pairs, 'seconds': elapsed, 'episodes': episodes_played,
               'steps': episodes_played * args.steps, 're_runs': evaluator.reruns,
               'rss_mb_after_warm_up': warm, 'rss_mb_at_end': end, 'growth_percent': growth}
    print(f'{args.pairs} worker pairs for {elapsed / 60:.1f} min: {episodes_played} episodes, '
          f'{episodes_played * args.steps} steps, every step checked; re-runs (detected '
          f'losses, time-outs or failed service calls): {evaluator.reruns}')
    print('| process | RSS after warm-up (MB) | RSS at the end (MB) | growth |')
    print('| --- | ---: | ---: | ---: |')
    for name in warm:
        print(f'| {name} | {warm[name]:.1f} | {end.get(name, 0.0):.1f} | '
              f'{growth.get(name, 0.0):+.1f} % |')
    if args.json:
        from fgnp_controller.jsonio import write_json_atomic
        write_json_atomic(args.json, figures)
    return 0


if __name__ == '__main__':
    sys.exit(main())
