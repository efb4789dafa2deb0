# The GNP node that was executing at one control step (for debugging and pictures).
std_msgs/Header header            # stamp of the world state it acted on
uint32 episode
uint32 step                       # the world state's step the node acted on
int64 node_id                     # the genome's node id
string node_type                  # e.g. fuzzy_rl, ball_angle
