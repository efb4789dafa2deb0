# The learned arm of one-step nodes whose behaviour goes on (issue 21): config/
# evolve_learned_one_step.yaml (arm (p)) with genome.idle: repeat in place of stop with a
# 30-step wait: a step on which the judgements cycle without reaching a processing node runs
# the node that acted last once more, on that step's observation. Why: arm (p)'s programs hold
# a command with a cycle of ball_distance judgements (91 % of the steps), and after the wait
# that command drives blind: seed 0 presses the robot against a wall at 0.5 m/s for 883 steps
# of one episode, and seeds 0 and 1 spin on the spot in a wall's band in 3 and 4 episodes of
# 100 (about -35,000 each), as arm (n) seed 0 does in 7; hold_ball, escape_wall and
# approach_field read the wall and the ball at every step they act.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_repeat.yaml
# Every other value is config/evolve_learned_one_step.yaml's (extends), its node types too.
extends: evolve_learned_one_step.yaml
genome:
  idle: repeat               # a judgement-only cycle: the last processing node acts again
  idle_wait: null            # no standstill to end
