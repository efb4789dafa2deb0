"""The live view with a real WebSocket client speaking the Foxglove protocol."""

import asyncio
import json
import socket
import struct

from conftest import wait_for
from fgnp_msgs.msg import WorldState
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import QoSProfile, ReliabilityPolicy
import websockets


def free_port():
    with socket.socket() as probe:
        probe.bind(('127.0.0.1', 0))
        return probe.getsockname()[1]


async def watch(port, want):
    """Connect, subscribe to every channel, return (channels, JSON states received)."""
    async with websockets.connect(f'ws://127.0.0.1:{port}',
                                  subprotocols=['foxglove.sdk.v1', 'foxglove.websocket.v1'],
                                  open_timeout=20) as ws:
        channels = {}
        states = []
        subscribed = {}
        while len(states) < want:
            frame = await asyncio.wait_for(ws.recv(), timeout=20)
            if isinstance(frame, str):
                message = json.loads(frame)
                if message.get('op') == 'advertise':
                    for channel in message['channels']:
                        channels[channel['id']] = channel
                        subscribed[len(subscribed) + 1] = channel
                    await ws.send(json.dumps({'op': 'subscribe', 'subscriptions': [
                        {'id': k, 'channelId': c['id']} for k, c in subscribed.items()]}))
                continue
            if frame[0] != 0x01:
                continue
            subscription, = struct.unpack_from('<I', frame, 1)
            payload = frame[13:]
            if subscribed[subscription]['topic'] == '/fgnp/state':
                states.append(json.loads(payload))
        return channels, states


def test_the_live_view_shows_the_robot_where_world_state_says(processes):
    port = free_port()
    view = processes.start('ros2', 'run', 'fgnp_sim', 'live_view', '--ros-args', '-r',
                           '__ns:=/live1', '-p', f'port:={port}')
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node('live_publisher', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    publisher = node.create_publisher(WorldState, '/live1/world_state',
                                      QoSProfile(depth=100,
                                                 reliability=ReliabilityPolicy.RELIABLE))
    try:
        wait_for(lambda: publisher.get_subscription_count() > 0, 'the live view',
                 lambda t: executor.spin_once(timeout_sec=t))
        published = []

        async def scenario():
            client = asyncio.ensure_future(watch(port, 5))
            step = 0
            while not client.done():
                msg = WorldState(episode=2, step=step, wall_contact=step % 2 == 1)
                msg.robot.x, msg.robot.y, msg.robot.theta = 0.1 * step, -0.2, 0.3
                msg.ball.x, msg.ball.y = 0.5, 0.01 * step
                publisher.publish(msg)
                published.append(msg)
                step += 1
                await asyncio.sleep(0.1)
                assert step < 600, 'the client got no states'
            return client.result()
        channels, states = asyncio.run(scenario())
    finally:
        executor.remove_node(node)
        node.destroy_node()
        executor.shutdown()
        rclpy.try_shutdown(context=context)
    schemas = {c['topic']: c.get('schemaName') for c in channels.values()}
    assert schemas['/fgnp/scene'] == 'foxglove.SceneUpdate'
    by_step = {m.step: m for m in published}
    for state in states:
        sent = by_step[state['step']]
        assert (state['robot_x'], state['robot_y'], state['robot_theta']) == \
            pytest.approx((sent.robot.x, sent.robot.y, sent.robot.theta))
        assert (state['ball_x'], state['ball_y']) == pytest.approx((sent.ball.x, sent.ball.y))
        assert state['wall_contact'] == sent.wall_contact
    code, _, err = processes.stop(view)
    assert code == 0, err
