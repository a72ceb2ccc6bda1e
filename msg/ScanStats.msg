# What happened to one depth frame in the mapper (one message per cloud received, as build_map
# writes one stats line per frame).
Header header                 # stamp and frame_id of the cloud
uint32 frame                  # clouds received so far, this one included
bool integrated               # the map took the frame: unioned, or a view it already had
bool keyframe                 # the frame's scan was unioned into the map
string union_status           # "ok", "ok: no new view (...)", or why the frame was rejected
uint32 retries                # unions redone with a perturbed scan
uint32 welded_clusters        # clusters of vertices under 1 um apart welded in the changed blocks
uint32 welds_refused          # such clusters left: welding would break their block's validity
uint32 faces_retyped          # frontier faces of the map the scan observes as surface, retyped
uint32 intersection_vertices  # vertices the unions cut (intersection curves; union time grows with them)
uint32 unsimplified_faces     # faces of the unions' results before re-simplification
float64 news_fraction         # share of the frame's sampled depth points outside the map's free
                              # space (keyframe_news_fraction tests it beside a keyframe); -1: not tested

float64 scan_ms               # depth frame -> world-frame polyhedron (0 for a known view)
float64 union_ms              # settling into the map, clipping to blocks and unions, milliseconds
float64 simplify_ms           # re-simplification of the changed blocks, milliseconds
float64 validate_ms           # validity checks, milliseconds
float64 other_ms              # the rest of the union: face types, copies, storing blocks, ms
float64 frame_ms              # the pipeline's wall time for the frame (build_map's frame_ms)
float64 plan_ms               # planner build and search (0 when planning is off), milliseconds
float64 total_ms              # wall-clock time in the mapper's callback, milliseconds

uint32 scan_faces             # faces of the scan polyhedron (0 for a known view)
uint32 map_blocks
uint32 map_faces              # block walls included
uint32 map_vertices
uint64 map_bytes              # memory of the map's meshes, bytes
