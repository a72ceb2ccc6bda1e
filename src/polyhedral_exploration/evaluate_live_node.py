"""evaluate_live as a ROS node: the mapper's map (the latched `map` topic) measured against a
scene's ground truth while an exploration runs (live_evaluation.py's backlog and timeline).

The ground truth is ~ground_truth (the samples PLY observable_surface writes) or, without it,
made at the start from ~scene, ~bounds and ~start: observable from the free space reachable from
the start, as the exploration benchmark measures a run. Each measurement is published on
`evaluation/completion` (MapEvaluation, stamped with the map's simulated time). With ~output, the
rows go to evaluation.jsonl as they come, and at the end evaluation.json (the last row, the time
and path length to 50% and 90%) and evaluation.png (the ratio against simulated time and path
length).
"""
import json
import os
import tempfile
import threading
import time

import numpy as np
import rospy

from polyhedral_exploration.atomic_output import atomic_open
from polyhedral_exploration.evaluation import PlyError, read_ground_truth
from polyhedral_exploration.explore_launch import observable_surface
from polyhedral_exploration.live_evaluation import MapBacklog, Timeline, plot_timeline
from polyhedral_exploration.map_message import OBSTACLE, cloud_points, map_faces
from polyhedral_exploration.msg import MapEvaluation, PolyhedralMap, RobotStatus
from sensor_msgs.msg import PointCloud2


def obstacle_faces(msg):
    """A PolyhedralMap's obstacle triangles (N, 3, 3)."""
    faces, types = map_faces(msg)
    return faces[types == OBSTACLE]


class EvaluateError(RuntimeError):
    pass


def numbers(value, count, name):
    """A parameter of `count` numbers, given as "a b c" or a list."""
    words = value.split() if isinstance(value, str) else list(value)
    try:
        values = [float(v) for v in words]
    except (TypeError, ValueError):
        values = []
    if len(values) < count or not all(np.isfinite(values)):
        raise EvaluateError("~%s must hold %d numbers, not %r" % (name, count, value))
    return values[:count]


class EvaluateLiveNode(object):
    def __init__(self):
        p = rospy.get_param
        self.output = p("~output", "")
        if self.output:
            try:
                os.makedirs(self.output, exist_ok=True)
            except OSError as error:
                raise EvaluateError("~output %s: %s" % (self.output, error)) from None
        self.frame = p("~world_frame", "world")
        try:
            self.backlog = MapBacklog(float(p("~period_s", 10.0)))
        except ValueError as error:
            raise EvaluateError(str(error)) from None
        self.threshold = float(p("~threshold", 0.05))
        self.lock = threading.Lock()
        self.status = []  # (time_s, path_length_m) until the timeline exists
        self.timeline = None
        self.publisher = rospy.Publisher("evaluation/completion", MapEvaluation, queue_size=10,
                                         latch=True)
        # Maps are kept from the start, while the ground truth is made.
        # The map's surface: the obstacle faces of a PolyhedralMap, or (~surface_points, the
        # OctoMap baseline's octomap_point_cloud_centers) a cloud of surface points.
        points_topic = p("~surface_points", "")
        if points_topic:
            rospy.Subscriber(points_topic, PointCloud2, self._surface_callback(cloud_points),
                             queue_size=2)
        else:
            rospy.Subscriber("map", PolyhedralMap, self._surface_callback(obstacle_faces),
                             queue_size=2)
        rospy.Subscriber("robot/status", RobotStatus, self._on_status, queue_size=50)
        observable = self._ground_truth(p)
        try:
            timeline = Timeline(observable, self.threshold)
        except ValueError as error:
            raise EvaluateError(str(error)) from None
        with self.lock:
            for row in self.status:
                timeline.robot_status(*row)
            self.timeline = timeline

    def _ground_truth(self, p):
        path = p("~ground_truth", "")
        if not path:
            scene = p("~scene", "")
            if not scene:
                raise EvaluateError("give ~ground_truth or ~scene (with ~bounds and ~start)")
            bounds = numbers(p("~bounds", ""), 6, "bounds")
            start = numbers(p("~start", ""), 3, "start")
            folder = self.output or tempfile.mkdtemp(prefix="evaluate_live_")
            path = os.path.join(folder, "ground_truth.ply")
            began = time.time()
            done = observable_surface(scene, bounds, start, path, check=False)
            if done.returncode != 0:
                lines = done.stderr.strip().splitlines()
                raise EvaluateError(lines[-1] if lines else "observable_surface failed on " + scene)
            rospy.loginfo("evaluate_live: the ground truth of %s in %.0f s (wall)", scene,
                          time.time() - began)
        try:
            observable, _ = read_ground_truth(path)
        except (OSError, PlyError, ValueError) as error:
            raise EvaluateError("%s: %s" % (path, error)) from None
        return observable

    def _surface_callback(self, surface_of):
        """A subscriber callback that keeps `surface_of(msg)` (a bad message: one line, skipped)."""
        def keep(msg):
            try:
                surface = surface_of(msg)
            except ValueError as error:
                rospy.logerr("evaluate_live: %s; skipped", error)
                return
            with self.lock:
                self.backlog.offer(msg.header.stamp.to_sec(), surface)
        return keep

    def _on_status(self, msg):
        with self.lock:
            if self.timeline is None:
                self.status.append((msg.header.stamp.to_sec(), msg.path_length_m))
            else:
                self.timeline.robot_status(msg.header.stamp.to_sec(), msg.path_length_m)

    def run(self):
        """Measures the kept maps until shut down, then the newest map, and writes the outputs."""
        while not rospy.is_shutdown():
            with self.lock:
                item = self.backlog.pop()
            if item is None:
                time.sleep(0.05)
            elif item[0] > self.timeline.measured_s():
                self._measure(*item)
        with self.lock:
            last = self.backlog.latest
        if last is not None and last[0] > self.timeline.measured_s():
            # The outputs as they stand first: roslaunch kills a node that is still busy 17 s
            # after the launch ends, and a building's last map can take longer to measure.
            self._write_summary(self.timeline.summary())
            self._measure(*last)
        self._finish()

    def _measure(self, time_s, surface):
        row = self.timeline.measure(time_s, surface)
        msg = MapEvaluation(completion_ratio=row["completion_ratio"], threshold_m=self.threshold,
                            ground_truth_samples=len(self.timeline.observable),
                            obstacle_area_m2=row["obstacle_area_m2"],
                            path_length_m=row["path_length_m"])
        msg.header.stamp = rospy.Time.from_sec(time_s)
        msg.header.frame_id = self.frame
        if not rospy.is_shutdown():
            self.publisher.publish(msg)
        if self.output:
            with atomic_open(os.path.join(self.output, "evaluation.jsonl")) as stream:
                for r in self.timeline.rows:
                    stream.write(json.dumps(r) + "\n")

    def _finish(self):
        summary = self.timeline.summary()
        last = summary["last"]
        if last is None:
            print("evaluate_live: no map was measured", flush=True)
            return
        print("evaluate_live: completion ratio %.3f at %.0f simulated s (%d measurements); 90%% %s"
              % (last["completion_ratio"], last["sim_time_s"], summary["measurements"],
                 "at %.0f s, %.1f m" % (summary["reached"]["0.9"]["sim_time_s"],
                                        summary["reached"]["0.9"]["path_length_m"])
                 if summary["reached"]["0.9"] else "not reached"), flush=True)
        self._write_summary(summary)

    def _write_summary(self, summary):
        """evaluation.json and evaluation.png in ~output (nothing without a row or an output)."""
        last = summary["last"]
        if not self.output or last is None:
            return
        with atomic_open(os.path.join(self.output, "evaluation.json")) as stream:
            json.dump(summary, stream, indent=1)
        plot_timeline(self.timeline.rows, os.path.join(self.output, "evaluation.png"),
                      "completion ratio at %g cm: %.3f after %.0f s"
                      % (100 * self.threshold, last["completion_ratio"], last["sim_time_s"]))
