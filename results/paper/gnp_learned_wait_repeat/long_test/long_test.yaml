# Arm (t)'s runs on the long test's 1,000 episodes (seed, count and steps of config/
# experiments/long_test.yaml), in the test mode and exploring without learning online
# (docs/results.md, arm (t)); from the repository's root:
#   ros2 run fgnp_evolver sensitivity \
#     --config results/paper/gnp_learned_wait_repeat/long_test/long_test.yaml \
#     --out results/paper/gnp_learned_wait_repeat/long_test
# A diagnosis of runs already measured; it joins `make long-test` when the arm has its five.
name: long_test_arm_t
episodes:
  seed: 20261216
  count: 1000
  steps: 1000
  learn: true
  epsilon: 0.05
controllers:
  t_0: {kind: genome, path: results/paper/gnp_learned_wait_repeat/seed_0/best.json}
  t_1: {kind: genome, path: results/paper/gnp_learned_wait_repeat/seed_1/best.json}
  t_2: {kind: genome, path: results/paper/gnp_learned_wait_repeat/seed_2/best.json}
variants:
  test_mode: {}                            # the held-out test's mode
  exploring_not_learning: {learn: false}   # epsilon 0.05, the models frozen
