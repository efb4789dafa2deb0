"""
`ros2 run fgnp_evolver experiment --config paper.yaml`: several arms, several seeds, one table.

See `fgnp_evolver.experiment` for what it runs and writes.
"""

import argparse
import copy
import errno
import os
import sys
import time

from fgnp_controller import genome as genomes
from fgnp_controller.jsonio import write_text_atomic
import yaml

from ..config import ConfigError
from ..evaluation.local import LocalEvaluator
from ..experiment import __doc__ as EXPERIMENT_DOC, Experiment, load_experiment
from ..experiment_summary import summary_markdown
from ..run_directory import RunDirectoryError, write_failure
from ..settings import shared_settings
from ..signals import interrupt_on_sigterm, INTERRUPTED


def main(argv=None):
    """Run an experiment; exit status 2 with one line for bad input."""
    p = argparse.ArgumentParser(prog='ros2 run fgnp_evolver experiment',
                                description=EXPERIMENT_DOC,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--config', required=True, help='experiment YAML (e.g. paper.yaml)')
    p.add_argument('--out', help='results directory (default results/<name>)')
    p.add_argument('--work', help='work directory (default runs/experiments/<name>)')
    p.add_argument('--workers', type=int, default=0, help='local processes (0: every core)')
    args = p.parse_args(sys.argv[1:] if argv is None else argv)
    interrupt_on_sigterm()
    started = time.monotonic()
    try:
        config = load_experiment(args.config)
        results = args.out or os.path.join('results', config['name'])
        work = args.work or os.path.join('runs', 'experiments', config['name'])
        os.makedirs(results, exist_ok=True)
        write_text_atomic(os.path.join(results, 'experiment.yaml'),
                          yaml.safe_dump(copy.deepcopy(config), sort_keys=False))
        workers = args.workers or shared_settings(config).workers
        with LocalEvaluator(workers) as evaluator:
            summary = Experiment(config, results, work, evaluator,
                                 progress=lambda line: print(line, flush=True)).run()
    except (ConfigError, genomes.GenomeError, RunDirectoryError) as error:
        print(f'error: {error}', file=sys.stderr)
        return 2
    except OSError as error:  # a file it names that cannot be read, or disk full mid-run
        if isinstance(error, FileNotFoundError) or error.errno in (errno.EACCES, errno.EISDIR):
            print(f'error: {error.filename}: {error.strerror}', file=sys.stderr)
            return 2
        print(write_failure(error), '(finished runs are kept: run the same command again '
              'once it can be written)', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print('\ninterrupted: run the same command again to resume', file=sys.stderr)
        return INTERRUPTED
    print(summary_markdown(summary))
    print(f'results in {results} ({(time.monotonic() - started) / 60:.1f} min)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
