"""An evaluation as rviz markers (evaluate_map --publish): the ground-truth samples coloured
covered (green), missed (magenta) or unobservable (grey); the map's obstacle faces coloured by
their distance to the ground truth (blue at 0 to yellow at the threshold and beyond); the colour
scale and the figures as text. Needs rospy's message packages; the colours come from the ROS-free
evaluation module."""
import numpy as np
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from polyhedral_exploration.evaluation import STATE_COLOURS, distance_colours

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


def evaluation_markers(points, states, triangles, face_distances, figures, threshold,
                       frame="world"):
    """The MarkerArray of one evaluation (points (M, 3) and their states, map triangles
    (N, 3, 3) and their distances, figures: the evaluate() dict)."""
    step = max(1, int(np.ceil(len(points) / MAX_POINTS)))
    truth = _marker(frame, "ground_truth", Marker.POINTS, 0.02)
    for p, state in zip(points[::step], states[::step]):
        truth.points.append(Point(*map(float, p)))
        truth.colors.append(_colour(STATE_COLOURS[state]))
    faces = _marker(frame, "map_error", Marker.TRIANGLE_LIST, 1.0)
    for triangle, rgb in zip(triangles, distance_colours(face_distances, threshold)):
        for corner in triangle:
            faces.points.append(Point(*map(float, corner)))
            faces.colors.append(_colour(rgb))
    top = points.max(axis=0) if len(points) else np.zeros(3)
    centre = 0.5 * (top + points.min(axis=0)) if len(points) else np.zeros(3)
    text = _marker(frame, "figures", Marker.TEXT_VIEW_FACING, 0.2)  # metres: the letters' height
    text.pose.position = Point(float(centre[0]), float(centre[1]), float(top[2]) + 1.0)
    text.color = ColorRGBA(1.0, 1.0, 1.0, 1.0)
    text.text = ("completion ratio %.3f at %g cm, accuracy %.1f cm (90%%: %.1f cm)"
                 % (figures["completion_ratio"], 100 * threshold, 100 * figures["accuracy_m"],
                    100 * figures["accuracy_p90_m"]))
    scale = _marker(frame, "colour_scale", Marker.TEXT_VIEW_FACING, 0.15)
    scale.pose.position = Point(float(centre[0]), float(centre[1]), float(top[2]) + 0.5)
    scale.color = ColorRGBA(1.0, 1.0, 1.0, 1.0)
    scale.text = ("ground truth: green covered, magenta missed, grey unobservable\n"
                  "map faces: blue 0 to yellow %g cm from the ground truth" % (100 * threshold))
    markers = MarkerArray()
    markers.markers = [truth] + ([faces] if faces.points else []) + [text, scale]
    return markers
