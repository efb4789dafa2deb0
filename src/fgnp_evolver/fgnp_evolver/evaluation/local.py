"""The `local` backend: a process pool over the machine's cores, no DDS."""

import multiprocessing
import os
import signal

from . import evaluate_genome, Evaluator


def _worker_start():
    # Ctrl-C in a terminal signals the whole process group: the evolver stops its workers
    # (close), so a worker has nothing to do with SIGINT but print a KeyboardInterrupt. The
    # fork server ignores it too. (SIGTERM keeps its default: close() sends it.)
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _evaluate_task(task):
    genome, episodes, settings = task
    return evaluate_genome(genome, episodes, settings)


class LocalEvaluator(Evaluator):
    """Evaluate genomes in `workers` processes (1: in this process, no pool)."""

    def __init__(self, workers=0):
        """Start the pool; `workers` 0 means one per core, and more than the cores is capped."""
        cores = os.cpu_count() or 1
        # Evaluation is CPU-bound: a process beyond the cores only adds start-up and memory.
        self.workers = min(workers, cores) if workers else cores
        self.pool = None
        if self.workers > 1:
            # forkserver: safe even when the parent has started DDS threads.
            context = multiprocessing.get_context('forkserver')
            self.pool = context.Pool(self.workers, initializer=_worker_start)

    def evaluate(self, genomes, episodes, settings):
        """Play every genome on the episodes; results in the genomes' order."""
        tasks = [(genome, episodes, settings) for genome in genomes]
        if self.pool is None:
            return [_evaluate_task(task) for task in tasks]
        chunk = max(1, len(tasks) // (4 * self.workers))
        return self.pool.map(_evaluate_task, tasks, chunksize=chunk)

    def close(self):
        """Stop the worker processes."""
        if self.pool is not None:
            self.pool.terminate()
            self.pool.join()
            self.pool = None
