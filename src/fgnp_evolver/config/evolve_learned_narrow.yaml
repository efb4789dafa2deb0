# The learned arm whose hold_ball explores among its 2 best actions, evolved up to 8 times (issue
# 21): config/evolve_learned_wait_repeat.yaml (arm (t)) with genome.behaviour_models hold_ball:
# hold_ball_narrow (hold_ball's recipe trained with `--candidates 2`: the same q-values and
# greedy policy, each trained rule keeping 2 candidate actions for exploring in test mode, not 3)
# and restarts.runs: 8. Why: on the 100 held-out episodes hold_ball's exploration costs (t)'s
# five runs 663 to 1,354 an episode, nearly all of it Algorithm 1's moving-away penalty (make
# exploration-by-node), and 8 of (t)'s 11 missed picks touched no wall on their pick episodes and
# missed the bar by fitness alone (2,443 to 3,933). hold_ball alone from its own starts,
# exploring at epsilon 0.05: the distance grows on 3.8 % of the steps, 7.1 % with 3 candidates
# (greedy 1 %). Evolution plays greedy and frozen, so evolutions 0 to 3 of a seed are (t)'s,
# and only the test-mode pick and held-out play differ; evolutions 4 to 7 are new (restart
# seeds), for the seeds whose first four picks all miss the bar.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_narrow.yaml
# Every other value is config/evolve_learned_wait_repeat.yaml's (extends), its node types too.
extends: evolve_learned_wait_repeat.yaml
genome:
  behaviour_models:
    hold_ball: hold_ball_narrow   # explores among its 2 best actions in test mode, not 3
restarts:
  runs: 8                    # at most 8 evolutions; the first whose pick meets the bar
