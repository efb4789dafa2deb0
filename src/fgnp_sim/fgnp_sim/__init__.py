"""FGNP's MiroSot field: a ROS-free pymunk core and a thin ROS 2 node."""
