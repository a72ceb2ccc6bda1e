#!/usr/bin/env python3
"""rostest: the shipped TUM frames, as a bag made by tum_to_bag, played lockstep to the mapper
nodelet's depth-image input and, through depth_image_proc/point_cloud_xyz, to a second mapper's
cloud input (test/ros/mapper_pipeline.test): both take every frame and make the same map. Then a
mapper without camera info, and live reconfiguration. (Hostile input: test_fuzz_inputs.py.)"""
import os
import shutil
import struct
import sys
import tempfile
import threading
import time
import unittest

import dynamic_reconfigure.client
import rospy
import rostest
from nav_msgs.msg import Path
from sensor_msgs.msg import Image
from visualization_msgs.msg import MarkerArray

from polyhedral_exploration.lockstep_player import LockstepPlayer
from polyhedral_exploration.msg import PolyhedralMap, ScanStats
from polyhedral_exploration.srv import SaveMap
from polyhedral_exploration.tum_bag import OPTICAL_FRAME, write_tum_bag


class Latest(object):
    """The last message of a topic."""

    def __init__(self, topic, kind):
        self.msg = None
        self.count = 0
        self._sub = rospy.Subscriber(topic, kind, self._store, queue_size=5)

    def _store(self, msg):
        self.msg = msg
        self.count += 1


def closed_and_oriented(map_msg):
    """Every directed edge once, and its reverse once: closed, manifold edges, oriented."""
    directed = set()
    t = map_msg.triangles
    for f in range(len(t) // 3):
        for a, b in ((t[3 * f], t[3 * f + 1]), (t[3 * f + 1], t[3 * f + 2]),
                     (t[3 * f + 2], t[3 * f])):
            if (a, b) in directed:
                return False
            directed.add((a, b))
    return all((b, a) in directed for a, b in directed)


def depth_image(width, height, value, frame_id, stamp):
    msg = Image()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.width, msg.height = width, height
    msg.encoding = "32FC1"
    msg.step = 4 * width
    msg.data = struct.pack("<f", value) * (width * height)
    return msg


class MapperPipelineTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_mapper_pipeline")
        cls.workdir = tempfile.mkdtemp(prefix="pe_rostest_")
        cls.bag = os.path.join(cls.workdir, "fr1_xyz.bag")
        cls.written, _ = write_tum_bag(rospy.get_param("~tum_folder"), cls.bag)
        cls.map = Latest("/map", PolyhedralMap)
        cls.frontiers = Latest("/frontiers", MarkerArray)
        cls.path = Latest("/path", Path)
        cls.stats = Latest("/scan_stats", ScanStats)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.workdir, ignore_errors=True)

    def test_a_every_shipped_frame_is_integrated(self):
        player = LockstepPlayer(self.bag, ["/scan_stats", "/cloud/scan_stats"],
                                frame_timeout_s=120.0)
        player.wait_for_pipeline()
        stats = player.play()
        cloud_stats = player.stats_by_topic["/cloud/scan_stats"]
        self.assertEqual(self.written, 200)
        self.assertEqual(len(stats), 200, "a ScanStats for every frame played")
        failures = [(s.header.stamp.to_sec(), s.union_status) for s in stats if not s.integrated]
        self.assertEqual(failures, [])
        keyframes = sum(1 for s in stats if s.keyframe)
        self.assertGreaterEqual(keyframes, 12)
        # Retries, welds and cuts are per frame: a frame that unions nothing reports none.
        self.assertEqual([(s.retries, s.welded_clusters, s.welds_refused, s.intersection_vertices,
                           s.unsimplified_faces) for s in stats if not s.keyframe
                          and (s.retries or s.welded_clusters or s.welds_refused or s.intersection_vertices
                               or s.unsimplified_faces)], [])
        # The news rule (keyframe_news_fraction 0.05): a frame tested for news and not taken saw less
        # than 5% of its points outside the map, and some frames were taken for their news alone.
        # -1: not tested.
        self.assertEqual([s.news_fraction for s in stats
                          if not (s.news_fraction == -1.0 or 0.0 <= s.news_fraction <= 1.0)], [])
        self.assertEqual([s.news_fraction for s in stats if s.news_fraction >= 0.05 and not s.keyframe], [])
        self.assertGreater(sum(1 for s in stats if s.keyframe and s.news_fraction >= 0.05), 0)
        # The keyframes' unions cut the map (the first keyframe only fills empty blocks).
        self.assertGreater(sum(s.intersection_vertices for s in stats), 0)
        for s in stats:
            self.assertEqual(s.header.frame_id, OPTICAL_FRAME,
                             "the TUM frame id, leading '/' and all, reached the mapper")
        time.sleep(1.0)
        self.assertIsNotNone(self.map.msg, "the map was published")
        self.assertTrue(closed_and_oriented(self.map.msg), "the map message is a closed mesh")
        self.assertEqual(len(self.map.msg.face_types), len(self.map.msg.triangles) // 3)
        self.assertGreater(self.map.msg.volume_m3, 1.0)
        self.assertIn(PolyhedralMap.OBSTACLE, self.map.msg.face_types)
        self.assertIn(PolyhedralMap.FRONTIER_FAR, self.map.msg.face_types)
        self.assertEqual(self.map.msg.header.frame_id, "world")
        self.assertIsNotNone(self.frontiers.msg)
        self.assertGreater(len(self.frontiers.msg.markers[0].points), 10)
        self.assertIsNotNone(self.path.msg, "a path was published")
        self.assertGreaterEqual(len(self.path.msg.poses), 2, "a path to a frontier")
        # The cloud input took the same frames and made the same map, byte for byte: the cloud
        # holds each pixel's depth as its z.
        self.assertEqual(len(cloud_stats), 200)
        self.assertEqual([s.union_status for s in cloud_stats], [s.union_status for s in stats])
        maps = {}
        for name in ("/mapper", "/cloud/mapper"):
            path = os.path.join(self.workdir, name.replace("/", "_") + ".ply")
            rospy.wait_for_service(name + "/save_map", timeout=30.0)
            answer = rospy.ServiceProxy(name + "/save_map", SaveMap)(path)
            self.assertTrue(answer.success, answer.message)
            with open(path, "rb") as stream:
                maps[name] = stream.read()
        self.assertEqual(maps["/mapper"], maps["/cloud/mapper"])

    def bad_frame(self, msg, expected_reason, ns):
        """Publishes the depth image msg to the mapper in namespace `ns`; returns its ScanStats."""
        done = threading.Event()
        result = []

        def on_stats(stats):
            if stats.header.stamp == msg.header.stamp:
                result.append(stats)
                done.set()

        sub = rospy.Subscriber(ns + "/scan_stats", ScanStats, on_stats, queue_size=10)
        pub = rospy.Publisher(ns + "/depth", Image, queue_size=1, latch=True)
        deadline = time.time() + 10.0
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.05)
        time.sleep(0.3)
        pub.publish(msg)
        self.assertTrue(done.wait(15.0), "the mapper reports the bad frame")
        sub.unregister()
        pub.unregister()
        stats = result[0]
        self.assertFalse(stats.integrated)
        self.assertIn(expected_reason, stats.union_status)
        return stats

    def test_b2_no_camera_info_is_reported(self):
        msg = depth_image(640, 480, 1.0, OPTICAL_FRAME, rospy.Time.from_sec(1500000010.0))
        stats = self.bad_frame(msg, "no camera info", ns="/no_info")
        self.assertEqual(stats.map_faces, 0, "that mapper's map stays empty")

    def test_c_live_parameters_take_effect(self):
        """dynamic_reconfigure: a new robot radius is taken; keyframe_distance 5 m (and no news
        rule) makes every view a known one (the map no longer unions anything)."""
        client = dynamic_reconfigure.client.Client("/mapper", timeout=30)
        result = client.update_configuration({"robot_radius": 0.3, "keyframe_distance": 5.0,
                                              "keyframe_angle": 180.0, "keyframe_news_fraction": 0.0})
        self.assertAlmostEqual(result["robot_radius"], 0.3)
        player = LockstepPlayer(self.bag, frame_timeout_s=60.0, max_frames=3)
        player.wait_for_pipeline()
        stats = player.play()
        self.assertEqual(len(stats), 3)
        for s in stats:
            self.assertTrue(s.integrated)
            self.assertIn("no new view", s.union_status)


if __name__ == "__main__":
    rostest.rosrun("polyhedral_exploration", "mapper_pipeline", MapperPipelineTest, sys.argv)
