# The orbit variant evolved again until its pick meets the bar (issue 21): config/evolve.yaml
# (the orbit variant) with restarts.runs: 4, as arm (r) is arm (n) with it. A
# run is up to 4 evolutions, each from a new population and episodes of its own restart seed,
# and stops at the first whose final pick (its finalists on its 200 pick episodes, in test
# mode) meets the bar there: at least 4,000 by Algorithm 1, no wall contact, at most 0.25 m
# from the ball (fgnp_evolver.restarts). Why: two of the orbit variant's five runs touch a
# wall on the held-out episodes (seeds 2 and 4, on 1 and 2 steps of 100,000); one evolution
# cannot tell a run that composes from one that is lucky on its validation episodes, and the
# pick episodes are where the restarts of (r) told them apart. Evolution 0 of each run is the
# orbit variant's run of that seed; the held-out episodes play no part in the choice.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_orbit_restarts.yaml
# Every other value is config/evolve.yaml's (extends), its node types too.
extends: evolve.yaml
restarts:
  runs: 4                    # at most 4 evolutions; the first whose pick meets the bar
