# The learned arm with a wait that ends (issue 21): config/evolve_learned_stop.yaml (arm (k):
# arm (j) with genome.idle: stop) with genome.idle_wait: 30, so a standstill lasts at most 30
# control steps (0.5 s) in a row; then the kept speed level and steering drive again until a
# node gives a command. Why: arm (k)'s standstills never end in a world that does not change
# (the ball is passive), so evolution used them to park by a wall facing away, where
# Algorithm 1 pays Fa1 = 20 a step standing or moving (seeds 2 and 4: 12 held-out episodes
# each, up to 1.3 m from the ball), and to stop inside the 15 cm band (seed 1). A wait that
# ends leaves the robot no standstill longer than a brake, so a hold beside the ball has to be
# one of the learned behaviours (hold_ball circles the ball at S1, where Algorithm 1 pays
# Fa2), as the paper's robot, which cannot stand, has to. The price: once a wait is over, a
# loop of nodes that decide nothing drives the kept command, as in arm (j), and can press the
# robot against a wall again; evolution has to keep such loops out.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_wait.yaml
# Every other value is config/evolve_learned_stop.yaml's (extends), its node types too.
extends: evolve_learned_stop.yaml
genome:
  idle_wait: 30              # a standstill lasts at most 30 steps in a row (0.5 s)
