"""An evaluation as rviz markers (evaluate_map --publish): the ground-truth samples coloured
covered (green), missed (magenta) or unobservable (grey); the map's obstacle faces coloured by
their distance to the ground truth (blue at 0 to yellow at the threshold and beyond); the colour
scale and the figures as text. Or a held-out test's points (heldout_eval --points) coloured near,
contradicted or neither beside the map's faces. Needs rospy's message packages; the colours come
from the ROS-free evaluation module."""
import numpy as np
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from polyhedral_exploration.evaluation import HELDOUT_COLOURS, STATE_COLOURS, distance_colours

MAX_POINTS = 400000  # ground-truth samples drawn at most (every k-th beyond), for rviz's sake


def _marker(frame, ns, kind, scale):
    m = Marker()
    m.header.frame_id = frame
    m.ns, m.id, m.type, m.action = ns, 0, kind, Marker.ADD
    m.pose.orientation.w = 1.0
    m.scale.x = m.scale.y = m.scale.z = scale
    m.color.a = 1.0
    return m


def _colour(rgb):
    return ColorRGBA(float(rgb[0]), float(rgb[1]), float(rgb[2]), 1.0)


def _points(frame, ns, points, colours):
    """A POINTS marker of at most MAX_POINTS of the points (every k-th), each in its colour."""
    step = max(1, int(np.ceil(len(points) / MAX_POINTS)))
    marker = _marker(frame, ns, Marker.POINTS, 0.02)
    for p, rgb in zip(points[::step], colours[::step]):
        marker.points.append(Point(*map(float, p)))
        marker.colors.append(_colour(rgb))
    return marker


def _faces(frame, ns, triangles, colours):
    faces = _marker(frame, ns, Marker.TRIANGLE_LIST, 1.0)
    for triangle, rgb in zip(triangles, colours):
        for corner in triangle:
            faces.points.append(Point(*map(float, corner)))
            faces.colors.append(_colour(rgb))
    return faces


def _texts(frame, points, figures_text, scale_text):
    """The figures and the colour scale as text above the points (metres: the letters' height)."""
    top = points.max(axis=0) if len(points) else np.zeros(3)
    centre = 0.5 * (top + points.min(axis=0)) if len(points) else np.zeros(3)
    texts = []
    for ns, height, above, text in (("figures", 0.2, 1.0, figures_text),
                                    ("colour_scale", 0.15, 0.5, scale_text)):
        m = _marker(frame, ns, Marker.TEXT_VIEW_FACING, height)
        m.pose.position = Point(float(centre[0]), float(centre[1]), float(top[2]) + above)
        m.color = ColorRGBA(1.0, 1.0, 1.0, 1.0)
        m.text = text
        texts.append(m)
    return texts


def _array(points, faces, texts):
    markers = MarkerArray()
    markers.markers = [points] + ([faces] if faces.points else []) + texts
    return markers


def evaluation_markers(points, states, triangles, face_distances, figures, threshold,
                       frame="world"):
    """The MarkerArray of one evaluation (points (M, 3) and their states, map triangles
    (N, 3, 3) and their distances, figures: the evaluate() dict)."""
    return _array(
        _points(frame, "ground_truth", points, STATE_COLOURS[states]),
        _faces(frame, "map_error", triangles, distance_colours(face_distances, threshold)),
        _texts(frame, points,
               "completion ratio %.3f at %g cm, accuracy %.1f cm (90%%: %.1f cm)"
               % (figures["completion_ratio"], 100 * threshold, 100 * figures["accuracy_m"],
                  100 * figures["accuracy_p90_m"]),
               "ground truth: green covered, magenta missed, grey unobservable\n"
               "map faces: blue 0 to yellow %g cm from the ground truth" % (100 * threshold)))


MAP_FACE_COLOUR = (0.45, 0.6, 0.85)  # the map's faces beside held-out points: light blue


def heldout_markers(points, states, triangles, figures, frame="world"):
    """The MarkerArray of a held-out test (heldout_eval --points): the points green near the
    map's surface, red deep in its free space, grey neither; the map's obstacle faces light blue."""
    return _array(
        _points(frame, "heldout_points", points, HELDOUT_COLOURS[states]),
        _faces(frame, "map_faces", triangles, np.tile(MAP_FACE_COLOUR, (len(triangles), 1))),
        _texts(frame, points,
               "%d held-out points: %.3f near the surface, %.3f contradicted"
               % (figures["points"], figures["near_share"], figures["contradicted_share"]),
               "held-out points: green near the surface, red deep in the free space (the map\n"
               "claims free what a sensor saw), grey neither; map faces light blue"))
