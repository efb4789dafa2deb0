# Parameters of the sim node (ros2 run fgnp_sim sim --ros-args --params-file sim.yaml).
# SI units (REP 103). The node's parameter descriptors state each unit and range.
# The wildcard applies to a sim node in any namespace.
/**:
  ros__parameters:
    mode: realtime              # realtime (timer) or lockstep (one step per cmd_vel)
    control_period: 0.016666666666666666   # s, 1/60
    substeps: 4                 # physics substeps per control step (1/240 s each)
    max_steps: 1000             # control steps per episode, 0 for unlimited
    seed: 0                     # seed of the episode started at start-up
    ball_mode: passive          # passive, or kicked (random impulses from the seed)
    kick_rate: 0.5              # 1/s, kicked mode
    kick_speed: 1.0             # m/s, kicked mode
    publish_clock: true         # publish /clock for use_sim_time
    use_stamped_velocity: false # cmd_vel as geometry_msgs/TwistStamped instead of Twist
    command_timeout: 0.5        # s, realtime: stop when no cmd_vel came for this long
    field_length: 1.5           # m, along x
    field_width: 1.3            # m, along y
    corner_triangles: false
    corner_size: 0.07           # m
    robot_size: 0.075           # m, MiroSot cube
    robot_mass: 0.5             # kg
    wheel_base: 0.065           # m
    max_wheel_speed: 2.0        # m/s
    max_linear_speed: 2.0       # m/s
    max_angular_speed: 20.0     # rad/s
    max_acceleration: 8.0       # m/s^2
    ball_diameter: 0.0427       # m, golf ball
    ball_mass: 0.046            # kg
    ball_rolling_resistance: 0.05
    ball_elasticity: 0.8
    wall_elasticity: 0.9
    robot_elasticity: 0.3
    friction: 0.4
    start_wall_clearance: 0.1   # m
    start_separation: 0.3       # m
