# The claims against the world (issue 21): fixed controllers on the same episodes in the
# default world and with one setting changed at a time, then combined. `make sensitivity`
# (ros2 run fgnp_evolver sensitivity --config <share>/config/experiments/sensitivity.yaml)
# writes results/sensitivity/sensitivity.md and .json. Episodes: a seed of their own,
# never a run's or the experiment's held-out seed; GNP controllers in test mode.
name: sensitivity
episodes:
  seed: 20261215
  count: 30
  steps: 1000
  learn: true
  epsilon: 0.05
controllers:
  example: {kind: example}                 # the paper's nodes: pursuit with wall avoidance
  fuzzy_rl_only: {kind: fuzzy_rl_only}     # arm (c)
  rules: {kind: rules}                     # arm (d)
  gnp_fuzzy_rl: {kind: arm, arm: gnp_fuzzy_rl, results: results/paper}       # (a)
  gnp_no_fuzzy_rl: {kind: arm, arm: gnp_no_fuzzy_rl, results: results/paper}  # (b)
  cmaes_network: {kind: arm, arm: cmaes_network, results: results/paper}      # (e)
  gnp_learned: {kind: arm, arm: gnp_learned, results: results/paper}          # (f)
  gnp_orbit: {kind: arm, arm: gnp_orbit, results: results/paper}
  gnp_learned_judged: {kind: arm, arm: gnp_learned_judged, results: results/paper}  # (i)
  gnp_learned_stop: {kind: arm, arm: gnp_learned_stop, results: results/paper}      # (k)
variants:
  default: {}
  grip_4: {max_acceleration: 4.0}          # m/s^2 (default 8)
  grip_16: {max_acceleration: 16.0}
  grip_30: {max_acceleration: 30.0}
  grip_60: {max_acceleration: 60.0}
  rolling_0.15: {ball_rolling_resistance: 0.15}   # default 0.05
  rolling_0.3: {ball_rolling_resistance: 0.3}
  ball_bounce_0.4: {ball_elasticity: 0.4}  # default 0.8
  wall_bounce_0.4: {wall_elasticity: 0.4}  # default 0.9
  robot_bounce_0: {robot_elasticity: 0.0}  # default 0.3
  robot_bounce_0.8: {robot_elasticity: 0.8}
  friction_0.1: {friction: 0.1}            # default 0.4
  friction_1.0: {friction: 1.0}
  ball_mass_0.1: {ball_mass: 0.1}          # kg (default 0.046)
  corners: {corner_triangles: true}
  middle_league: {field_length: 2.2, field_width: 1.8}
  kicked_ball: {ball_mode: kicked}
  grippy_slow_ball: {max_acceleration: 30.0, ball_rolling_resistance: 0.3, friction: 1.0}
