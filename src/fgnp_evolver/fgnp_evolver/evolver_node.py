"""
The `evolver` node: an evolution's statistics on ROS.

Publishes `~/stats` (fgnp_msgs/GenerationStats) every generation and `~/best_genome`
(std_msgs/String, transient local: a late subscriber gets the latest) with the best genome.
The ros backend that plays episodes over services is `fgnp_evolver.evaluation.ros`.
"""

import hashlib
import json

from fgnp_msgs.msg import GenerationStats
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

from .evolution import chosen, Reporter


def genome_sha256(genome):
    """Return the sha256 of a genome's canonical JSON."""
    return hashlib.sha256(json.dumps(genome, sort_keys=True).encode()).hexdigest()


class EvolverNode(Node):
    """The node of an evolution run: its statistics and best genome on topics."""

    def __init__(self, **kwargs):
        """Create the publishers."""
        super().__init__('evolver', **kwargs)
        self.stats_pub = self.create_publisher(GenerationStats, '~/stats', 10)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.best_pub = self.create_publisher(String, '~/best_genome', latched)


class StatsReporter(Reporter):
    """Publish each generation's statistics and the best genome so far."""

    def __init__(self, node):
        """Publish through an EvolverNode."""
        self.node = node
        self.best_hash = None

    def generation(self, config, state, row):
        """Publish ~/stats, and ~/best_genome when the best changed."""
        genome = chosen(state)['genome']
        digest = genome_sha256(genome)
        self.node.stats_pub.publish(GenerationStats(
            generation=row['generation'], best_fitness=row['best_fitness'],
            mean_fitness=row['mean_fitness'], std_fitness=row['std_fitness'],
            evaluations=row['evaluations'], elapsed=row['elapsed_s'],
            best_genome_sha256=digest))
        if digest != self.best_hash:
            self.best_hash = digest
            self.node.best_pub.publish(String(data=json.dumps(genome)))
