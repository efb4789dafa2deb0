# The learned arm, resampled (issue 21): config/evolve_learned_judged.yaml's node set and
# ranking, with the top 10 of every generation played on 10 more episodes before breeding and
# 10 finalists for the final pick in place of 5. Why: arm (i)'s best programs lock up against
# a wall in 2 to 5 of 100 development episodes, also frozen and greedy as in evolution (a loop
# of nodes that leave the command as it is: ball_distance and wall_distance judging a near
# ball and a near wall for ever, hold_ball with avoid_west beside a ball by the wall), and 3
# episodes a generation see that in one evaluation in 7 to 17; 13 see it in one in 4 to 2.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_resampled.yaml
# Every other value is config/evolve_learned_judged.yaml's (extends), its node types too.
extends: evolve_learned_judged.yaml
selection:
  resample_top: 10           # individuals, by the generation's order
  resample_episodes: 10      # more episodes each, new every generation
validation:
  finalists: 10
