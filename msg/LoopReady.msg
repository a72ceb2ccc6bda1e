# The exploration loop has handled a frame (a lockstep topic of the simulator): the simulator moves
# the robot on only after it has received every path sent so far.
Header header                 # stamp: of the frame handled
uint32 paths_sent             # paths published on the robot's path topic so far
