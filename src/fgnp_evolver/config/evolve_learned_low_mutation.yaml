# The learned arm of the nodes that compose, mutated gently (issue 21): config/
# evolve_learned_core.yaml (arm (n)) with each connection rewired with probability 0.03 in
# place of the paper's 0.1 (about 1.5 of its 51 connections a mutant, not 5). Why: of 100
# mutants of arm (n) seed 0's best.json at 0.1, 63 % scored over 2,000 worse on 6 common
# episodes (median -5,776: most of the 77 mutants a generation undo a good program); at 0.03,
# 29 % (median 0). Arm (n) seed 1's search never found the composition its selection would
# have ranked first (89 % of 3-episode draws).
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_low_mutation.yaml
# Every other value is config/evolve_learned_core.yaml's (the node types below replace
# config/evolve.yaml's own).
mutation_probability: 0.03   # per connection gene (the paper's 0.1)
selection:
  spread_penalty: 0.5
  resample_top: 10           # individuals, by the generation's order
  resample_episodes: 10      # more episodes each, new every generation
validation:
  finalists: 10
genome:
  idle: stop                 # a step no node gives a command: stand still,
  idle_wait: 30              # for at most 30 steps in a row (0.5 s)
  instances:
    ball_distance: 6         # m: hold_ball below 30 cm, approach_field beyond 31 cm
    wall_distance: 6         # m: escape_wall within 18 cm
    approach_field: 4
    hold_ball: 4
    escape_wall: 4
    fuzzy_rl: 2              # the paper's pre-trained pursuit node
  judgement_sets:
    ball_distance:           # m: hold_ball below 30 cm (it closes in at S1 and circles),
      - {name: near, points: [0.30, 0.30, 0.31]}       # approach_field beyond 31 cm
      - {name: middle, points: [0.30, 0.31, 0.50]}
      - {name: far, points: [0.31, 0.50, 0.50]}
