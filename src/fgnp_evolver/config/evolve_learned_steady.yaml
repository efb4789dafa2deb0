# The learned arm, steadied (issue 21): config/evolve_learned.yaml's node set less its four
# shadow_ball nodes, ranked by the mean over the generation's episodes less half their
# standard deviation (selection.spread_penalty). Why: with shadow_ball a population of loop
# variants on that one node holds as many lottery tickets as it has programs, and the luckiest
# of 3 episodes outranks a composition (docs/results.md, arm (f)); on development episodes
# (seed 777), without shadow_ball and with this penalty, the GA composes hold_ball,
# escape_wall and the two judgements. The learned nodes are those of evolve_learned.yaml:
#   approach_ball  approach the ball fast and brake to S1 beside it
#   hold_ball      circle the ball at about 8 cm without touching it
#   escape_wall    turn away from a near wall and leave the band, on the spot where it must
#   ball_distance  judge the distance to the ball: near (< 30 cm), middle, far
#   wall_distance  judge the distance to the nearest wall: near (< 18 cm), middle, far
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_steady.yaml
# Every other value is config/evolve_learned.yaml's (extends);
# the node types below replace its own.
extends: evolve_learned.yaml
selection:
  spread_penalty: 0.5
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
    ball_distance: 4
    wall_distance: 4
    approach_ball: 4
    hold_ball: 4
    escape_wall: 4
