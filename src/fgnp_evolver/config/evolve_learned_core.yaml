# The learned arm of the nodes that compose (issue 21): config/evolve_learned_wait.yaml (arm
# (l)) with only the learned nodes and judgements a hand-wired GNP meets the bar with. Why:
# that GNP (robot within 18 cm of a wall: escape_wall; ball within 30 cm: hold_ball; else
# approach_field; two judgements, nine nodes) scores 4,047 on the 100 held-out episodes in
# test mode, no wall contact, 0.108 m from the ball, while no arm of 40 or more nodes of 13
# types finds it on more than 1 seed of 5. Fewer types, fewer places to get lost: the same
# learned behaviours, the paper's pre-trained pursuit node, and the two judgements, with
# none of the paper's avoid and speed nodes and no nearest_wall or ball_angle.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_core.yaml
# Every other value is config/evolve_learned_wait.yaml's (extends);
# the node types below replace its own.
extends: evolve_learned_wait.yaml
genome:
  instances:
    ball_distance: 6         # m: hold_ball below 30 cm, approach_field beyond 31 cm
    wall_distance: 6         # m: escape_wall within 18 cm
    approach_field: 4
    hold_ball: 4
    escape_wall: 4
    fuzzy_rl: 2              # the paper's pre-trained pursuit node
