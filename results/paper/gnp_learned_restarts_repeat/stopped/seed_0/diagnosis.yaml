# Arm (s) seed 0, evolution 0's pick on 40 episodes of a seed no run uses, in the test mode,
# without exploration and frozen (docs/results.md, arm (s)); from the repository's root:
#   ros2 run fgnp_evolver sensitivity --config results/paper/gnp_learned_restarts_repeat/stopped/seed_0/diagnosis.yaml --out /tmp/arm_s_diagnosis
name: arm_s_diagnosis
episodes:
  seed: 777
  count: 40
  steps: 1000
  learn: true
  epsilon: 0.05
controllers:
  s_0_evolution_0: {kind: genome, path: results/paper/gnp_learned_restarts_repeat/stopped/seed_0/evolution_0/best.json}
variants:
  test_mode: {}
  no_exploration: {epsilon: 0.0}
  frozen: {learn: false, epsilon: 0.0}
