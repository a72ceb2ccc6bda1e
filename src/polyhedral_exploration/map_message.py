"""A PolyhedralMap message as numpy arrays (no ROS import: any object with its fields will do)."""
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
