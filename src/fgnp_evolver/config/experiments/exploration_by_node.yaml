# What each learned node type's exploration costs in the test mode: the runs of arms (r) and
# (t) (learned nodes fuzzy_rl, approach_field, hold_ball and escape_wall) on the experiment's
# own 100 held-out episodes (seed, count and steps of paper.yaml's held_out), in its test mode
# (learning online, epsilon 0.05: the held-out figures, reproduced), with one learned type at
# a time greedy and frozen (`frozen_types`, set in every genome for that variant) while the
# others explore and learn, with all four so, and frozen and greedy as in evolution.
# `make exploration-by-node` (ros2 run fgnp_evolver sensitivity --config
# .../exploration_by_node.yaml) writes results/exploration_by_node. A diagnosis of figures
# already measured: nothing is picked, tuned or scored by it, and the experiment's held-out
# test stays in its test mode.
name: exploration_by_node
episodes:
  seed: 20261212
  count: 100
  steps: 1000
  learn: true
  epsilon: 0.05
controllers:
  r_0: {kind: genome, path: results/paper/gnp_learned_restarts/seed_0/best.json}
  r_1: {kind: genome, path: results/paper/gnp_learned_restarts/seed_1/best.json}
  r_2: {kind: genome, path: results/paper/gnp_learned_restarts/seed_2/best.json}
  r_3: {kind: genome, path: results/paper/gnp_learned_restarts/seed_3/best.json}
  r_4: {kind: genome, path: results/paper/gnp_learned_restarts/seed_4/best.json}
  t_0: {kind: genome, path: results/paper/gnp_learned_wait_repeat/seed_0/best.json}
  t_1: {kind: genome, path: results/paper/gnp_learned_wait_repeat/seed_1/best.json}
  t_2: {kind: genome, path: results/paper/gnp_learned_wait_repeat/seed_2/best.json}
  t_3: {kind: genome, path: results/paper/gnp_learned_wait_repeat/seed_3/best.json}
  t_4: {kind: genome, path: results/paper/gnp_learned_wait_repeat/seed_4/best.json}
variants:
  test_mode: {}                                       # the held-out test's mode
  fuzzy_rl_frozen: {frozen_types: [fuzzy_rl]}
  approach_field_frozen: {frozen_types: [approach_field]}
  hold_ball_frozen: {frozen_types: [hold_ball]}
  escape_wall_frozen: {frozen_types: [escape_wall]}
  all_four_frozen: {frozen_types: [fuzzy_rl, approach_field, hold_ball, escape_wall]}
  frozen: {learn: false, epsilon: 0.0}                # as in evolution: frozen and greedy
