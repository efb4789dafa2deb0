# The learned arm, judged (issue 21): config/evolve_learned_field.yaml's node types with twice
# its judgements of distance and half the paper's instances (the six types all kept). Why:
# of 10 runs of arms (g) and (h), 2 composed; the others loop on hold_ball and the paper's
# pursuit (35 to 45 % of their steps) and never judge a wall before holding the ball, and the
# composition that does (wall near: escape_wall; ball near: hold_ball; else approach_field)
# touches no wall on 100 development episodes. A random program's chance of reaching a
# processing node through a judgement of distance grows with their share of the nodes.
#   approach_field approach the ball anywhere on the field: brake beside it, back off a wall
#   hold_ball      circle the ball at about 8 cm without touching it
#   escape_wall    turn away from a near wall and leave the band, on the spot where it must
#   ball_distance  judge the distance to the ball: near (< 30 cm), middle, far
#   wall_distance  judge the distance to the nearest wall: near (< 18 cm), middle, far
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_judged.yaml
# Every other value is config/evolve_learned_field.yaml's (extends);
# the node types below replace its own.
extends: evolve_learned_field.yaml
genome:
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
