"""
The `local` backend: worker processes over the machine's cores, no DDS.

The workers are this evaluator's own processes, each with a pipe: chunks of genomes go out
to whichever worker is free, results come back and are put in the genomes' order. Not
multiprocessing's Pool: when a signal to the whole process group (Ctrl-C, a service's
stop) ends a worker mid-task, a Pool replaces it and waits for ever for the lost task's
result; here the evaluator stops at once, and it stops its workers by their handles.
"""

import multiprocessing
from multiprocessing.connection import wait
import os
import signal

from . import BackendError, evaluate_genome, Evaluator

_POLL = 0.5  # s: the longest wait for results before signals are looked at again


def _evaluate_task(task):
    genome, episodes, settings = task
    return evaluate_genome(genome, episodes, settings)


def _worker_main(connection):
    # Ctrl-C signals the whole process group: the evolver stops its workers itself, so a
    # worker has nothing to do with SIGINT but print a KeyboardInterrupt. SIGTERM, which
    # close() sends, keeps its default.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    while True:
        try:
            chunk = connection.recv()
        except EOFError:
            return  # the evaluator is gone
        if chunk is None:
            return
        try:
            reply = ('scores', [_evaluate_task(task) for task in chunk])
        except Exception as error:  # noqa: B902 (handed to the evaluator, which raises it)
            reply = ('error', error)
        connection.send(reply)


class LocalEvaluator(Evaluator):
    """Evaluate genomes in `workers` processes (1: in this process, no workers)."""

    def __init__(self, workers=0):
        """Start the workers; `workers` 0 means one per core, more than the cores is capped."""
        cores = os.cpu_count() or 1
        # Evaluation is CPU-bound: a process beyond the cores only adds start-up and memory.
        self.workers = min(workers, cores) if workers else cores
        self.processes, self.connections = [], []
        if self.workers > 1:
            self._start()

    def _start(self):
        # forkserver: safe even when the parent has started DDS threads.
        context = multiprocessing.get_context('forkserver')
        try:
            for _ in range(self.workers):
                mine, theirs = context.Pipe()
                process = context.Process(target=_worker_main, args=(theirs,), daemon=True)
                process.start()
                theirs.close()
                self.processes.append(process)
                self.connections.append(mine)
        except BaseException:
            self.close()
            raise

    def evaluate(self, genomes, episodes, settings):
        """Play every genome on the episodes; results in the genomes' order."""
        tasks = [(genome, episodes, settings) for genome in genomes]
        if self.workers <= 1:
            return [_evaluate_task(task) for task in tasks]
        if not self.processes:
            self._start()  # after an evaluation that ended in an error: fresh workers
        size = max(1, len(tasks) // (4 * self.workers))
        chunks = [tasks[k:k + size] for k in range(0, len(tasks), size)]
        results = [None] * len(chunks)
        busy = {}  # connection -> index of the chunk it plays
        waiting = iter(range(len(chunks)))

        def hand_out(connection):
            index = next(waiting, None)
            if index is not None:
                connection.send(chunks[index])
                busy[connection] = index
        try:
            for connection in self.connections:
                hand_out(connection)
            while busy:
                # A timeout, so that a signal (KeyboardInterrupt) is acted on within _POLL.
                for connection in wait(list(busy), timeout=_POLL):
                    index = busy.pop(connection)
                    try:
                        kind, value = connection.recv()
                    except (EOFError, OSError):
                        raise BackendError('a local worker process ended while it played '
                                           'episodes (was it killed?)') from None
                    if kind == 'error':
                        raise value
                    results[index] = value
                    hand_out(connection)
        except BaseException:
            # The other workers' replies are still on their way: they must never be taken
            # for the next evaluation's, so these workers go and the next call starts anew.
            self.close()
            raise
        return [score for chunk in results for score in chunk]

    def close(self):
        """Stop the worker processes (by their handles)."""
        for process in self.processes:
            if process.is_alive():
                process.terminate()
        for process in self.processes:
            process.join()
        for connection in self.connections:
            connection.close()
        self.processes, self.connections = [], []
