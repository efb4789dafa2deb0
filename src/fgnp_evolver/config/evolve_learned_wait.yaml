# The learned arm with a wait that ends (issue 21): config/evolve_learned_stop.yaml (arm (k):
# arm (j) with genome.idle: stop) with genome.idle_wait: 30, so a standstill lasts at most 30
# control steps (0.5 s) in a row; then the kept speed level and steering drive again until a
# node gives a command. Why: arm (k)'s standstills never end in a world that does not change
# (the ball is passive), so evolution used them to park by a wall facing away, where
# Algorithm 1 pays Fa1 = 20 a step standing or moving (seeds 2 and 4: 12 held-out episodes
# each, up to 1.3 m from the ball), and to stop inside the 15 cm band (seed 1). A wait that
# ends leaves the robot no standstill longer than a brake, so a hold beside the ball has to be
# one of the learned behaviours (hold_ball circles the ball at S1, where Algorithm 1 pays
# Fa2), as the paper's robot, which cannot stand, has to. The price: once a wait is over, a
# loop of nodes that decide nothing drives the kept command, as in arm (j), and can press the
# robot against a wall again; evolution has to keep such loops out.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_wait.yaml
# Every other value is config/evolve.yaml's; the node types below replace its own.
selection:
  spread_penalty: 0.5
  resample_top: 10           # individuals, by the generation's order
  resample_episodes: 10      # more episodes each, new every generation
validation:
  finalists: 10
genome:
  idle: stop                 # a step no node gives a command: stand still,
  idle_wait: 30              # for at most 30 steps in a row (0.5 s)
  instances:
    ball_angle: 2            # the paper's six and its two judgements, half as many
    nearest_wall: 2
    avoid_north: 1
    avoid_east: 1
    avoid_south: 1
    avoid_west: 1
    speed: 2
    fuzzy_rl: 2
    ball_distance: 8         # the judgements of distance, twice as many
    wall_distance: 8
    approach_field: 4
    hold_ball: 4
    escape_wall: 4
  judgement_sets:
    ball_distance:           # m: hold_ball below 30 cm (it closes in at S1 and circles),
      - {name: near, points: [0.30, 0.30, 0.31]}       # approach_field beyond 31 cm
      - {name: middle, points: [0.30, 0.31, 0.50]}
      - {name: far, points: [0.31, 0.50, 0.50]}
