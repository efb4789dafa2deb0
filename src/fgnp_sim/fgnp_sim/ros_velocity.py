"""
The two velocity types of `cmd_vel`, and the warning both nodes give about the other one.

Twist, or TwistStamped as Jazzy's diff_drive_controller speaks it (`use_stamped_velocity`):
a publisher and a subscriber of different types never match, silently, so each node says in
one line when an endpoint of the other type is on the topic.
"""

from geometry_msgs.msg import Twist, TwistStamped
from rclpy.clock import Clock, ClockType

# use_stamped_velocity -> (message class, type name)
VELOCITY_TYPES = {False: (Twist, 'geometry_msgs/msg/Twist'),
                  True: (TwistStamped, 'geometry_msgs/msg/TwistStamped')}
TYPE_CHECK_PERIOD = 1.0  # s between two looks for cmd_vel endpoints of the other type
# What the graph says of an endpoint whose node it has not heard of yet (rmw_dds_common).
UNKNOWN_NODE = '_NODE_NAME_UNKNOWN_'


def velocity_type_mismatch(node, stamped, endpoints):
    """
    Return a one-line warning when `endpoints` of cmd_vel speak the other velocity type.

    `endpoints` is `node.get_publishers_info_by_topic` or `..._subscriptions_...`; None when
    every one speaks this node's type.
    """
    expected = VELOCITY_TYPES[stamped][1]
    topic = node.resolve_topic_name('cmd_vel')
    # An endpoint whose node is not known yet is said at the next look, by its name: said
    # now, the same finding would come twice, once nameless.
    others = sorted({f'{e.node_namespace.rstrip("/")}/{e.node_name}' for e in endpoints(topic)
                     if e.topic_type != expected and e.node_name != UNKNOWN_NODE})
    if not others:
        return None
    return (f'{", ".join(others)} on {topic} speak another type than {expected} '
            f'(use_stamped_velocity:={str(stamped).lower()} here): nothing goes through; give '
            'both nodes the same use_stamped_velocity')


def watch_velocity_types(node, stamped, *lookups):
    """
    Look every TYPE_CHECK_PERIOD s for cmd_vel endpoints of the other type; return the timer.

    `lookups`: the node's `get_publishers_info_by_topic` and/or `..._subscriptions_...`. Each
    finding is said once, in one line (steady time: it runs whatever use_sim_time says).
    """
    said = set()

    def check():
        for lookup in lookups:
            warning = velocity_type_mismatch(node, stamped, lookup)
            if warning and warning not in said:
                said.add(warning)
                node.get_logger().warning(warning)

    return node.create_timer(TYPE_CHECK_PERIOD, check,
                             clock=Clock(clock_type=ClockType.STEADY_TIME))
