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
# Every other value is config/evolve.yaml's; the node types below replace its own.
selection:
  spread_penalty: 0.5
  resample_top: 10           # individuals, by the generation's order
  resample_episodes: 10      # more episodes each, new every generation
validation:
  finalists: 10
genome:
  idle: stop                 # a step no node gives a command: stand still
  instances:
    ball_angle: 2            # the paper's six and its two judgements, half as many
    nearest_wall: 2
    avoid_north: 1
    avoid_east: 1
    avoid_south: 1
    avoid_west: 1
    speed: 2
    fuzzy_rl: 2
    ball_distance: 8         # the judgements of distance, twice as many
    wall_distance: 8
    approach_field: 4
    hold_ball: 4
    escape_wall: 4
  judgement_sets:
    ball_distance:           # m: hold_ball below 30 cm (it closes in at S1 and circles),
      - {name: near, points: [0.30, 0.30, 0.31]}       # approach_field beyond 31 cm
      - {name: middle, points: [0.30, 0.31, 0.50]}
      - {name: far, points: [0.31, 0.50, 0.50]}
