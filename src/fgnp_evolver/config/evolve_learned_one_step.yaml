# The learned arm of the nodes that compose, one step at a time (issue 21): config/
# evolve_learned_core.yaml (arm (n)) with every processing node's execution time 1 control
# step in place of 1 to 5: each behaviour acts once and hands over, so the judgements see
# every step, as in the hand-wired GNP that meets the bar. Why: arm (n) seed 1's best.json
# (held out 1,671) runs hold_ball for 4 steps and, by a wall, a fixed chain of escape_wall,
# hold_ball and escape_wall nodes; with that chain's first escape_wall handing back to the
# judgement and its two nodes at 1 step it scores 3,887 (6 episodes below 0 against 24);
# either change alone 1,174 (every time 1) and 2,527.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_one_step.yaml
# Every other value is config/evolve_learned_core.yaml's (the node types below replace
# config/evolve.yaml's own).
selection:
  spread_penalty: 0.5
  resample_top: 10           # individuals, by the generation's order
  resample_episodes: 10      # more episodes each, new every generation
validation:
  finalists: 10
genome:
  time_range: [1, 1]         # control steps: every processing node acts once, then hands over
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
