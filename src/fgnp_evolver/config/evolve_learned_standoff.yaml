# The learned arm with a learned stand-off by the walls (issue 21): config/evolve_learned_wait.yaml
# (arm (l): a standstill lasts at most 30 steps) with a sixth learned node, stand_off, and a
# judgement of the ball's distance to its wall, ball_wall_distance. Why: arm (l)'s programs
# circle the ball with hold_ball in the open, but where the ball lies within 25 cm of a wall
# hold_ball's 8 cm circle crosses the 15 cm band (-50 a step), and the runs lose 1,000 to
# 38,000 an episode there, spinning or circling in the band (seed 2: 11 episodes of 100).
# stand_off is trained only where the ball lies by a wall: it keeps within 20 cm of the ball
# out of the band, facing away within 20 cm of the wall, as Algorithm 1 pays (Fa1) and the
# rules' shadowing does; ball_wall_distance (near: within 25 cm) lets a program choose it.
#   stand_off           keep beside a ball that lies by a wall, out of the band: stand off
#                       facing away
#   ball_wall_distance  the ball's distance (m) to the wall nearest it: near, middle, far
#   ros2 run fgnp_evolver evolve --config <share>/config/evolve_learned_standoff.yaml
# Every other value is config/evolve_learned_wait.yaml's (extends);
# the node types below replace its own.
extends: evolve_learned_wait.yaml
genome:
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
    stand_off: 4
    ball_wall_distance: 4    # m: stand_off within 25 cm of a wall, hold_ball beyond
  judgement_sets:
    ball_wall_distance:
      - {name: near, points: [0.25, 0.25, 0.26]}
      - {name: middle, points: [0.25, 0.26, 0.35]}
      - {name: far, points: [0.26, 0.35, 0.35]}
