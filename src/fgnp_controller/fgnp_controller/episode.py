"""One episode in process: the World core and a Program, stepped together without ROS."""

from fgnp_sim.observation import observe


def run_episode(world, program, world_seed, controller_seed, max_steps, poses=None):
    """
    Run one episode; return its states, step 0 (after the reset) to the last.

    `world_seed` places robot and ball (as ResetEpisode.seed does), `controller_seed` drives
    the fuzzy branch draws and exploration (as LoadGenome.seed does), so an episode run here
    and one run over ROS with the same seeds see the same draws.
    """
    robot, ball = poses if poses is not None else (None, None)
    state = world.reset(seed=world_seed, robot=robot, ball=ball, max_steps=max_steps)
    program.reset(controller_seed)
    half_length, half_width = world.half_length, world.half_width
    states = [state]
    step = world.step
    append = states.append
    program_step = program.step
    for _ in range(max_steps):
        observation = observe(state.robot_x, state.robot_y, state.robot_theta,
                              state.ball_x, state.ball_y, half_length, half_width)
        linear, angular = program_step(observation)
        state, _ = step(linear, angular)
        append(state)
    program.finish(observe(state.robot_x, state.robot_y, state.robot_theta, state.ball_x,
                           state.ball_y, half_length, half_width))
    return states
