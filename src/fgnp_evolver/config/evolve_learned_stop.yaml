# The learned arm, stopping when idle (issue 21): config/evolve_learned_resampled.yaml (arm
# (j): arm (i)'s node set and ranking, its top 10 on 10 more episodes a generation, 10
# finalists) with genome.idle: stop, so a step in which no node gives a command stops the
# robot instead of keeping the last command. Why: arm (j)'s and (i)'s lock-ups against a
# wall are loops of nodes that decide nothing (the paper's avoid_north at the south wall, where
# it changes nothing; a cycle of ball_distance and wall_distance judging a near ball and a near
# wall) while the last command drives on; resampling alone left them (arm (j) seed 0: 1,387
# wall-contact steps held out). Here such a loop stands still, and pays for it in every
# episode it happens in, instead of pressing against a wall in a few in a hundred.
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_stop.yaml
# Every other value is config/evolve_learned_resampled.yaml's (extends), its node types too.
extends: evolve_learned_resampled.yaml
genome:
  idle: stop                 # a step no node gives a command: stand still
