# The learned arm evolved again until its pick meets the bar, whose pauses end in the last
# behaviour rather than a blind command (issue 21): config/evolve_learned_restarts.yaml (arm
# (r)) with genome.idle_after_wait: repeat. A judgement-only cycle still stands still for
# idle_wait's 30 steps, as in (r); after them the processing node that acted last acts again
# on each step's observation while the cycle holds, where (r) drives its kept command blind.
# Why: (r)'s one held-out miss (seed 4, 639 contact steps in episode 20) and the long
# lock-ups of its seeds 3 and 4 on the 1,000 episodes of the long test are that blind
# command: a cycle of ball_distance judgements holds the graph, and after the wait the kept
# 0.5 m/s drives into the wall the ball lies by. Arm (s), `repeat` from the first idle step,
# puts the learned nodes' test-mode exploration on nearly every step (its first evolution's
# pick, 6,110 on validation, scored -106 on its pick episodes; on 40 further episodes -1,288
# in the test mode, 4,233 without exploration, 4,808 frozen); here a cycle is first a pause,
# as evolution under (r) used it. Re-scoring (r)'s picks with it (frozen, 100 episodes of
# seed 777) keeps them off the walls (seed 4: 0 contact steps) but halves their fitness
# (6,552 to 1,277 for seed 1): they were evolved for the blind command. Here they are evolved
# with this one.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_wait_repeat.yaml
# Every other value is config/evolve_learned_restarts.yaml's (extends), its node types too.
extends: evolve_learned_restarts.yaml
genome:
  idle_after_wait: repeat    # after the 30-step pause: the last processing node acts again
