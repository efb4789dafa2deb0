# The learned arm, walls seen (issue 21): config/evolve_learned_steady.yaml's node set and
# ranking with approach_field for approach_ball. Why: arm (g)'s failing runs drive
# approach_ball, trained on an open field, into a wall it faces (seed 0's held-out contacts:
# 150 steps in one episode), and a square robot flush with a wall cannot turn on the spot;
# approach_field reads the nearest wall too, is trained on the real field with starts by the
# walls and facing them, and can back off. The learned nodes:
#   approach_field approach the ball anywhere on the field: brake beside it, back off a wall
#   hold_ball      circle the ball at about 8 cm without touching it
#   escape_wall    turn away from a near wall and leave the band, on the spot where it must
#   ball_distance  judge the distance to the ball: near (< 30 cm), middle, far
#   wall_distance  judge the distance to the nearest wall: near (< 18 cm), middle, far
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_field.yaml
# Every other value is config/evolve_learned_steady.yaml's (extends);
# the node types below replace its own.
extends: evolve_learned_steady.yaml
genome:
  instances:
    ball_angle: 4            # the paper's six and its two judgements
    nearest_wall: 4
    avoid_north: 2
    avoid_east: 2
    avoid_south: 2
    avoid_west: 2
    speed: 4
    fuzzy_rl: 4
    ball_distance: 4         # m: hold_ball below 30 cm, approach_field beyond 31 cm
    wall_distance: 4
    approach_field: 4
    hold_ball: 4
    escape_wall: 4
