"""
The `cluster` backend: the same evaluation function on a Dask distributed cluster.

Dask rather than Ray: it is pure Python and small (Ray's wheels are several hundred MB), a
`LocalCluster` gives CI a real scheduler and workers in seconds, and its scheduler re-runs the
tasks of a worker that is lost, which is what a long evolution needs. Connect to a running
scheduler with `--cluster-address tcp://host:8786` (workers started there with
`dask worker tcp://host:8786` on machines that have this workspace installed); without an
address a local cluster of `workers` processes is started.
"""

from . import BackendError, evaluate_genome, Evaluator
from ..settings import ClusterSettings


class ClusterEvaluator(Evaluator):
    """Evaluate genomes as Dask tasks, one task per genome."""

    def __init__(self, address=ClusterSettings.address, workers=ClusterSettings.workers):
        """Connect to `address`, or start a local cluster of `workers` processes."""
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError as error:  # the optional extra is not installed
            raise BackendError('the cluster backend needs dask[distributed]: '
                               f'pip install "dask[distributed]" ({error})') from None
        self.cluster = None
        if address:
            try:
                self.client = Client(address, timeout=30)
            except (OSError, TimeoutError, ValueError) as error:
                raise BackendError(f'cannot reach the Dask scheduler at {address}: '
                                   f'{error}') from None
        else:
            self.cluster = LocalCluster(n_workers=workers, threads_per_worker=1,
                                        processes=True, dashboard_address=None)
            self.client = Client(self.cluster)

    def evaluate(self, genomes, episodes, settings):
        """Submit one task per genome and gather them in order (lost tasks are re-run)."""
        futures = self.client.map(evaluate_genome, genomes, episodes=episodes,
                                  settings=settings, pure=False)
        return self.client.gather(futures)

    def close(self):
        """Disconnect, and stop the local cluster if this evaluator started it."""
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()
