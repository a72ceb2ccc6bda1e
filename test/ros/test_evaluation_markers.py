#!/usr/bin/env python3
"""rostest: evaluate_map --publish shows an evaluation in rviz (config/evaluation.rviz on a
virtual screen). A 3 x 3 x 2 m room's walls and floor are the ground truth, the floor
unobservable; the map has three of its walls, 1 cm inside them, and misses the fourth. The
screenshot shows the covered samples green, the missed wall magenta, the floor grey and the map's
faces blue; without the publisher, none of them. A held-out test of the same map (heldout_eval's
points) shows its points green on the walls, red inside the room, grey on the floor."""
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


def write_heldout(path):
    """Held-out points: near on the map's walls, contradicted on a square across the room's
    middle (x = 1.5 m), neither on the floor (heldout_eval's --points PLY)."""
    near = sample_triangles(room(walls=("x0", "y0", "y1"), floor=False), 2000.0, seed=6)
    middle = np.array(quad((1.5, 0.5, 0.3), (1.5, 2.5, 0.3), (1.5, 2.5, 1.7), (1.5, 0.5, 1.7)))
    contradicted = sample_triangles(middle, 4000.0, seed=7)
    floor = sample_triangles(np.array(quad((0, 0, 0), (SIZE, 0, 0), (SIZE, SIZE, 0),
                                           (0, SIZE, 0))), 6000.0, seed=8)
    points = np.concatenate([near, contradicted, floor])
    states = [0] * len(near) + [1] * len(contradicted) + [2] * len(floor)
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty float x\nproperty float y\n"
                "property float z\nproperty uchar state\nend_header\n" % len(points))
        for p, state in zip(points, states):
            f.write("%.4f %.4f %.4f %d\n" % (p[0], p[1], p[2], state))


def colour_counts(png):
    rgb = np.asarray(Image.open(png).convert("RGB"), dtype=np.int32)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    return {"green": int(((g > 150) & (r < 100) & (b < 100)).sum()),
            "red": int(((r > 150) & (g < 80) & (b < 80)).sum()),
            "magenta": int(((r > 150) & (b > 150) & (g < 100)).sum()),
            "grey": int(((np.abs(r - g) < 12) & (np.abs(g - b) < 12) & (r > 100) &
                         (r < 160)).sum()),
            "blue": int(((b > r + 60) & (b > g + 30)).sum())}


CONFIG = os.path.join(rospkg.RosPack().get_path("polyhedral_exploration"), "config",
                      "evaluation.rviz")


class EvaluationMarkersTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_evaluation_markers")

    def setUp(self):
        self.workdir = tempfile.mkdtemp(prefix="pe_evaluation_")
        self.publisher = None

    def tearDown(self):
        if self.publisher is not None:
            self.publisher.terminate()
            self.publisher.wait(10)
        shutil.rmtree(self.workdir, ignore_errors=True)

    def shown(self, arguments, namespaces, colours):
        """Screenshots before and while evaluate_map publishes; each colour's pixel counts."""
        empty = os.path.join(self.workdir, "empty.png")
        take_screenshot(CONFIG, empty, wait_s=10.0)
        self.publisher = subprocess.Popen(
            ["rosrun", "polyhedral_exploration", "evaluate_map", "--publish"] + arguments,
            stdout=subprocess.PIPE, text=True)
        self.assertIn("evaluate_map: ", self.publisher.stdout.readline())
        markers = rospy.wait_for_message("/evaluation/markers", MarkerArray, timeout=60.0)
        self.assertEqual(sorted(m.ns for m in markers.markers), namespaces)
        shot = os.path.join(self.workdir, "evaluation.png")
        take_screenshot(CONFIG, shot, wait_s=15.0, log_path=os.path.join(self.workdir, "rviz.log"))
        shown, before = colour_counts(shot), colour_counts(empty)
        for colour in colours:
            self.assertGreater(shown[colour], 2000, "%s: %s" % (colour, shown))
            self.assertLess(before[colour], shown[colour] / 20, "%s: %s" % (colour, before))
        self.publisher.terminate()
        self.publisher.wait(10)
        self.publisher = None

    def test_an_evaluation_shows_its_colours_in_rviz(self):
        truth, map_path = (os.path.join(self.workdir, name) for name in ("truth.ply", "map.ply"))
        write_truth(truth)
        write_map(map_path)
        self.shown(["--map", map_path, "--ground-truth", truth],
                   ["colour_scale", "figures", "ground_truth", "map_error"],
                   ("green", "magenta", "grey", "blue"))

    def test_held_out_points_show_their_colours_in_rviz(self):
        points, map_path = (os.path.join(self.workdir, name) for name in ("points.ply", "map.ply"))
        write_heldout(points)
        write_map(map_path)
        self.shown(["--map", map_path, "--heldout", points],
                   ["colour_scale", "figures", "heldout_points", "map_faces"],
                   ("green", "red", "grey", "blue"))


if __name__ == "__main__":
    rostest.rosrun("polyhedral_exploration", "evaluation_markers", EvaluationMarkersTest,
                   sys.argv)
