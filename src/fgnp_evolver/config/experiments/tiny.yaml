# A tiny experiment for CI: two arms, two seeds, few generations.
name: tiny
seeds: [0, 1]
evolve:
  generations: 3
  population: 8
  steps: 60
  hill_climbing: {top: 1, every: 2, stagnation: 0, budget: 2}
  episodes: 1
  validation: {top: 2, episodes: 2, finalists: 2, pick_episodes: 2}
  test: {elites: 2, episodes: 1}
  workers: 2
held_out:
  seed: 7
  episodes: 3
  steps: 60
  learn: true
  epsilon: 0.05
showcase: gnp_orbit          # best.json: the best run of this arm
arms:
  gnp_fuzzy_rl:
    kind: evolve
    genome: genome.yaml
  gnp_no_fuzzy_rl:
    kind: evolve
    genome: genome_no_fuzzy_rl.yaml
  gnp_orbit:
    kind: evolve
    config: evolve.yaml
  cmaes_network:
    kind: evolve
    config: evolve_cmaes.yaml
  gnp_learned:
    kind: evolve
    config: evolve_learned.yaml
  gnp_learned_field:
    kind: evolve
    config: evolve_learned_field.yaml
  gnp_learned_judged:
    kind: evolve
    config: evolve_learned_judged.yaml
  gnp_learned_resampled:
    kind: evolve
    config: evolve_learned_resampled.yaml
  gnp_learned_stop:
    kind: evolve
    config: evolve_learned_stop.yaml
  gnp_learned_wait:
    kind: evolve
    config: evolve_learned_wait.yaml
  gnp_learned_standoff:
    kind: evolve
    config: evolve_learned_standoff.yaml
  gnp_learned_core:
    kind: evolve
    config: evolve_learned_core.yaml
  gnp_learned_restarts:
    kind: evolve
    config: evolve_learned_restarts.yaml
  gnp_learned_stop_at_goal:  # the main job's arm (x)
    kind: evolve
    config: evolve_learned_stop_at_goal.yaml
