# Parameters of the mapper nodelet (private, ~name). Names are the core config fields' and the
# command-line tools' long switches ('-' as '_'); values here are the defaults (build_map's).

# Scan -> polyhedron (thesis -c -o -f -m)
crop: 0                       # pixels cut from every side of the frame
crop_dead_border: true        # also cut edge rows and columns that are at least 90% missing
connect_origin: true          # false: thesis -o, no closing faces (then nothing can be unioned)
frontier_distance: 4.0        # metres: missing data is re-projected to this distance (thesis -f/1000)
method: 3                     # contribution value: 0 LSQ, 1 centroid, 2 plane distance, 3 quadric
target_faces: 1294            # reduce each frame's grid mesh to this many faces
# limit: 0.01                 # metres: stop at this contribution instead (alone: no face target)
min_depth: 0.05               # metres: nearer depths count as missing
max_depth: 20.0               # metres: farther depths count as missing
fill_holes: 64                # fill missing-data components of at most this many pixels
bound_enclosed_missing: false # true: missing data inside the frame at the depth around it
bound_missing_within: 32      # pixels: missing data this near measurements at the depth there
bound_missing_nearest: false  # true: ... at the nearest depth next to it in its row and column
occlusion_angle: 89.0         # degrees: faces seen more grazing are frontier-occlusion
occlusion_min_faces: 40       # ... in connected groups of at least this many faces
max_type_change: 0.01         # share of faces whose type the reduction may change
type_change_cost: 0.0         # metres per face moved across a type boundary (removal order)
pace_type_budget: false       # true: spend the type-change budget no faster than the faces approach the target
far_frontier_weight: 1.0      # weight of frontier-far faces in the quadric error, against 1 for observed ones
flip_edges: false             # true: flip obstacle edges where the other diagonal fits the points better
value_band: 0.3               # remove vertices within a factor 1 + this of the lowest value
flat_block_tolerance: 0.005   # metres: flat blocks of up to 16x16 pixels first (0: off)

# World map
block_size: 4.0               # metres, edge of the cubic blocks
block_grid_shift: 0.5         # block edges: the block walls lie at (k + this) * block_size
simplify_tolerance: 0.01      # metres, re-simplification bound near obstacles
frontier_simplify_tolerance: 0.05  # metres, ... of frontier and block-wall faces
boundary_simplify_tolerance: 0.02  # metres, ... of type boundaries beside obstacles
collapse_deviation_factor: 3.0     # no collapse moves the surface farther than this x its tolerance
scan_erosion: 0.0             # metres: each scan shrunk towards its sensor
far_frontier_erosion: 0.3     # metres: the far frontier pulled in by this much more
change_tolerance: 0.05        # metres: a block is updated only where a scan extends it by more
min_change_area: 0.1          # square metres: ... over at least this area
settle_depth: 0.02            # metres: scan vertices within change_tolerance of the map moved this deep into it
min_region_area: 0.02         # square metres: smaller type regions inside one other region take its type
keyframe_distance: 0.1        # metres: a scan is unioned only this far ...
keyframe_angle: 10.0          # degrees: ... or this much turned from every earlier view
keyframe_news_fraction: 0.05  # ... or when this share of its depth points lies outside the map (0: pose rule alone)
union_retries: 5              # retries of a failed union with a perturbed scan
max_coordinate: 10000.0       # metres: scans and poses farther from the world origin are refused
integration_timeout: 10.0     # seconds: a frame's integration running longer is abandoned (0: no limit)
sensor_clearance: 0.0         # metres: frames that see an observed obstacle nearer than this are not unioned

# Planner (thesis -t)
use_tetra_planner: true       # plan from the camera to the nearest reachable frontier each frame
robot_radius: 0.2             # metres: clearance from every obstacle face
min_frontier_area: 0.01       # square metres: smaller frontier faces are not goals
min_goal_distance: 0.5        # metres: nearer frontier faces are not goals
blacklist_radius: 0.3         # metres
frontier_offset: 0.01         # metres: a frontier node lies this far inside the free space
sample_spacing: 0.3           # metres: grid of extra points in free space
shortcut: true                # line-of-sight shortcutting of the path

# ROS
input: depth                  # depth: sensor_msgs/Image on `depth`; points: an organized cloud on `points`
world_frame: world            # the map's frame (a leading '/' is dropped)
tf_timeout: 1.0               # seconds
load_map: ""                  # a saved map (PLY) to start from
