"""The QoS profiles of the project's topics, one place for every node and test that uses them."""

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# A subscriber's world_state history: a whole paper-length episode, so a slow one loses nothing.
WORLD_STATE_DEPTH = 2048


def world_state_publisher_qos():
    """
    Return the QoS the simulator offers world_state: reliable, transient local, keep last 1.

    A late joiner that asks for transient local (`world_state_qos(late_join=True)`: the
    controller, the live view) gets the last state, the one a lockstep simulator waits on, so
    either start order works and no message is ever sent twice on the topic.
    """
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def world_state_qos(depth=WORLD_STATE_DEPTH, late_join=False):
    """Return a world_state subscriber's QoS: reliable, keep last `depth`; `late_join`: latched."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=depth,
                      reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL if late_join
                      else DurabilityPolicy.VOLATILE)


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


def tf_qos():
    """Return the QoS of tf, as tf2_ros's broadcaster offers it: reliable, keep last 100."""
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                      reliability=ReliabilityPolicy.RELIABLE)
