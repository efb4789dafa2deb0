# The learned arm of the nodes that compose, one step at a time (issue 21): config/
# evolve_learned_core.yaml (arm (n)) with every processing node's execution time 1 control
# step in place of 1 to 5: each behaviour acts once and hands over, so the judgements see
# every step, as in the hand-wired GNP that meets the bar. Why: arm (n) seed 1's best.json
# (held out 1,671) runs hold_ball for 4 steps and, by a wall, a fixed chain of escape_wall,
# hold_ball and escape_wall nodes; with that chain's first escape_wall handing back to the
# judgement and its two nodes at 1 step it scores 3,887 (6 episodes below 0 against 24);
# either change alone 1,174 (every time 1) and 2,527.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_one_step.yaml
# Every other value is config/evolve_learned_core.yaml's (extends), its node types too.
extends: evolve_learned_core.yaml
genome:
  time_range: [1, 1]         # control steps: every processing node acts once, then hands over
