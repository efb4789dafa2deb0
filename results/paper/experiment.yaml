name: paper
seeds:
- 0
- 1
- 2
- 3
- 4
evolve: {}
held_out:
  seed: 20261212
  episodes: 100
  steps: 1000
  learn: true
  epsilon: 0.05
showcase: gnp_learned_stop_at_goal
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
  gnp_orbit_restarts:
    kind: evolve
    config: evolve_orbit_restarts.yaml
  cmaes_network:
    kind: evolve
    config: evolve_cmaes.yaml
  gnp_learned:
    kind: evolve
    config: evolve_learned.yaml
  gnp_learned_steady:
    kind: evolve
    config: evolve_learned_steady.yaml
  gnp_learned_field:
    kind: evolve
    config: evolve_learned_field.yaml
  gnp_learned_judged:
    kind: evolve
    config: evolve_learned_judged.yaml
  gnp_learned_stop:
    kind: evolve
    config: evolve_learned_stop.yaml
  gnp_learned_wait:
    kind: evolve
    config: evolve_learned_wait.yaml
  gnp_learned_core:
    kind: evolve
    config: evolve_learned_core.yaml
  gnp_learned_restarts:
    kind: evolve
    config: evolve_learned_restarts.yaml
  gnp_learned_wait_repeat:
    kind: evolve
    config: evolve_learned_wait_repeat.yaml
  gnp_learned_stop_at_goal:
    kind: evolve
    config: evolve_learned_stop_at_goal.yaml
  fuzzy_rl_only:
    kind: fuzzy_rl_only
  hand_written:
    kind: rules
