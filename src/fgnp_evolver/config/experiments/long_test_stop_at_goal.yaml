# Arm (x)'s finished runs on the long test's 1,000 further episodes (long_test.yaml's seed,
# count and steps), in the test mode: how often they touch a wall when 100 held-out episodes
# do not tell. `ros2 run fgnp_evolver sensitivity --config .../long_test_stop_at_goal.yaml
# --out results/long_test_stop_at_goal` (3.1 min here beside an evolution). A diagnosis:
# nothing is picked, tuned or scored by it.
name: long_test_stop_at_goal
episodes:
  seed: 20261216
  count: 1000
  steps: 1000
  learn: true
  epsilon: 0.05
controllers:
  x_0: {kind: genome, path: results/paper/gnp_learned_stop_at_goal/seed_0/best.json}
  x_1: {kind: genome, path: results/paper/gnp_learned_stop_at_goal/seed_1/best.json}
  x_2: {kind: genome, path: results/paper/gnp_learned_stop_at_goal/seed_2/best.json}
  x_3: {kind: genome, path: results/paper/gnp_learned_stop_at_goal/seed_3/best.json}
  x_4: {kind: genome, path: results/paper/gnp_learned_stop_at_goal/seed_4/best.json}
variants:
  test_mode: {}                            # the held-out test's mode
