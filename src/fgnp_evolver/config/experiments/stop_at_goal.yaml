# What approach_field does past its goal: the runs of arms (r) and (t), whose learned nodes
# include approach_field, on the experiment's own 100 held-out episodes (seed, count and steps
# of paper.yaml's held_out), in its test mode (learning online, epsilon 0.05: the held-out
# figures, reproduced), and with approach_field standing still once it has arrived within
# 12 cm of the ball (`stop_at_goal`, set in every genome for that variant), where it otherwise
# acts by rules no training episode fired; both frozen and greedy too, as in evolution.
# `make stop-at-goal` (ros2 run fgnp_evolver sensitivity --config .../stop_at_goal.yaml)
# writes results/stop_at_goal. A diagnosis of runs evolved without the key: nothing is picked,
# tuned or scored by it; arm (x) is evolved with it.
name: stop_at_goal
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
  test_mode: {}                                          # the held-out test's mode
  approach_stops: {stop_at_goal: [approach_field]}       # it stands still once arrived
  frozen: {learn: false, epsilon: 0.0}                   # as in evolution: frozen and greedy
  frozen_approach_stops: {learn: false, epsilon: 0.0, stop_at_goal: [approach_field]}
