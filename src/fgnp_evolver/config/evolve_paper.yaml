# The paper's exact node set (`make evolve-paper`): config/evolve.yaml with only the paper's
# six node types (arm (a) of the experiment, fgnp_controller's config/genome.yaml): the four
# wall-avoidance action generators, the speed rule and the pre-trained Fuzzy-RL pursuit
# node, with the ball-angle and nearest-wall judgements. Its result (README): no evolved
# controller keeps off the walls.
genome:
  instances:
    ball_angle: 4
    nearest_wall: 4
    avoid_north: 2
    avoid_east: 2
    avoid_south: 2
    avoid_west: 2
    speed: 4
    fuzzy_rl: 4
