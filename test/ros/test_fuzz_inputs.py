#!/usr/bin/env python3
"""rostest: hostile input to running mappers (test/ros/fuzz_inputs.test).

Depth images, organized clouds and camera infos, first the kinds a tester broke the mapper with,
then random mutations of valid ones, are sent to a depth-image mapper and a cloud mapper that
started from a small map. Every frame must be answered by one ScanStats, integrated or refused
with a reason; after every refused frame the saved map is byte for byte what it was; the nodelet
manager survives all of it. Then mutated bags through play_tum: a clean exit or one line naming
what was wrong, never a traceback.
"""
import math
import os
import random
import shutil
import struct
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import numpy as np
import roslib.packages
import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import CameraInfo, Image, PointCloud2, PointField

from polyhedral_exploration.msg import ScanStats
from polyhedral_exploration.srv import LoadMap, SaveMap
from polyhedral_exploration.tum_bag import camera_info_msg, read_depth_png, write_tum_bag
from polyhedral_exploration.tum_folder import read_tum_folder

SCALE = 4  # the test frames: every 4th pixel of a TUM frame, 160 x 120
WIDTH, HEIGHT = 640 // SCALE, 480 // SCALE
INTRINSICS = (525.0 / SCALE, 525.0 / SCALE, 319.5 / SCALE, 239.5 / SCALE)
FRAMES = ["fuzz_view_%d" % k for k in range(12)]  # static TF frames near the map's views


def quaternion_product(a, b):
    """a * b of quaternions given as (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by, aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw, aw * bw - ax * bx - ay * by - az * bz)


def image_msg(depth_m, frame_id, stamp, encoding="32FC1", big_endian=False):
    msg = Image()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.height, msg.width = depth_m.shape
    msg.encoding = encoding
    msg.is_bigendian = 1 if big_endian else 0
    order = ">" if big_endian else "<"
    if encoding == "16UC1":
        counts = np.nan_to_num(depth_m * 1000.0, nan=0.0).astype(order + "u2")
        msg.step = 2 * msg.width
        msg.data = counts.tobytes()
    else:
        msg.step = 4 * msg.width
        msg.data = depth_m.astype(order + "f4").tobytes()
    return msg


def cloud_msg(depth_m, frame_id, stamp, padding=0, x_type=PointField.FLOAT32):
    fx, fy, cx, cy = INTRINSICS
    h, w = depth_m.shape
    v, u = np.mgrid[0:h, 0:w]
    points = np.dstack(((u - cx) / fx * depth_m, (v - cy) / fy * depth_m, depth_m))
    msg = PointCloud2()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.height, msg.width = h, w
    x_size = 8 if x_type == PointField.FLOAT64 else 4
    msg.fields = [PointField("x", 0, x_type, 1), PointField("y", x_size, PointField.FLOAT32, 1),
                  PointField("z", x_size + 4, PointField.FLOAT32, 1)]
    msg.point_step = x_size + 8
    msg.row_step = msg.point_step * w + padding
    rows = []
    for r in range(h):
        row = b"".join(struct.pack("<dff" if x_size == 8 else "<fff", *p) for p in points[r])
        rows.append(row + b"\0" * padding)
    msg.data = b"".join(rows)
    msg.is_dense = False
    return msg


class Mapper(object):
    """A mapper under test: its inputs, its stats and its saved map."""

    def __init__(self, ns, input_kind, workdir):
        self.ns = ns
        self.workdir = workdir
        self.frame_pub = rospy.Publisher(ns + ("/points" if input_kind == "points" else "/depth"),
                                         PointCloud2 if input_kind == "points" else Image,
                                         queue_size=1)
        self.info_pub = rospy.Publisher(ns + "/camera_info", CameraInfo, queue_size=1, latch=True)
        self.stats = {}
        self.condition = threading.Condition()
        self.sub = rospy.Subscriber(ns + "/scan_stats", ScanStats, self._on_stats, queue_size=50)
        for service in ("save_map", "load_map"):
            rospy.wait_for_service(ns + "/mapper/" + service, timeout=60.0)
        self.save = rospy.ServiceProxy(ns + "/mapper/save_map", SaveMap)
        self.load = rospy.ServiceProxy(ns + "/mapper/load_map", LoadMap)
        deadline = time.time() + 30.0
        while (self.frame_pub.get_num_connections() == 0 or self.sub.get_num_connections() == 0
               or self.info_pub.get_num_connections() == 0) and time.time() < deadline:
            time.sleep(0.05)
        self.set_info(camera_info_msg(WIDTH, HEIGHT, rospy.Time.now(), "fuzz", INTRINSICS))

    def _on_stats(self, msg):
        with self.condition:
            self.stats[msg.header.stamp] = msg
            self.condition.notify_all()

    def set_info(self, msg):
        self.info_pub.publish(msg)
        time.sleep(0.3)  # latched; let the mapper take it before the next frame

    def send(self, msg, timeout_s=60.0):
        """Publishes a frame; returns its ScanStats (None if none came)."""
        self.frame_pub.publish(msg)
        deadline = time.time() + timeout_s
        with self.condition:
            while msg.header.stamp not in self.stats and time.time() < deadline:
                self.condition.wait(0.2)
            return self.stats.get(msg.header.stamp)

    def map_bytes(self):
        path = os.path.join(self.workdir, self.ns.strip("/") + "_map.ply")
        answer = self.save(path)
        assert answer.success, answer.message
        with open(path, "rb") as stream:
            return stream.read()


class FuzzInputsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_fuzz_inputs")
        cls.workdir = tempfile.mkdtemp(prefix="pe_fuzz_")
        cls.tum = rospy.get_param("~tum_folder")
        frames, _ = read_tum_folder(cls.tum)
        # A small map of the first frames, loaded into both mappers.
        seed_map = os.path.join(cls.workdir, "seed_map.ply")
        build_map = roslib.packages.find_node("polyhedral_exploration", "build_map")[0]
        subprocess.run([build_map, cls.tum, "--max-frames", "12", "--output", seed_map],
                       check=True, stdout=subprocess.DEVNULL)
        # Static views near the map's: new views (away from its keyframes), in its free space.
        broadcaster = tf2_ros.StaticTransformBroadcaster()
        transforms = []
        base = frames[5].pose
        for k, name in enumerate(FRAMES + ["nan_view", "far_view"]):
            t = TransformStamped()
            t.header.frame_id = "world"
            t.child_frame_id = name
            angle = 0.3 * (k % 5 - 2)
            (t.transform.translation.x, t.transform.translation.y,
             t.transform.translation.z) = (base[0] + 0.15 * (k % 4), base[1] + 0.1 * (k % 3),
                                           base[2])
            # The TUM view turned about its optical y axis (its image stays upright).
            (t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z,
             t.transform.rotation.w) = quaternion_product(
                 base[3:], (0.0, math.sin(angle / 2), 0.0, math.cos(angle / 2)))
            if name == "nan_view":
                t.transform.translation.x = float("nan")
            if name == "far_view":
                t.transform.translation.x = 1e300
            transforms.append(t)
        broadcaster.sendTransform(transforms)
        cls.depth = read_depth_png(frames[8].depth_path)[::SCALE, ::SCALE].copy()
        cls.mappers = {"depth": Mapper("/fuzz", "depth", cls.workdir),
                       "points": Mapper("/fuzz_cloud", "points", cls.workdir)}
        for mapper in cls.mappers.values():
            answer = mapper.load(seed_map)
            assert answer.success, answer.message
        cls.stamp = 1500000000.0
        cls.view = 0
        time.sleep(1.0)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.workdir, ignore_errors=True)

    def next_stamp(self):
        self.__class__.stamp += 1.0
        return rospy.Time.from_sec(self.stamp)

    def next_view(self):
        self.__class__.view += 1
        return FRAMES[self.view % len(FRAMES)]

    def check(self, mapper, msg, expected=None, what=""):
        """Sends msg; checks its ScanStats and that a refused frame left the map as it was.
        `expected`: None (either way), True (integrated) or a substring of the refusal."""
        before = mapper.map_bytes()
        stats = mapper.send(msg)
        self.assertIsNotNone(stats, "%s: the mapper answers every frame" % what)
        if expected is True:
            self.assertTrue(stats.integrated, "%s: %s" % (what, stats.union_status))
        elif expected is not None:
            self.assertFalse(stats.integrated, what)
            self.assertIn(expected, stats.union_status, what)
        if not stats.integrated:
            self.assertTrue(stats.union_status, "%s: a refusal says why" % what)
            self.assertNotIn("\n", stats.union_status, what)
            self.assertEqual(mapper.map_bytes(), before, "%s: a refused frame changed the map: %s"
                             % (what, stats.union_status))
        return stats

    def test_a_kinds_of_bad_depth_images(self):
        mapper = self.mappers["depth"]
        d = self.depth
        good = lambda **kw: image_msg(d, self.next_view(), self.next_stamp(), **kw)
        self.check(mapper, good(), True, "a valid frame")
        self.check(mapper, good(encoding="16UC1"), True, "16UC1 millimetres")
        self.check(mapper, good(big_endian=True), True, "big-endian 32FC1")
        for encoding in ("rgb8", "mono8", "bgra8", "bogus", ""):
            msg = good()
            msg.encoding = encoding
            self.check(mapper, msg, "encoding", encoding)
        msg = good()
        msg.data = bytes(msg.data) + b"\0"
        self.check(mapper, msg, "data holds", "one byte long")
        msg = good()
        msg.data = bytes(msg.data)[:-1]
        self.check(mapper, msg, "data holds", "one byte short")
        msg = good()
        msg.step = 4 * WIDTH - 4
        self.check(mapper, msg, "step", "step below the row")
        msg = good()
        msg.width, msg.height = 0, 0
        self.check(mapper, msg, "is 0x0", "no pixels")
        msg = good()
        msg.width = 2 ** 31
        self.check(mapper, msg, "allowed", "2^31 pixels wide")
        msg = good()
        msg.header.stamp = rospy.Time(0)
        self.check(mapper, msg, "stamp is 0", "stamp 0")
        for frame, reason in (("", "no frame id"), ("nowhere", "no transform"),
                              ("nan_view", "no transform"), ("far_view", "lies at")):
            msg = good()
            msg.header.frame_id = frame
            self.check(mapper, msg, reason, "frame '%s'" % frame)
        for value, what in ((float("nan"), "all NaN"), (0.0, "all 0"), (1e30, "all 1e30"),
                            (-2.0, "all negative"), (float("inf"), "all inf")):
            self.check(mapper, image_msg(np.full_like(d, value), self.next_view(),
                                         self.next_stamp()), "no valid depth pixel", what)
        self.check(mapper, image_msg(d[:60, :80].copy(), self.next_view(), self.next_stamp()),
                   "camera info", "another size than the camera info")

    def test_b_kinds_of_bad_camera_infos(self):
        mapper = self.mappers["depth"]
        fx, fy, cx, cy = INTRINSICS
        for K, reason, what in (
                ([float("nan"), 0, cx, 0, fy, cy, 0, 0, 1], "not finite", "NaN fx"),
                ([1e-300, 0, cx, 0, fy, cy, 0, 0, 1], "nonsense camera intrinsics", "fx 1e-300"),
                ([0, 0, 0, 0, 0, 0, 0, 0, 0], "pinhole", "K zero"),
                ([fx, 0, 1e9, 0, fy, cy, 0, 0, 1], "nonsense camera intrinsics", "cx 1e9"),
                ([fx, 0, cx, 0, fy, cy, 0, 0, 0], "pinhole", "K[8] 0")):
            info = camera_info_msg(WIDTH, HEIGHT, rospy.Time.now(), "fuzz", INTRINSICS)
            info.K = K
            mapper.set_info(info)
            self.check(mapper, image_msg(self.depth, self.next_view(), self.next_stamp()), reason,
                       what)
        mapper.set_info(camera_info_msg(WIDTH, HEIGHT, rospy.Time.now(), "fuzz", INTRINSICS))
        self.check(mapper, image_msg(self.depth, self.next_view(), self.next_stamp()), None,
                   "a valid frame after them")

    def test_c_kinds_of_bad_clouds(self):
        mapper = self.mappers["points"]
        d = self.depth
        good = lambda **kw: cloud_msg(d, self.next_view(), self.next_stamp(), **kw)
        self.check(mapper, good(), True, "a valid cloud")
        self.check(mapper, good(padding=8), True, "rows padded (row_step > width x point_step)")
        msg = good()
        msg.data = bytes(msg.data) + b"\0"
        self.check(mapper, msg, "data holds", "one byte long")
        msg = good()
        msg.fields[0].offset = 2 ** 31
        self.check(mapper, msg, "beyond its point_step", "x at offset 2^31")
        msg = good()
        msg.row_step = msg.point_step * WIDTH - 1
        self.check(mapper, msg, "row_step", "row_step below the row")
        msg = good()
        msg.point_step = 0
        self.check(mapper, msg, "point_step", "point_step 0")
        self.check(mapper, good(x_type=PointField.FLOAT64), "not one float32", "float64 x")
        msg = good()
        msg.fields = msg.fields[:2]
        self.check(mapper, msg, "no field 'z'", "no z")
        msg = good()
        msg.height, msg.width = 1, WIDTH * HEIGHT
        msg.row_step = msg.point_step * msg.width
        self.check(mapper, msg, "not organized", "unorganized")
        stats = self.check(mapper, cloud_msg(np.full_like(d, 1e30), self.next_view(),
                                             self.next_stamp()), None, "coordinates 1e30")
        self.assertFalse(stats.integrated)

    def test_d_mutations(self):
        rng = random.Random(27)
        valid = {"depth": lambda: image_msg(self.depth, self.next_view(), self.next_stamp()),
                 "points": lambda: cloud_msg(self.depth, self.next_view(), self.next_stamp())}
        outcomes = {True: 0, False: 0}
        for i in range(90):
            kind = "depth" if i % 3 else "points"
            msg = valid[kind]()
            data = bytearray(msg.data)
            choice = rng.randrange(7)
            if choice == 0:  # a size field
                field = rng.choice(["width", "height"] + (["step"] if kind == "depth" else
                                                         ["point_step", "row_step"]))
                setattr(msg, field, rng.choice([0, 1, 2, 3, 7, 2 ** 16, 2 ** 31, 2 ** 32 - 1,
                                                getattr(msg, field) + rng.choice([-1, 1, 4])]))
            elif choice == 1:  # the data cut or extended
                data = data[:rng.randrange(len(data))] if rng.random() < 0.5 else \
                    data + bytearray(rng.randrange(1, 64))
            elif choice == 2:  # bytes of the data set to boundary values
                for _ in range(rng.randrange(1, 400)):
                    at = rng.randrange(len(data) - 4)
                    data[at:at + 4] = rng.choice([b"\xff\xff\xff\xff", b"\x00\x00\x80\x7f",
                                                  b"\xff\xff\x7f\x7f", b"\x00\x00\xc0\x7f"])
            elif choice == 3:  # random bit flips everywhere
                for _ in range(rng.randrange(1, 2000)):
                    data[rng.randrange(len(data))] ^= 1 << rng.randrange(8)
            elif choice == 4 and kind == "depth":
                msg.encoding = rng.choice(["16UC1", "mono16", "32FC1", "32FC2", "8UC1", "rgb8"])
            elif choice == 4:
                field = rng.choice(msg.fields)
                field.offset = rng.choice([0, 4, 8, 11, 12, 2 ** 31, 2 ** 32 - 1])
            elif choice == 5:
                msg.is_bigendian = 1 - msg.is_bigendian
            msg.data = bytes(data)
            stats = self.check(self.mappers[kind], msg, None, "mutation %d (%s, %d)"
                               % (i, kind, choice))
            outcomes[stats.integrated] += 1
        self.assertGreater(outcomes[False], 20)
        self.assertGreater(outcomes[True], 5)
        # The manager survived all of it: both mappers still take a valid frame, and their maps
        # load (every block valid).
        for kind, mapper in self.mappers.items():
            self.check(mapper, valid[kind](), None, "a valid frame after the mutations")
            path = os.path.join(self.workdir, kind + "_final.ply")
            self.assertTrue(mapper.save(path).success)
            answer = mapper.load(path)
            self.assertTrue(answer.success, answer.message)

    def test_e_mutated_bags(self):
        bag = os.path.join(self.workdir, "small.bag")
        write_tum_bag(self.tum, bag, max_frames=2)
        with open(bag, "rb") as stream:
            data = bytearray(stream.read())
        rng = random.Random(270)
        play_tum = roslib.packages.find_node("polyhedral_exploration", "play_tum")[0]
        exits = []
        for i in range(8):
            mutated = bytearray(data)
            for _ in range(rng.randrange(1, 6)):
                # Record headers and the index lie at both ends of the bag; images in between.
                at = rng.randrange(4000) if rng.random() < 0.5 else len(mutated) - 1 - \
                    rng.randrange(20000)
                mutated[at] ^= 1 << rng.randrange(8)
            if i == 0:
                mutated = mutated[:len(mutated) // 2]  # a truncated bag
            path = os.path.join(self.workdir, "mutated_%d.bag" % i)
            with open(path, "wb") as stream:
                stream.write(mutated)
            run = subprocess.run([sys.executable, play_tum, path, "--timeout", "60"],
                                 stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=300)
            errors = run.stderr.decode(errors="replace")
            self.assertIn(run.returncode, (0, 1), errors)
            self.assertNotIn("Traceback", errors)
            if run.returncode == 1:  # the last line says why (above it: the progress bar)
                last = errors.strip().splitlines()[-1]
                self.assertTrue(last.startswith("play_tum: ") and path in last, errors)
            exits.append(run.returncode)
        self.assertIn(1, exits)  # the truncated one
        run = subprocess.run([sys.executable, play_tum, bag, "--rate", "nan"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=60)
        self.assertEqual(run.returncode, 2, run.stderr)


if __name__ == "__main__":
    rostest.rosrun("polyhedral_exploration", "fuzz_inputs", FuzzInputsTest, sys.argv)
