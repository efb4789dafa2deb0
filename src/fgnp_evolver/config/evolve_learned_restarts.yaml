# The learned arm of the nodes that compose, evolved again until its pick meets the bar
# (issue 21): config/evolve_learned_core.yaml (arm (n)) with restarts.runs: 4, so a run is up
# to 4 evolutions, each from a new population and episodes of its own restart seed, and stops
# at the first whose final pick (its 10 finalists on its 200 pick episodes, in test mode)
# meets the bar there: at least 4,000 by Algorithm 1, no wall contact, at most 0.25 m from
# the ball (fgnp_evolver.restarts). Why: one evolution of arm (n) composes the learned nodes
# on some seeds and loops on others (2 of its 5 at the bar), and the pick episodes tell
# which: its two picks that met the bar there (5,910 and 6,182) are its two held-out runs at
# the bar, and the three that missed it (1,508; 3,427 and 127 contact steps) are the three
# held-out runs that missed it. Evolution 0 of each run is arm (n)'s run of that seed. The
# held-out episodes play no part in the choice; a run's evaluations are all its evolutions'.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_restarts.yaml
# Every other value is config/evolve_learned_core.yaml's (extends), its node types too.
extends: evolve_learned_core.yaml
restarts:
  runs: 4                    # at most 4 evolutions; the first whose pick meets the bar
