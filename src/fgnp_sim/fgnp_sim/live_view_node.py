"""
`ros2 run fgnp_sim live_view`: watch a simulator live in Foxglove.

A Foxglove WebSocket server (foxglove-sdk) on `port` (default 8765, loopback unless `host`
says otherwise). Open Foxglove, "Open connection", `ws://localhost:8765`, and add a 3D panel:
`/fgnp/scene` (foxglove.SceneUpdate) draws the field's walls, the robot and the ball where
`world_state` says they are; `/fgnp/state` carries the same poses as JSON (episode, step,
robot x, y, theta, ball x, y, wall contact) for a Raw Messages or Plot panel, or any client.
"""

import math
import sys

from fgnp_msgs.msg import WorldState
import foxglove
from foxglove.channels import SceneUpdateChannel
from foxglove.messages import (Color, CubePrimitive, Pose, Quaternion, SceneEntity,
                               SceneUpdate, SpherePrimitive, Timestamp, Vector3)
from rclpy.node import Node

from .parameters import Setting, world_setting
from .ros_main import spin_node
from .ros_parameters import declare_settings
from .ros_qos import world_state_qos

# All start-up settings (the server and the scene are made once): read-only at run time.
SETTINGS = (
    Setting('host', '127.0.0.1', '', 'Address the WebSocket server listens on.',
            read_only=True),
    Setting('port', 8765, '', 'TCP port of the WebSocket server.', low=1, high=65535,
            integer=True, read_only=True),
    world_setting('field_length', 'Field length, for the walls drawn.', read_only=True),
    world_setting('field_width', 'Field width, for the walls drawn.', read_only=True),
    world_setting('robot_size', 'Robot side.', read_only=True),
    world_setting('ball_diameter', 'Ball diameter.', read_only=True),
)
STATE_SCHEMA = {
    'type': 'object',
    'properties': {k: {'type': t} for k, t in (
        ('episode', 'integer'), ('step', 'integer'), ('robot_x', 'number'),
        ('robot_y', 'number'), ('robot_theta', 'number'), ('ball_x', 'number'),
        ('ball_y', 'number'), ('wall_contact', 'boolean'))},
}


def _yaw(theta):
    return Quaternion(x=0.0, y=0.0, z=math.sin(theta / 2), w=math.cos(theta / 2))


def _cube(x, y, sx, sy, sz, colour, theta=0.0):
    return CubePrimitive(pose=Pose(position=Vector3(x=x, y=y, z=sz / 2), orientation=_yaw(theta)),
                         size=Vector3(x=sx, y=sy, z=sz), color=colour)


def wall_cubes(length, width, thickness=0.03, height=0.05):
    """Return the four walls as cubes (m), outside the field's inner edge."""
    grey = Color(r=0.4, g=0.4, b=0.4, a=1.0)
    hl, hw, t = length / 2, width / 2, thickness
    return [_cube(0.0, hw + t / 2, length + 2 * t, t, height, grey),
            _cube(0.0, -hw - t / 2, length + 2 * t, t, height, grey),
            _cube(hl + t / 2, 0.0, t, width, height, grey),
            _cube(-hl - t / 2, 0.0, t, width, height, grey)]


class LiveViewNode(Node):
    """Forward world_state to a Foxglove WebSocket server as a scene and as JSON."""

    def __init__(self):
        """Start the server and subscribe to world_state."""
        super().__init__('live_view')
        self.settings = declare_settings(self, SETTINGS)
        self.server = foxglove.start_server(host=self.settings['host'],
                                            port=self.settings['port'], name='fgnp')
        self.scene = SceneUpdateChannel('/fgnp/scene')
        self.state = foxglove.Channel('/fgnp/state', message_encoding='json',
                                      schema=STATE_SCHEMA)
        s = self.settings
        self.field = SceneEntity(id='field', frame_id='field',
                                 cubes=wall_cubes(s['field_length'], s['field_width']) + [
                                     _cube(0.0, 0.0, s['field_length'], s['field_width'],
                                           0.001, Color(r=0.11, g=0.42, b=0.16, a=1.0))])
        self.create_subscription(WorldState, 'world_state', self._on_state, world_state_qos())
        self.get_logger().info(f"Foxglove live view on ws://{s['host']}:{self.server.port}")

    def _on_state(self, msg):
        s = self.settings
        stamp = Timestamp(sec=msg.header.stamp.sec, nsec=msg.header.stamp.nanosec)
        colour = Color(r=0.9, g=0.1, b=0.1, a=1.0) if msg.wall_contact else \
            Color(r=0.75, g=0.22, b=0.17, a=1.0)
        robot = SceneEntity(id='robot', frame_id='field', timestamp=stamp, cubes=[
            _cube(msg.robot.x, msg.robot.y, s['robot_size'], s['robot_size'], s['robot_size'],
                  colour, msg.robot.theta)])
        d = s['ball_diameter']
        ball = SceneEntity(id='ball', frame_id='field', timestamp=stamp, spheres=[
            SpherePrimitive(pose=Pose(position=Vector3(x=msg.ball.x, y=msg.ball.y, z=d / 2),
                                      orientation=_yaw(0.0)),
                            size=Vector3(x=d, y=d, z=d), color=Color(r=1.0, g=0.44, b=0.24,
                                                                     a=1.0))])
        self.scene.log(SceneUpdate(entities=[self.field, robot, ball]))
        self.state.log({'episode': msg.episode, 'step': msg.step, 'robot_x': msg.robot.x,
                        'robot_y': msg.robot.y, 'robot_theta': msg.robot.theta,
                        'ball_x': msg.ball.x, 'ball_y': msg.ball.y,
                        'wall_contact': msg.wall_contact})

    def destroy_node(self):
        """Stop the server, then destroy the node."""
        self.server.stop()
        super().destroy_node()


def main(args=None):
    """Run the live view until shut down."""
    return spin_node(LiveViewNode, args)


if __name__ == '__main__':
    sys.exit(main())
