# The mapper's settings for exploration, over config/mapper.yaml (explore_sim.launch loads both).
use_tetra_planner: false      # the exploration loop asks for paths (~plan_path) when it needs one
robot_radius: 0.35            # metres: the simulated robot's 0.2 m and a margin: scans cut the
                              # corners of what they see edge-on by centimetres
blacklist_radius: 0.5         # metres: frontier faces this near a blacklisted frontier are no goals
min_frontier_area: 0.05       # square metres: smaller frontier faces are no goals
keyframe_distance: 0.3        # metres: a robot moving 0.1 m a frame would union every frame
keyframe_angle: 20.0          # degrees (the news rule still takes a view that sees past the map)
# A Kinect sees nothing nearer than 0.5 m or edge-on; the scan re-projects what it misses to the
# frontier distance. Frames that see an observed wall nearer than that (passing a door) are not
# unioned, and missing data beside measurements closes at the nearest of them, so that the scans of
# a doorway claim no free space through the wall beside it (measured in docs/world_map.md).
sensor_clearance: 0.5         # metres
bound_missing_within: 640     # pixels: a whole row or column
bound_missing_nearest: true
