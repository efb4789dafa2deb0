# Where the held-out test's rare wall contacts come from: the runs of the orbit variant (the
# main job then), arms (k), (l) and (n), on the experiment's own 100 held-out episodes (seed, count
# and steps of paper.yaml's held_out), in its test mode (learning online, epsilon 0.05: the
# held-out figures, reproduced), without exploration (epsilon 0), and frozen and greedy.
# `make exploration` (ros2 run fgnp_evolver sensitivity --config .../exploration.yaml)
# writes results/exploration. A diagnosis of figures already measured: nothing is picked,
# tuned or scored by it, and the experiment's held-out test stays in its test mode.
name: exploration
episodes:
  seed: 20261212
  count: 100
  steps: 1000
  learn: true
  epsilon: 0.05
controllers:
  rules: {kind: rules}                     # arm (d), which does not explore
  orbit_0: {kind: genome, path: results/paper/gnp_orbit/seed_0/best.json}
  orbit_1: {kind: genome, path: results/paper/gnp_orbit/seed_1/best.json}
  orbit_2: {kind: genome, path: results/paper/gnp_orbit/seed_2/best.json}
  orbit_3: {kind: genome, path: results/paper/gnp_orbit/seed_3/best.json}
  orbit_4: {kind: genome, path: results/paper/gnp_orbit/seed_4/best.json}
  n_0: {kind: genome, path: results/paper/gnp_learned_core/seed_0/best.json}
  n_1: {kind: genome, path: results/paper/gnp_learned_core/seed_1/best.json}
  n_2: {kind: genome, path: results/paper/gnp_learned_core/seed_2/best.json}
  n_3: {kind: genome, path: results/paper/gnp_learned_core/seed_3/best.json}
  n_4: {kind: genome, path: results/paper/gnp_learned_core/seed_4/best.json}
  k_0: {kind: genome, path: results/paper/gnp_learned_stop/seed_0/best.json}
  k_1: {kind: genome, path: results/paper/gnp_learned_stop/seed_1/best.json}
  k_2: {kind: genome, path: results/paper/gnp_learned_stop/seed_2/best.json}
  k_3: {kind: genome, path: results/paper/gnp_learned_stop/seed_3/best.json}
  k_4: {kind: genome, path: results/paper/gnp_learned_stop/seed_4/best.json}
  l_0: {kind: genome, path: results/paper/gnp_learned_wait/seed_0/best.json}
  l_1: {kind: genome, path: results/paper/gnp_learned_wait/seed_1/best.json}
  l_2: {kind: genome, path: results/paper/gnp_learned_wait/seed_2/best.json}
  l_3: {kind: genome, path: results/paper/gnp_learned_wait/seed_3/best.json}
  l_4: {kind: genome, path: results/paper/gnp_learned_wait/seed_4/best.json}
variants:
  test_mode: {}                            # the held-out test's mode
  no_exploration: {epsilon: 0.0}           # learning online, always the greedy action
  frozen: {learn: false, epsilon: 0.0}     # as in evolution: frozen and greedy
