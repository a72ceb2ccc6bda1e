# The OctoMap baseline mapper's own settings (octomap_mapper), over config/mapper.yaml and the
# explore.yaml it shares with the polyhedral mapper (the scan preparation's missing-data rule,
# robot_radius, min_frontier_area, min_goal_distance, blacklist_radius, world_frame, tf_timeout).
resolution: 0.05              # metres, edge of the finest voxels
prob_hit: 0.7                 # sensor model: octomap_server's defaults
prob_miss: 0.4
clamping_min: 0.12
clamping_max: 0.97
stride: 2                     # every stride-th pixel in rows and columns is inserted: at 4.5 m
                              # a Kinect's pixels lie 0.9 cm apart, every second one 1.7 cm, well
                              # inside a 5 cm voxel (docs/baseline.md)
map_period: 1.0               # seconds of frame stamps: at most one keyframe (a new view, by the
                              # mapper's keyframe_distance and keyframe_angle) this often
cluster_radius: 0.5           # metres: a frontier cluster grows at most this far from its seed
reach_distance: 1.0           # metres through free voxels from the last voxel with clearance to a
                              # frontier voxel (no more than the loop's view_distance, 1.2 m: the
                              # loop never follows that stretch)
