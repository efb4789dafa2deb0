"""The QoS profiles of the project's topics, one place for every node and test that uses them."""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# world_state keeps a whole paper-length episode, so a slower subscriber misses nothing.
WORLD_STATE_DEPTH = 2048


def world_state_qos(depth=WORLD_STATE_DEPTH):
    """Return the QoS of world_state: reliable, keep last `depth`."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE)


def command_qos():
    """Return the QoS of cmd_vel: reliable, so that lockstep loses no step."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                      reliability=ReliabilityPolicy.RELIABLE)


def latched_qos():
    """Return a latched QoS (reliable, transient local, keep last 1), for the markers."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def clock_qos():
    """Return the QoS of /clock: best effort, keep last 1 (rclpy's time source subscribes so)."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                      reliability=ReliabilityPolicy.BEST_EFFORT)
