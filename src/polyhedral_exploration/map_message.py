"""Map messages as numpy arrays: a PolyhedralMap, and the point clouds of the OctoMap baseline's
mapper (frontier_goals, octomap_point_cloud_centers). No ROS import: any object with the
message's fields will do."""
import numpy as np

OBSTACLE = 0                     # PolyhedralMap.OBSTACLE
FRONTIER_FAR, FRONTIER_OCCLUSION = 1, 3  # the first and last frontier types


def map_faces(msg):
    """The map's faces as (N, 3, 3) corner coordinates (metres) and their (N,) uint8 types."""
    vertices = np.array([(p.x, p.y, p.z) for p in msg.vertices], dtype=float).reshape(-1, 3)
    triangles = np.array(msg.triangles, dtype=np.int64).reshape(-1, 3)
    types = np.frombuffer(bytes(msg.face_types), dtype=np.uint8)  # uint8[] arrives as bytes
    if len(types) != len(triangles) or (len(triangles) and triangles.max() >= len(vertices)):
        raise ValueError("a map message with %d faces, %d types and %d vertices"
                         % (len(triangles), len(types), len(vertices)))
    return (vertices[triangles] if len(triangles) else np.zeros((0, 3, 3))), types


def cloud_points(msg):
    """An unorganized sensor_msgs/PointCloud2 with float32 fields x, y, z as (N, 3) metres."""
    offsets = {f.name: f.offset for f in msg.fields if f.datatype == 7 and f.count == 1}  # FLOAT32
    if not all(k in offsets for k in "xyz") or msg.is_bigendian or msg.point_step < 12:
        raise ValueError("a cloud without little-endian float32 x, y, z fields")
    count = msg.width * msg.height
    if len(msg.data) < count * msg.point_step:
        raise ValueError("a cloud of %d points in %d bytes" % (count, len(msg.data)))
    rows = np.frombuffer(bytes(msg.data), dtype=np.uint8)[:count * msg.point_step]
    rows = rows.reshape(count, msg.point_step)
    return np.stack([rows[:, offsets[k]:offsets[k] + 4].copy().view("<f4")[:, 0]
                     for k in "xyz"], axis=1).astype(float)
