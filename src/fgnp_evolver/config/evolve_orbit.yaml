# The orbit variant (not the paper's system): config/evolve.yaml with two node types added to
# the paper's six. `orbit` is the shadowing behaviour of arm (d) as a pre-built processing
# node (fgnp_controller.shadowing): approach at S4 and S3, brake to S1 within 0.4 m, circle
# the ball at 8.5 cm, turn back where the circle would meet a wall, turn away from a wall
# within 0.2 m ahead. `ball_distance` judges the distance to the ball (near, middle, far).
# Why: the Fuzzy-RL pursuit node touches the ball, which then sticks to the robot's face and
# is pushed into a wall, while Algorithm 1 rewards staying close without touching (issue 11).
#   make evolve-orbit   (ros2 run fgnp_evolver evolve --config <share>/config/evolve_orbit.yaml)
# Every other value is config/evolve.yaml's; the node types below are added to its own.
genome:
  instances:
    ball_distance: 2
    orbit: 4
