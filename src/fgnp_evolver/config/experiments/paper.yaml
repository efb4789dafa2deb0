# The paper's claims, measured: `ros2 run fgnp_evolver experiment --config paper.yaml`.
# Every arm is scored by Algorithm 1 on the same held-out episodes, whose seeds come from
# `held_out.seed` (never a run seed), in the controller's test mode for the GNP arms.
name: paper
seeds: [0, 1, 2, 3, 4]       # one evolution per seed for every evolving arm
evolve: {}                   # overrides of config/evolve.yaml for every run (paper settings)
held_out:
  seed: 20261212
  episodes: 100
  steps: 1000
  learn: true                # the controller's test mode: epsilon-greedy, online learning
  epsilon: 0.05
# results/paper/best.json (and its pictures and bag): the best run of this arm on the
# held-out episodes, among those with no wall contact if any: arm (x), the main job's
# system; the claims are measured on arm (a) all the same.
showcase: gnp_learned_stop_at_goal  # the main job's arm
arms:
  gnp_fuzzy_rl:              # (a) the paper's system
    kind: evolve
    genome: genome.yaml
  gnp_no_fuzzy_rl:           # (b) the same GNP with steering actions in place of Fuzzy-RL
    kind: evolve
    genome: genome_no_fuzzy_rl.yaml
  gnp_orbit:                 # variant, not the paper's: (a)'s nodes plus orbit and ball_distance
    kind: evolve             # (config/evolve.yaml; the main job before arm (x))
    config: evolve.yaml
  gnp_orbit_restarts:        # (u) the orbit variant evolved again, at most 4 times, until the
    kind: evolve             # final pick meets the bar on the pick episodes
    config: evolve_orbit_restarts.yaml
  cmaes_network:             # (e) CMA-ES over a small neural controller, the same budget
    kind: evolve
    config: evolve_cmaes.yaml
  gnp_learned:               # (f) (a)'s nodes plus pre-trained Fuzzy-RL behaviours and two
    kind: evolve             # judgements, no hand-written behaviour node
    config: evolve_learned.yaml
  gnp_learned_steady:        # (g) (f) less shadow_ball, ranked by the mean less half the
    kind: evolve             # episodes' standard deviation
    config: evolve_learned_steady.yaml
  gnp_learned_field:         # (h) (g) with approach_field, which sees the walls, for
    kind: evolve             # approach_ball
    config: evolve_learned_field.yaml
  gnp_learned_judged:        # (i) (h) with twice its judgements of distance and half the
    kind: evolve             # paper's instances
    config: evolve_learned_judged.yaml
  gnp_learned_resampled:     # (j) (i) with its top 10 played on 10 more episodes every
    kind: evolve             # generation, and 10 finalists for the pick
    config: evolve_learned_resampled.yaml
  gnp_learned_stop:          # (k) (j) with genome.idle: stop (a step no node gives a command
    kind: evolve             # stops the robot)
    config: evolve_learned_stop.yaml
  gnp_learned_wait:          # (l) (k) with genome.idle_wait: 30 (a standstill lasts at most
    kind: evolve             # 30 steps in a row, then the kept command drives again)
    config: evolve_learned_wait.yaml
  gnp_learned_standoff:      # (m) (l) with stand_off, a learned hold of a ball by a wall,
    kind: evolve             # and ball_wall_distance, the judgement that chooses it
    config: evolve_learned_standoff.yaml
  gnp_learned_core:          # (n) (l) with only the learned nodes, fuzzy_rl and the two
    kind: evolve             # judgements a hand-wired GNP meets the bar with
    config: evolve_learned_core.yaml
  gnp_learned_low_mutation:  # (o) (n) with each connection rewired with probability 0.03,
    kind: evolve             # not the paper's 0.1
    config: evolve_learned_low_mutation.yaml
  gnp_learned_one_step:      # (p) (n) with every processing node acting for 1 step, not 1
    kind: evolve             # to 5
    config: evolve_learned_one_step.yaml
  gnp_learned_repeat:        # (q) (p) with a judgement-only cycle running the last
    kind: evolve             # processing node again, not its command blind
    config: evolve_learned_repeat.yaml
  gnp_learned_restarts:      # (r) (n) evolved again, at most 4 times, until the final
    kind: evolve             # pick meets the bar on the pick episodes
    config: evolve_learned_restarts.yaml
  gnp_learned_restarts_repeat:  # (s) (r) with a judgement-only cycle running the last
    kind: evolve             # processing node again, not a standstill and then its command
    config: evolve_learned_restarts_repeat.yaml
  gnp_learned_wait_repeat:   # (t) (r) with a judgement-only cycle's pause ending in the last
    kind: evolve             # processing node acting again, not its command blind
    config: evolve_learned_wait_repeat.yaml
  gnp_learned_validated_test:  # (v) (t) with the validation episodes played in the test
    kind: evolve             # mode, so the finalists are ordered by how they do there
    config: evolve_learned_validated_test.yaml
  gnp_learned_narrow:        # (w) (t) with hold_ball exploring among its 2 best actions in
    kind: evolve             # test mode, evolved again at most 8 times
    config: evolve_learned_narrow.yaml
  gnp_learned_stop_at_goal:  # (x) (w) with approach_field standing still once it has
    kind: evolve             # arrived within 12 cm of the ball
    config: evolve_learned_stop_at_goal.yaml
  fuzzy_rl_only:             # (c) the pre-trained pursuit system alone, with the speed rule
    kind: fuzzy_rl_only
  hand_written:              # (d) the shadowing rules (fgnp_evolver.baselines.RuleController)
    kind: rules
