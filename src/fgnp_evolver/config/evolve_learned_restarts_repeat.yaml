# The learned arm of the nodes that compose, evolved again until its pick meets the bar, with
# a judgement-only cycle running its behaviour on (issue 21): config/
# evolve_learned_restarts.yaml (arm (r)) with genome.idle: repeat in place of stop with a
# 30-step wait. Why: of arm (r)'s runs at the bar on their pick episodes, seed 4 touches a
# wall on 639 steps of one held-out episode, and seeds 3 and 4 on 2,602 and 3,156 steps of
# the 1,000 episodes of the long test: a cycle of ball_distance judgements holds the robot
# still, and after the 30-step wait the kept 0.5 m/s command drives it blind into the wall.
# With `repeat` the node that acted last acts again on each such step, seeing the ball and
# the wall (hold_ball, escape_wall and approach_field read both at every step they act).
# Re-scoring (r)'s genomes with `repeat` removes those lock-ups but halves their fitness: they
# were evolved for the standstill. Here they are evolved with it. Arm (q) tried `repeat` with
# one-step nodes (and dithered); this arm keeps (n)'s nodes of 1 to 5 steps.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_restarts_repeat.yaml
# Every other value is config/evolve_learned_restarts.yaml's (extends), its node types too.
extends: evolve_learned_restarts.yaml
genome:
  idle: repeat               # a judgement-only cycle: the last processing node acts again
  idle_wait: null            # no standstill to end
