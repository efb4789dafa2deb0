"""
The WorldState message and the core `State`, both ways, in one place (SI units, field frame).

`fill_world_state` is what the simulator publishes; `state_row` is what the ros backend
scores, the same values in `fgnp_sim.world.STATE_FIELDS` order as the in-process backends.
"""


def fill_world_state(msg, state, stamp_ns):
    """Write a core `State` into a WorldState message (SI units, field frame)."""
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    msg.episode = state.episode
    msg.step = state.step
    msg.robot.x = state.robot_x
    msg.robot.y = state.robot_y
    msg.robot.theta = state.robot_theta
    msg.robot_velocity.linear.x = state.robot_vx
    msg.robot_velocity.linear.y = state.robot_vy
    msg.robot_velocity.angular.z = state.robot_omega
    msg.ball.x = state.ball_x
    msg.ball.y = state.ball_y
    msg.ball_velocity.x = state.ball_vx
    msg.ball_velocity.y = state.ball_vy
    msg.command.linear.x = state.command_linear
    msg.command.angular.z = state.command_angular
    msg.wall_contact = state.wall_contact
    msg.done = state.done
    return msg


def state_row(msg):
    """Return a WorldState message as a row in STATE_FIELDS order (see fgnp_sim.world)."""
    return (msg.episode, msg.step, msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec,
            msg.robot.x, msg.robot.y, msg.robot.theta, msg.robot_velocity.linear.x,
            msg.robot_velocity.linear.y, msg.robot_velocity.angular.z, msg.ball.x, msg.ball.y,
            msg.ball_velocity.x, msg.ball_velocity.y, msg.command.linear.x,
            msg.command.angular.z, float(msg.wall_contact), float(msg.done))
