#!/usr/bin/env python3
"""rostest: rviz with the shipped config on a virtual screen, fed a saved map through the
mapper's load_map service, shows white (obstacle) and red (frontier) map pixels in its 3D view;
after the reset service, it shows (almost) none."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import rospkg
import rospy
import rostest
from std_srvs.srv import Trigger

from polyhedral_exploration.rviz_screenshot import map_pixel_counts, take_screenshot
from polyhedral_exploration.srv import LoadMap


class RvizScreenshotTest(unittest.TestCase):
    def test_saved_map_shows_in_rviz(self):
        rospy.init_node("test_rviz_screenshot")
        workdir = tempfile.mkdtemp(prefix="pe_rviz_")
        try:
            map_path = os.path.join(workdir, "map.ply")
            # A small map of the shipped frames: every 20th.
            subprocess.check_call(["rosrun", "polyhedral_exploration", "build_map",
                                   rospy.get_param("~tum_folder"), "--every", "20",
                                   "--output", map_path], stdout=subprocess.DEVNULL)
            rospy.wait_for_service("/mapper/load_map", timeout=60.0)
            loaded = rospy.ServiceProxy("/mapper/load_map", LoadMap)(map_path)
            self.assertTrue(loaded.success, loaded.message)
            config = os.path.join(rospkg.RosPack().get_path("polyhedral_exploration"), "config",
                                  "polyhedral_exploration.rviz")
            shot = os.path.join(workdir, "map.png")
            take_screenshot(config, shot, wait_s=20.0, log_path=os.path.join(workdir, "rviz.log"))
            white, red = map_pixel_counts(shot)
            self.assertGreater(white, 5000, "obstacle faces drawn white")
            self.assertGreater(red, 5000, "frontier faces drawn red")

            reset = rospy.ServiceProxy("/mapper/reset", Trigger)()
            self.assertTrue(reset.success)
            empty = os.path.join(workdir, "empty.png")
            take_screenshot(config, empty, wait_s=12.0)
            white_empty, red_empty = map_pixel_counts(empty)
            self.assertLess(white_empty, white / 20, "without a map nothing white is drawn")
            self.assertLess(red_empty, red / 20, "without a map nothing red is drawn")
        finally:
            shutil.rmtree(workdir, ignore_errors=True)


if __name__ == "__main__":
    rostest.rosrun("polyhedral_exploration", "rviz_screenshot", RvizScreenshotTest, sys.argv)
