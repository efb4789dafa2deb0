# The learned arm, resampled (issue 21): config/evolve_learned_judged.yaml's node set and
# ranking, with the top 10 of every generation played on 10 more episodes before breeding and
# 10 finalists for the final pick in place of 5. Why: arm (i)'s best programs lock up against
# a wall in 2 to 5 of 100 development episodes, also frozen and greedy as in evolution (a loop
# of nodes that leave the command as it is: ball_distance and wall_distance judging a near
# ball and a near wall for ever, hold_ball with avoid_west beside a ball by the wall), and 3
# episodes a generation see that in one evaluation in 7 to 17; 13 see it in one in 4 to 2.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_resampled.yaml
# Every other value is config/evolve.yaml's; the node types below replace its own.
selection:
  spread_penalty: 0.5
  resample_top: 10           # individuals, by the generation's order
  resample_episodes: 10      # more episodes each, new every generation
validation:
  finalists: 10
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
  judgement_sets:
    ball_distance:           # m: hold_ball below 30 cm (it closes in at S1 and circles),
      - {name: near, points: [0.30, 0.30, 0.31]}       # approach_field beyond 31 cm
      - {name: middle, points: [0.30, 0.31, 0.50]}
      - {name: far, points: [0.31, 0.50, 0.50]}
