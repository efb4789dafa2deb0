# The ablation "GNP without the Fuzzy-RL node": the same individual with simple steering
# action nodes (turn_left, go_straight, turn_right) in place of the fuzzy_rl nodes,
# otherwise identical to genome.yaml.
instances:
  ball_angle: 4
  nearest_wall: 4
  avoid_north: 2
  avoid_east: 2
  avoid_south: 2
  avoid_west: 2
  speed: 4
  turn_left: 2
  go_straight: 1
  turn_right: 2
time_range: [1, 5]
fuzzy_rl_model: pursuit_default
