# The world map: every face of every block, as one triangle mesh in the world frame. Each block is
# a closed polyhedron with its own vertices, so every edge of the mesh joins exactly two faces;
# faces of type BLOCK_WALL are where the free space continues into the next block (not a
# surface: leave them out to draw or plan on the map's boundary).
Header header                     # frame_id: the world frame; stamp: of the last frame integrated

uint8 OBSTACLE = 0                # observed surface
uint8 FRONTIER_FAR = 1            # frontier where missing data was re-projected to the far distance
uint8 FRONTIER_SIDE = 2           # frontier closing a scan to its sensor (the edge of a view)
uint8 FRONTIER_OCCLUSION = 3      # frontier over a depth discontinuity (space behind it unknown)
uint8 BLOCK_WALL = 4              # internal wall between two blocks of the map

geometry_msgs/Point[] vertices    # metres, world frame
uint32[] triangles                # 3 vertex indices per face, outward (counter-clockwise seen
                                  # from the unknown side)
uint8[] face_types                # one per face: OBSTACLE, FRONTIER_FAR, ...
uint32 blocks                     # blocks of the map (each a closed polyhedron)
float64 volume_m3                 # volume of the known free space, cubic metres
float64 obstacle_area_m2          # area of the obstacle faces, square metres
float64 frontier_area_m2          # area of the frontier faces, square metres
