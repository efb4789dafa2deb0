"""
What ROS tools expect of a diff-drive simulator, built from a core `State`.

`odom` (nav_msgs/Odometry, REP 105: the pose in the fixed frame `field`, the twist in the body
frame `base_link`) as stage_ros2 and Gazebo's diff-drive publish it, the same pose as the
transform `field` -> `base_link` on `tf` (tf2_msgs/TFMessage, with `field` -> `ball`), and
`field/markers`
(visualization_msgs/MarkerArray: the walls, the robot and the ball) so that RViz and Foxglove
draw the field in the frame `field`.
"""

import math

from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

from .world import WALL_THICKNESS

BODY_FRAME = 'base_link'
BALL_FRAME = 'ball'
# The simulation is exact in the plane: a small variance on x, y and yaw, and a large one on
# z, roll and pitch, which a planar robot does not observe (the usual planar-robot practice).
PLANAR_VARIANCE, UNOBSERVED_VARIANCE = 1e-9, 1e6
_POSE_COVARIANCE = [0.0] * 36
for _axis, _variance in enumerate((PLANAR_VARIANCE, PLANAR_VARIANCE, UNOBSERVED_VARIANCE,
                                   UNOBSERVED_VARIANCE, UNOBSERVED_VARIANCE,
                                   PLANAR_VARIANCE)):
    _POSE_COVARIANCE[7 * _axis] = _variance
WALL_HEIGHT = 0.05  # m, drawn only
ROBOT_ID, BALL_ID = 10, 11


def odometry(frame_id):
    """Return an Odometry message with frames and covariances set."""
    msg = Odometry()
    msg.header.frame_id = frame_id
    msg.child_frame_id = BODY_FRAME
    msg.pose.covariance = list(_POSE_COVARIANCE)
    msg.twist.covariance = list(_POSE_COVARIANCE)
    return msg


def fill_odometry(msg, state, stamp):
    """Write a State into an Odometry message: pose in the field, twist in the body frame."""
    msg.header.stamp = stamp
    msg.pose.pose.position.x = state.robot_x
    msg.pose.pose.position.y = state.robot_y
    msg.pose.pose.orientation.z = math.sin(0.5 * state.robot_theta)
    msg.pose.pose.orientation.w = math.cos(0.5 * state.robot_theta)
    cos, sin = math.cos(state.robot_theta), math.sin(state.robot_theta)
    msg.twist.twist.linear.x = cos * state.robot_vx + sin * state.robot_vy
    msg.twist.twist.linear.y = -sin * state.robot_vx + cos * state.robot_vy
    msg.twist.twist.angular.z = state.robot_omega
    return msg


def transforms(frame_id):
    """Return a TFMessage with the transforms `frame_id` -> base_link and -> ball."""
    robot, ball = TransformStamped(), TransformStamped()
    for transform, child in ((robot, BODY_FRAME), (ball, BALL_FRAME)):
        transform.header.frame_id = frame_id
        transform.child_frame_id = child
        transform.transform.rotation.w = 1.0
    return TFMessage(transforms=[robot, ball])


def fill_transforms(msg, state, stamp):
    """Write a State into a `transforms` message: the robot's pose (as odom's) and the ball's."""
    robot, ball = msg.transforms
    robot.header.stamp = ball.header.stamp = stamp
    robot.transform.translation.x = state.robot_x
    robot.transform.translation.y = state.robot_y
    robot.transform.rotation.z = math.sin(0.5 * state.robot_theta)
    robot.transform.rotation.w = math.cos(0.5 * state.robot_theta)
    ball.transform.translation.x = state.ball_x
    ball.transform.translation.y = state.ball_y
    return msg


def _marker(frame_id, marker_id, shape, x, y, size, colour):
    marker = Marker()
    marker.header.frame_id = frame_id
    marker.ns = 'fgnp'
    marker.id = marker_id
    marker.type = shape
    marker.action = Marker.ADD
    marker.pose.position.x, marker.pose.position.y = x, y
    marker.pose.position.z = 0.5 * size[2]
    marker.pose.orientation.w = 1.0
    marker.scale.x, marker.scale.y, marker.scale.z = size
    marker.color.r, marker.color.g, marker.color.b, marker.color.a = colour
    return marker


def field_markers(frame_id, config):
    """Return a MarkerArray: the four walls (ids 0-3, N E S W), the robot and the ball."""
    hl, hw, t = 0.5 * config.field_length, 0.5 * config.field_width, WALL_THICKNESS
    grey = (0.6, 0.6, 0.6, 1.0)
    length, width = config.field_length + 2 * t, config.field_width
    along, across = (length, t, WALL_HEIGHT), (t, width, WALL_HEIGHT)
    walls = [(0.0, hw + t / 2, along), (hl + t / 2, 0.0, across),
             (0.0, -hw - t / 2, along), (-hl - t / 2, 0.0, across)]
    markers = [_marker(frame_id, k, Marker.CUBE, x, y, size, grey)
               for k, (x, y, size) in enumerate(walls)]
    s, d = config.robot_size, config.ball_diameter
    markers.append(_marker(frame_id, ROBOT_ID, Marker.CUBE, 0.0, 0.0, (s, s, s),
                           (0.75, 0.22, 0.17, 1.0)))
    markers.append(_marker(frame_id, BALL_ID, Marker.SPHERE, 0.0, 0.0, (d, d, d),
                           (1.0, 0.44, 0.24, 1.0)))
    return MarkerArray(markers=markers)


def move_markers(array, state, stamp):
    """Place the robot and ball markers of a `field_markers` array at a State."""
    for marker in array.markers:
        marker.header.stamp = stamp
    robot, ball = array.markers[4], array.markers[5]
    robot.pose.position.x, robot.pose.position.y = state.robot_x, state.robot_y
    robot.pose.orientation.z = math.sin(0.5 * state.robot_theta)
    robot.pose.orientation.w = math.cos(0.5 * state.robot_theta)
    ball.pose.position.x, ball.pose.position.y = state.ball_x, state.ball_y
    return array
