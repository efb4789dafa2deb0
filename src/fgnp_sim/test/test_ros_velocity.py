"""The cmd_vel type warning: who speaks the other type, said once, never nameless."""

from types import SimpleNamespace

from fgnp_sim.ros_velocity import UNKNOWN_NODE, velocity_type_mismatch


class Graph:
    """What a node's graph queries answer for /w/cmd_vel (endpoint infos as rclpy gives)."""

    def __init__(self, *endpoints):
        self.endpoints = [SimpleNamespace(node_namespace=namespace, node_name=name,
                                          topic_type=kind) for namespace, name, kind in endpoints]

    def resolve_topic_name(self, name):
        return f'/w/{name}'

    def lookup(self, topic):
        assert topic == '/w/cmd_vel'
        return self.endpoints


def test_an_endpoint_of_the_other_type_is_named():
    graph = Graph(('/w', 'sim', 'geometry_msgs/msg/TwistStamped'),
                  ('/w', 'teleop', 'geometry_msgs/msg/Twist'))
    warning = velocity_type_mismatch(graph, False, graph.lookup)
    assert warning.startswith('/w/sim on /w/cmd_vel speak another type than '
                              'geometry_msgs/msg/Twist (use_stamped_velocity:=false here)')
    assert 'teleop' not in warning
    assert velocity_type_mismatch(graph, True, graph.lookup).startswith('/w/teleop on')


def test_an_endpoint_whose_node_is_not_known_yet_is_not_said_until_it_is():
    # Discovery can list an endpoint before its node's name: said then, the same finding
    # would come twice, once as _NODE_NAMESPACE_UNKNOWN_/_NODE_NAME_UNKNOWN_.
    early = Graph(('_NODE_NAMESPACE_UNKNOWN_', UNKNOWN_NODE, 'geometry_msgs/msg/TwistStamped'))
    assert velocity_type_mismatch(early, False, early.lookup) is None
    later = Graph(('/w', 'sim', 'geometry_msgs/msg/TwistStamped'))
    assert velocity_type_mismatch(later, False, later.lookup).startswith('/w/sim on')


def test_one_type_everywhere_is_no_warning():
    graph = Graph(('/w', 'sim', 'geometry_msgs/msg/Twist'))
    assert velocity_type_mismatch(graph, False, graph.lookup) is None
