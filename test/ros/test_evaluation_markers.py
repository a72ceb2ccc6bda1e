#!/usr/bin/env python3
"""rostest: evaluate_map --publish shows an evaluation in rviz (config/evaluation.rviz on a
virtual screen). A 3 x 3 x 2 m room's walls and floor are the ground truth, the floor
unobservable; the map has three of its walls, 1 cm inside them, and misses the fourth. The
screenshot shows the covered samples green, the missed wall magenta, the floor grey and the map's
faces blue; without the publisher, none of them."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import rospkg
import rospy
import rostest
from PIL import Image
from visualization_msgs.msg import MarkerArray

from polyhedral_exploration.evaluation import sample_triangles
from polyhedral_exploration.rviz_screenshot import take_screenshot

SIZE, HEIGHT = 3.0, 2.0


def quad(a, b, c, d):
    return [[a, b, c], [a, c, d]]


def room(inset=0.0, walls=("x0", "y0", "x1", "y1"), floor=True):
    """The room's triangles: its walls (each `inset` metres inside the room) and floor."""
    lo, hi = inset, SIZE - inset
    corners = {"x0": quad((lo, 0, 0), (lo, SIZE, 0), (lo, SIZE, HEIGHT), (lo, 0, HEIGHT)),
               "x1": quad((hi, 0, 0), (hi, SIZE, 0), (hi, SIZE, HEIGHT), (hi, 0, HEIGHT)),
               "y0": quad((0, lo, 0), (SIZE, lo, 0), (SIZE, lo, HEIGHT), (0, lo, HEIGHT)),
               "y1": quad((0, hi, 0), (SIZE, hi, 0), (SIZE, hi, HEIGHT), (0, hi, HEIGHT))}
    triangles = [t for w in walls for t in corners[w]]
    if floor:
        triangles += quad((0, 0, 0), (SIZE, 0, 0), (SIZE, SIZE, 0), (0, SIZE, 0))
    return np.array(triangles, dtype=float)


def write_truth(path):
    points = sample_triangles(room(), 2000.0, seed=5)
    observable = (points[:, 2] > 1e-9).astype(np.uint8)  # the floor is not observable
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
                "property float z\nproperty uchar observable\nend_header\n" % len(points))
        for p, o in zip(points, observable):
            f.write("%.4f %.4f %.4f %d\n" % (p[0], p[1], p[2], o))


def write_map(path):
    triangles = room(inset=0.01, walls=("x0", "y0", "y1"), floor=False)  # misses wall x = 3 m
    vertices = triangles.reshape(-1, 3)
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty double x\nproperty double y\n"
                "property double z\nelement face %d\nproperty list uchar int vertex_indices\n"
                "property uchar type\nend_header\n" % (len(vertices), len(triangles)))
        for v in vertices:
            f.write("%.4f %.4f %.4f\n" % tuple(v))
        for i in range(len(triangles)):
            f.write("3 %d %d %d 0\n" % (3 * i, 3 * i + 1, 3 * i + 2))


def colour_counts(png):
    rgb = np.asarray(Image.open(png).convert("RGB"), dtype=np.int32)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return {"green": int(((g > 150) & (r < 100) & (b < 100)).sum()),
            "magenta": int(((r > 150) & (b > 150) & (g < 100)).sum()),
            "grey": int(((np.abs(r - g) < 12) & (np.abs(g - b) < 12) & (r > 100) &
                         (r < 160)).sum()),
            "blue": int(((b > r + 60) & (b > g + 30)).sum())}


class EvaluationMarkersTest(unittest.TestCase):
    def test_an_evaluation_shows_its_colours_in_rviz(self):
        rospy.init_node("test_evaluation_markers")
        workdir = tempfile.mkdtemp(prefix="pe_evaluation_")
        publisher = None
        try:
            truth, map_path = os.path.join(workdir, "truth.ply"), os.path.join(workdir, "map.ply")
            write_truth(truth)
            write_map(map_path)
            config = os.path.join(rospkg.RosPack().get_path("polyhedral_exploration"), "config",
                                  "evaluation.rviz")
            empty = os.path.join(workdir, "empty.png")
            take_screenshot(config, empty, wait_s=10.0)
            publisher = subprocess.Popen(
                ["rosrun", "polyhedral_exploration", "evaluate_map", "--map", map_path,
                 "--ground-truth", truth, "--publish"], stdout=subprocess.PIPE, text=True)
            summary = publisher.stdout.readline()
            self.assertIn("completion ratio", summary)
            markers = rospy.wait_for_message("/evaluation/markers", MarkerArray, timeout=60.0)
            self.assertEqual(sorted(m.ns for m in markers.markers),
                             ["colour_scale", "figures", "ground_truth", "map_error"])
            shot = os.path.join(workdir, "evaluation.png")
            take_screenshot(config, shot, wait_s=15.0, log_path=os.path.join(workdir, "rviz.log"))
            shown, before = colour_counts(shot), colour_counts(empty)
            for colour in ("green", "magenta", "grey", "blue"):
                self.assertGreater(shown[colour], 2000, "%s: %s" % (colour, shown))
                self.assertLess(before[colour], shown[colour] / 20, "%s: %s" % (colour, before))
        finally:
            if publisher is not None:
                publisher.terminate()
                publisher.wait(10)
            shutil.rmtree(workdir, ignore_errors=True)


if __name__ == "__main__":
    rostest.rosrun("polyhedral_exploration", "evaluation_markers", EvaluationMarkersTest,
                   sys.argv)
