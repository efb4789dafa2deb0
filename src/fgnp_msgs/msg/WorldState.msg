# The state of the field after one control step (or after a reset, step 0).
std_msgs/Header header            # stamp: simulation time; frame_id: "field"
uint32 episode
uint32 step                       # control steps since the reset; 0 is the state after reset
geometry_msgs/Pose2D robot        # m, m, rad; origin at the field centre, x along the field length, yaw ccw (REP 103)
geometry_msgs/Twist robot_velocity   # m/s, rad/s, in the field frame
geometry_msgs/Pose2D ball         # theta unused
geometry_msgs/Vector3 ball_velocity  # m/s
geometry_msgs/Twist command       # the command applied during the step that produced this state
bool wall_contact                 # the robot touched a wall during that step
bool done                         # step reached max_steps
