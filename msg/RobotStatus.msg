# The simulated robot after a step (polyhedral_exploration simulator).
Header header                 # stamp: simulated time; frame_id: the world frame
geometry_msgs/Point position  # metres, world frame
float64 yaw                   # radians about world z
bool idle                     # no path left to follow
uint32 collisions             # steps refused so far: they would have brought the robot nearer
                              # than robot_radius to the scene
float64 path_length_m         # travelled so far
