# How reliable "meets the bar" is: the rules, the orbit variant's five runs and every learned run
# that met the bar on its pick or held-out episodes (arm (r)'s seeds 0 and 2
# are arm (n)'s), on 1,000 further episodes of a seed of their own (never a run's, the
# held-out test's or the sensitivity command's), in the test mode, without exploration, and
# with the learned nodes learning online only where they see what their reward holds
# (online_learning: where_seen; rules and orbit runs, which have no such node, play as in
# the test mode).
# `make long-test` (ros2 run fgnp_evolver sensitivity --config .../long_test.yaml) writes
# results/long_test. The held-out 100 episodes stay the experiment's measure; this says how
# often a wall contact rarer than one in 100 episodes comes.
name: long_test
episodes:
  seed: 20261216
  count: 1000
  steps: 1000
  learn: true
  epsilon: 0.05
controllers:
  rules: {kind: rules}                     # arm (d)
  orbit_0: {kind: genome, path: results/paper/gnp_orbit/seed_0/best.json}
  orbit_1: {kind: genome, path: results/paper/gnp_orbit/seed_1/best.json}
  orbit_2: {kind: genome, path: results/paper/gnp_orbit/seed_2/best.json}
  orbit_3: {kind: genome, path: results/paper/gnp_orbit/seed_3/best.json}
  orbit_4: {kind: genome, path: results/paper/gnp_orbit/seed_4/best.json}
  g_2: {kind: genome, path: results/paper/gnp_learned_steady/seed_2/best.json}
  k_0: {kind: genome, path: results/paper/gnp_learned_stop/seed_0/best.json}
  k_3: {kind: genome, path: results/paper/gnp_learned_stop/seed_3/best.json}
  l_1: {kind: genome, path: results/paper/gnp_learned_wait/seed_1/best.json}
  l_3: {kind: genome, path: results/paper/gnp_learned_wait/seed_3/best.json}
  n_0: {kind: genome, path: results/paper/gnp_learned_core/seed_0/best.json}
  n_2: {kind: genome, path: results/paper/gnp_learned_core/seed_2/best.json}
  r_1: {kind: genome, path: results/paper/gnp_learned_restarts/seed_1/best.json}
  r_3: {kind: genome, path: results/paper/gnp_learned_restarts/seed_3/best.json}
  r_4: {kind: genome, path: results/paper/gnp_learned_restarts/seed_4/best.json}
  p_0: {kind: genome, path: results/paper/gnp_learned_one_step/seed_0/best.json}
  p_1: {kind: genome, path: results/paper/gnp_learned_one_step/seed_1/best.json}
  t_0: {kind: genome, path: results/paper/gnp_learned_wait_repeat/seed_0/best.json}
  t_1: {kind: genome, path: results/paper/gnp_learned_wait_repeat/seed_1/best.json}
  t_2: {kind: genome, path: results/paper/gnp_learned_wait_repeat/seed_2/best.json}
  t_3: {kind: genome, path: results/paper/gnp_learned_wait_repeat/seed_3/best.json}
variants:
  test_mode: {}                            # the held-out test's mode
  no_exploration: {epsilon: 0.0}           # learning online, always the greedy action
  learning_where_seen: {online_learning: where_seen}  # no learning in the band by blind nodes
