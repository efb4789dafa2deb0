"""
`ros2 run fgnp_evolver sensitivity --config sensitivity.yaml`: the claims against the world.

See `fgnp_evolver.sensitivity` for what it plays and writes.
"""

import argparse
import os
import sys
import time

from fgnp_controller import genome as genomes

from ..config import ConfigError
from ..evaluation.local import LocalEvaluator
from ..sensitivity import __doc__ as SENSITIVITY_DOC, load_sensitivity, run
from ..signals import interrupt_on_sigterm, INTERRUPTED


def main(argv=None):
    """Score the fixed controllers in every world variant; exit 2 with one line for bad input."""
    p = argparse.ArgumentParser(prog='ros2 run fgnp_evolver sensitivity',
                                description=SENSITIVITY_DOC,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument('--config', required=True, help='sensitivity YAML (e.g. sensitivity.yaml)')
    p.add_argument('--out', help='results directory (default results/<name>)')
    p.add_argument('--base', default='.',
                   help='directory that genome and results paths are relative to (default .)')
    p.add_argument('--workers', type=int, default=0, help='local processes (0: every core)')
    args = p.parse_args(sys.argv[1:] if argv is None else argv)
    interrupt_on_sigterm()
    started = time.monotonic()
    try:
        config = load_sensitivity(args.config)
        results = args.out or os.path.join('results', config['name'])
        with LocalEvaluator(args.workers) as evaluator:
            run(config, evaluator, results, args.base,
                progress=lambda line: print(line, flush=True))
    except (ConfigError, genomes.GenomeError, OSError) as error:
        print(f'error: {error}', file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print('\ninterrupted', file=sys.stderr)
        return INTERRUPTED
    print(f'results in {results}: sensitivity.md, sensitivity.json '
          f'({(time.monotonic() - started) / 60:.1f} min)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
