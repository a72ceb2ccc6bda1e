# The mapper's map measured against a scene's ground truth during an exploration (evaluate_live).
Header header                 # stamp: of the map measured (simulated time); frame_id: world frame
float64 completion_ratio      # share of the observable ground-truth samples within threshold_m of
                              # the map's obstacle faces
float64 threshold_m
uint32 ground_truth_samples   # observable samples
float64 obstacle_area_m2      # the map's obstacle faces, square metres
float64 path_length_m         # travelled by the robot at the stamp, metres
