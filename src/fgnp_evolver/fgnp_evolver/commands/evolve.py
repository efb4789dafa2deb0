"""
`ros2 run fgnp_evolver evolve`: evolve GNP controllers (Algorithm 2), then test the elites.

Reads the main job's config (`config.MAIN_CONFIG`: arm (x), GNP of pre-trained Fuzzy-RL
behaviours, with the paper's settings) or `--config FILE` (a partial config over
config/evolve.yaml); single values can be overridden on the command line. Writes a run
directory (see fgnp_evolver.run_directory), prints a progress bar (plain lines when not on a
terminal), publishes `/evolver/stats` and `/evolver/best_genome`, and at the end tests the top
elites on held-out episodes.

A config with `restarts.runs` above 1 (fgnp_evolver.restarts) evolves up to that many times,
each evolution a run directory of its own, `<out>/evolution_<k>`; `<out>` holds the whole
config, restarts.csv (each evolution's pick against the bar, the one chosen), best.json (the
chosen evolution's) and the test report of the chosen evolution on the run seed's held-out
episodes. `--resume <out>` goes on with the evolution that was interrupted.
"""

import argparse
import datetime
import os
import sys

from fgnp_controller.genome import GenomeError, without_provenance
from fgnp_controller.jsonio import write_json_atomic, write_text_atomic
import yaml

from ..config import ConfigError, load_config, MAIN_CONFIG, main_config_path, merge, \
    read_yaml_mapping
from ..evaluation import BackendError
from ..evolution import evolve, held_out_test
from ..restarts import (chosen_row, evolution_directory, evolve_until_bar,
                        remove_later_evolutions, write_restarts)
from ..run_directory import (best_genome, load_checkpoint, prepare, ProgressReporter,
                             RESUME_MAY_CHANGE, RunDirectoryError, RunDirectoryReporter,
                             start_or_resume, write_failure, write_test_report)
from ..settings import RunSettings
from ..signals import interrupt_on_sigterm, INTERRUPTED

OVERRIDES = ('generations', 'population', 'episodes', 'steps', 'seed', 'backend', 'workers')


def parser():
    """Return the argument parser of `evolve`."""
    p = argparse.ArgumentParser(prog='ros2 run fgnp_evolver evolve',
                                description='Evolve GNP controllers with Fuzzy-RL nodes.')
    p.add_argument('--config', help=f'YAML config, partial over the shipped config/evolve.yaml '
                   f'(the orbit variant); "extends: {MAIN_CONFIG}" in it varies the main job '
                   f'(default: the main job itself, config/{MAIN_CONFIG})')
    p.add_argument('--generations', type=int, help='number of generations')
    p.add_argument('--population', type=int, help='individuals per generation')
    p.add_argument('--episodes', type=int, help='episodes per individual per generation')
    p.add_argument('--steps', type=int, help='control steps per episode')
    p.add_argument('--seed', type=int, help='run seed')
    p.add_argument('--restarts', type=int, metavar='N',
                   help='evolve at most N times until the final pick meets the bar '
                        '(1: once; default: restarts.runs of the config)')
    p.add_argument('--out', help='run directory (default: runs/<timestamp>)')
    p.add_argument('--resume', metavar='DIR', help='continue the run in DIR')
    p.add_argument('--backend', choices=('local', 'ros', 'cluster'), help='evaluation backend')
    p.add_argument('--workers', type=int, help='local processes (0: one per core)')
    p.add_argument('--spawn-workers', type=int, metavar='N',
                   help='ros backend: start N simulator/controller pairs and stop them at exit')
    p.add_argument('--cluster-address', help='cluster backend: Dask scheduler address')
    p.add_argument('--force', action='store_true', help='overwrite an existing run directory')
    p.add_argument('--no-ros', action='store_true',
                   help='do not start the evolver node (no stats topics)')
    p.add_argument('--record-best', metavar='DIR',
                   help="record the best individual's held-out test episodes into a new bag")
    return p


def resolve(args):
    """Return (RunSettings, state or None, run directory) from the arguments."""
    overrides = {k: getattr(args, k) for k in OVERRIDES if getattr(args, k) is not None}
    if args.spawn_workers is not None:
        overrides['backend'] = overrides.get('backend', 'ros')
        overrides['ros'] = {'workers': args.spawn_workers}
    if args.cluster_address is not None:
        overrides['cluster'] = {'address': args.cluster_address}
    if args.restarts is not None:
        if args.resume:
            raise ConfigError('--restarts: a resumed run keeps the restarts it started with')
        overrides['restarts'] = {'runs': args.restarts}
    if args.resume:
        # A resumed run keeps its config; it may only run longer, or elsewhere.
        allowed = {k: v for k, v in overrides.items() if k in RESUME_MAY_CHANGE}
        restarts = restarts_config(args.resume)
        if restarts is not None:  # its evolutions resume one by one (evolve_restarts)
            return restarts.changed(allowed, 'the resumed config'), None, args.resume
        settings, state = load_checkpoint(args.resume)
        return settings.changed(allowed, 'the resumed config'), state, args.resume
    config = load_config(args.config or main_config_path())
    settings = RunSettings.from_config(merge(config, overrides), 'the config')
    out = args.out or os.path.join(
        'runs', datetime.datetime.now().strftime('%Y%m%d-%H%M%S'))
    prepare(out, args.force)
    return settings, None, out


def restarts_config(directory):
    """Return the settings of a run with restarts in `directory`, else None (one evolution)."""
    path = os.path.join(directory, 'config.yaml')
    if os.path.isfile(os.path.join(directory, 'checkpoint.json')) or not os.path.isfile(path):
        return None
    settings = RunSettings.from_config(read_yaml_mapping(path), path)
    return settings if settings.restarts.runs > 1 else None


def evolve_restarts(settings, evaluator, out, reporters, fresh):
    """
    Evolve until a final pick meets the bar (fgnp_evolver.restarts), each in its directory.

    Returns the chosen evolution's (settings, state, directory); writes `out`'s config.yaml
    first (what --resume reads) and restarts.csv last. A `fresh` run (not a resume) removes
    the evolutions a run overwritten with --force left.
    """
    if fresh:
        remove_later_evolutions(out, 0)
    write_text_atomic(os.path.join(out, 'config.yaml'),
                      yaml.safe_dump(settings.config, sort_keys=False))
    evolved = {}

    def evolve_one(k, evolution):
        directory = evolution_directory(out, k)
        state = start_or_resume(directory, evolution)
        print(f'evolution {k} ({k + 1} of at most {settings.restarts.runs}, seed '
              f'{evolution.seed}): {directory}', file=sys.stderr, flush=True)
        state = evolve(evolution, evaluator, state,
                       [RunDirectoryReporter(directory), *reporters])
        evolved[k] = (evolution, state, directory)
        return state

    rows = evolve_until_bar(settings, evolve_one)
    remove_later_evolutions(out, len(rows))
    write_restarts(os.path.join(out, 'restarts.csv'), rows)
    row = chosen_row(rows)
    print(f"chosen: evolution {row['evolution']} of the {len(rows)} evolved (pick "
          f"{row['pick_fitness']:.1f}, {row['pick_wall_contacts']} wall-contact steps, "
          f"{row['pick_mean_distance']:.3f} m: "
          f"{'meets the bar' if row['meets_bar'] else 'no evolution met the bar'})",
          file=sys.stderr, flush=True)
    return evolved[row['evolution']]


def resumable(out):
    """Return whether the run directory `out` holds a checkpoint to resume from."""
    return bool(out) and (os.path.isfile(os.path.join(out, 'checkpoint.json')) or any(
        os.path.isfile(os.path.join(out, name, 'checkpoint.json'))
        for name in (os.listdir(out) if os.path.isdir(out) else ())
        if name.startswith('evolution_')))


def make_evaluator(settings, args, node):
    """Return the evaluator of the run's backend."""
    if settings.backend == 'local':
        from ..evaluation.local import LocalEvaluator
        return LocalEvaluator(settings.workers)
    if settings.backend == 'cluster':
        from ..evaluation.cluster import ClusterEvaluator
        return ClusterEvaluator(settings.cluster.address, settings.cluster.workers)
    if node is None:
        raise ConfigError('the ros backend needs ROS: drop --no-ros')
    from ..evaluation.ros import RosEvaluator
    ros = settings.ros
    return RosEvaluator(node, ros.workers, spawn=args.spawn_workers is not None,
                        episode_timeout=ros.episode_timeout, stall_timeout=ros.stall_timeout,
                        max_reruns=ros.max_reruns, world=dict(settings.world))


def record_best(settings, best, directory):
    """Replay the best genome's held-out test episodes in process and write them as a bag."""
    from ..evolution import held_out_episodes
    from ..recording import record_episodes
    # A run without a held-out test still records one episode of that stream.
    episodes = held_out_episodes(settings, settings.test.episodes or 1)
    played = record_episodes(directory, without_provenance(best), episodes,
                             settings.evaluation(test=True))
    print(f'recorded the best individual on {len(played)} held-out episodes: {directory}')


def main(argv=None):
    """Run the evolution; exit 0, 1 when its files cannot be written, 2 for bad input, 130."""
    import rclpy.utilities
    argv = sys.argv if argv is None else argv
    args = parser().parse_args(rclpy.utilities.remove_ros_args(argv)[1:])
    interrupt_on_sigterm()
    node = evaluator = None
    out = None
    try:
        if args.record_best and os.path.exists(args.record_best):
            raise RunDirectoryError(f'{args.record_best} exists: a bag is never overwritten')
        settings, state, out = resolve(args)
        if not args.no_ros:
            import rclpy
            from ..evolver_node import EvolverNode, StatsReporter
            rclpy.init(args=argv)
            node = EvolverNode()
        evaluator = make_evaluator(settings, args, node)
        reporters = [ProgressReporter()]
        if node is not None:
            reporters.append(StatsReporter(node))
        # The held-out test (and --record-best) plays the run seed's episodes, whichever
        # evolution a run with restarts chooses; `restarts: {runs: 1}` is the run without.
        tested = settings.restart(0, settings.seed)
        if settings.restarts.runs > 1:
            settings, state, _ = evolve_restarts(settings, evaluator, out, reporters,
                                                 fresh=not args.resume)
            write_json_atomic(os.path.join(out, 'best.json'), best_genome(settings, state))
        else:
            settings = tested
            state = evolve(settings, evaluator, state, [RunDirectoryReporter(out), *reporters])
        rows = held_out_test(tested, state, evaluator)
        if rows:
            table = write_test_report(out, rows)
            episodes = rows[0]['test_episodes']
            print(f'\nHeld-out test of best.json and the top {len(rows) - 1} elites ({episodes} '
                  'episodes each):'
                  f'\n{table}')
        best = best_genome(settings, state)
        if args.record_best:
            record_best(tested, best, args.record_best)
        path = os.path.join(out, 'best.json')
        print(f"\nbest.json: {path} (training fitness {best['provenance']['fitness']:.1f}, "
              f"validation {best['provenance']['validation_fitness']:.1f}, "
              f"generation {best['provenance']['generation']})")
        print('run it:  ros2 run fgnp_sim sim --ros-args -p mode:=lockstep &  '
              f'ros2 run fgnp_controller run --genome {path}')
        if getattr(evaluator, 'reruns', 0):
            print(f're-run episodes (gaps or time-outs): {evaluator.reruns}')
        return 0
    except (ConfigError, RunDirectoryError, GenomeError, BackendError) as error:
        print(f'error: {error}', file=sys.stderr)
        return 2
    except OSError as error:  # disk full, a file-size limit, no permission, mid-run
        print(write_failure(error, out if resumable(out) else None), file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        if out:
            print(f'\ninterrupted: resume with --resume {out}', file=sys.stderr)
        return INTERRUPTED
    finally:
        if evaluator is not None:
            evaluator.close()
        if node is not None:
            import rclpy
            node.destroy_node()
            rclpy.try_shutdown()


if __name__ == '__main__':
    sys.exit(main())
