# Random initial genomes of the paper's arm: GNP with the pre-trained Fuzzy-RL node.
# `instances`: how many nodes of each type an individual has (the paper had to raise these
# before evolution succeeded). `time_range`: execution times of processing nodes, drawn
# uniformly, in control steps (inclusive).
instances:
  ball_angle: 4
  nearest_wall: 4
  avoid_north: 2
  avoid_east: 2
  avoid_south: 2
  avoid_west: 2
  speed: 4
  fuzzy_rl: 4
time_range: [1, 5]
fuzzy_rl_model: pursuit_default
