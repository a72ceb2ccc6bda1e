"""The exploration loop as a ROS node: exploration.py's Explorer fed by the mapper and the robot.

Per frame the mapper reports (scan_stats): the robot's pose from TF, the map's measures within
the bounds every `measure_period` simulated seconds (the mapper's ~measure), a decision of the
Explorer (plans through the mapper's ~plan_path), a path to the robot (nav_msgs/Path on
robot/path: positions, and yaws as orientations), markers for rviz, and a LoopReady (for a
simulator's lockstep). The interface is a robot's: anything that follows a nav_msgs/Path and
publishes its TF can be explored with. At the end it writes the run's outputs to `output`.
"""
import json
import math
import os
import queue
import time

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Point, PoseStamped
from nav_msgs.msg import Path
from scipy.spatial import cKDTree
from sensor_msgs.msg import PointCloud2
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from polyhedral_exploration.atomic_output import atomic_open, atomic_path
from polyhedral_exploration.evaluation import triangle_areas
from polyhedral_exploration.exploration import ExplorationConfig, Explorer, Observation, Plan
from polyhedral_exploration.map_message import (FRONTIER_FAR, FRONTIER_OCCLUSION, cloud_points,
                                                map_faces)
from polyhedral_exploration.msg import LoopReady, PolyhedralMap, RobotStatus, ScanStats
from polyhedral_exploration.srv import MeasureMap, PlanPath, SaveMap


class ExploreError(RuntimeError):
    """A reason the loop cannot run (one line)."""


def parse_bounds(value):
    """Bounds from a parameter: a list of 6 numbers or a string "xmin ymin zmin xmax ymax zmax"."""
    words = value.split() if isinstance(value, str) else list(value)
    try:
        numbers = [float(w) for w in words]
    except (TypeError, ValueError):
        raise ExploreError("~bounds is '%s'; allowed: \"xmin ymin zmin xmax ymax zmax\"" % value)
    if len(numbers) != 6:
        raise ExploreError("~bounds needs 6 numbers xmin ymin zmin xmax ymax zmax, got %d"
                           % len(numbers))
    return numbers


def point_msg(p):
    return Point(float(p[0]), float(p[1]), float(p[2]))


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def median(values):
    return float(np.median(values)) if values else 0.0


class MapperPlanner(object):
    """The Explorer's planner: the mapper's ~plan_path service."""

    def __init__(self, mapper, timeout_s):
        for service in ("plan_path", "measure", "save_map"):
            try:
                rospy.wait_for_service(mapper + "/" + service, timeout=timeout_s)
            except rospy.ROSException:
                if rospy.is_shutdown():  # the launch is ending (another node failed): no reason
                    raise ExploreError("shut down") from None
                raise ExploreError("no mapper answering: %s/%s is not there after %g s"
                                   % (mapper, service, timeout_s)) from None
        self._plan = rospy.ServiceProxy(mapper + "/plan_path", PlanPath)
        self.plan_ms = []
        # Metres the paths the robot follows keep from the frontiers with the unknown below them
        # (PlanPath.frontier_clearance): the simulated robot's 0.2 m and a margin, so that it never
        # flies into the unknown over furniture it has only seen from below.
        self.frontier_clearance = float(rospy.get_param("~frontier_clearance", 0.25))

    def _call(self, start, goal=None, bounds=(), blacklist=()):
        request = dict(start=point_msg(start), to_goal=goal is not None,
                       goal=point_msg(goal if goal is not None else start),
                       bounds=list(bounds), blacklist=[point_msg(p) for p in blacklist],
                       frontier_clearance=self.frontier_clearance)
        answer = self._plan(**request)
        self.plan_ms.append(answer.plan_ms)
        if not answer.success:
            rospy.logwarn_throttle(10.0, "explore: planning failed: %s" % answer.message)
            return Plan(message=answer.message)
        c, n = answer.frontier_centroid, answer.frontier_normal
        frontier = answer.goal_type == "frontier"
        return Plan(answer.goal_type,
                    [(p.pose.position.x, p.pose.position.y, p.pose.position.z)
                     for p in answer.path.poses],
                    answer.length_m, (c.x, c.y, c.z) if frontier else None,
                    answer.message, answer.frontiers_in_bounds, answer.frontiers_blacklisted,
                    answer.frontiers_unreached, (n.x, n.y, n.z) if frontier else None)

    def nearest_frontier(self, start, bounds, blacklist):
        return self._call(start, bounds=bounds, blacklist=blacklist)

    def path_to(self, start, goal):
        return self._call(start, goal=goal)


class FrontierIndex(object):
    """The map's goal-sized frontier faces, for frontier_near: from the latched PolyhedralMap (its
    frontier faces of at least min_area_m2), or from a cloud of the faces of the goal-sized
    frontiers (the OctoMap baseline's frontier_goals)."""

    def __init__(self, min_area_m2):
        self.min_area_m2 = min_area_m2
        self.stamp = rospy.Time(0)
        self._tree = None

    def update(self, msg):
        if isinstance(msg, PointCloud2):
            centroids = cloud_points(msg)
        else:
            faces, types = map_faces(msg)
            corners = faces[(types >= FRONTIER_FAR) & (types <= FRONTIER_OCCLUSION)]
            centroids = corners.mean(axis=1)[triangle_areas(corners) >= self.min_area_m2]
        self._tree = cKDTree(centroids) if len(centroids) else None
        self.stamp = msg.header.stamp

    def __call__(self, point, radius):
        return self._tree is not None and len(self._tree.query_ball_point(point, radius)) > 0


class ExploreNode(object):
    def __init__(self):
        p = rospy.get_param
        self.output = p("~output", "")
        self.map_file = p("~map_file", "map.ply")  # the mapper's save_map writes it into output
        self.mapper = p("~mapper", "/mapper")
        self.world_frame = p("~world_frame", "world")
        self.base_frame = p("~base_frame", "base_link")
        self.camera_frame = p("~camera_frame", "camera_depth_optical_frame")
        self.measure_period = float(p("~measure_period", 1.0))
        self.frame_timeout = float(p("~frame_timeout", 120.0))
        bounds = parse_bounds(p("~bounds", ""))
        # Every setting of the loop is a private parameter of the same name.
        settings = {name: p("~" + name) for name in ExplorationConfig.SETTINGS
                    if rospy.has_param("~" + name)}
        try:
            self.config = ExplorationConfig(bounds, **settings)
        except ValueError as error:
            raise ExploreError(str(error)) from None
        self.wall_start = time.time()
        self.planner = MapperPlanner(self.mapper, float(p("~mapper_timeout", 60.0)))
        self.measure = rospy.ServiceProxy(self.mapper + "/measure", MeasureMap)
        self.save_map = rospy.ServiceProxy(self.mapper + "/save_map", SaveMap)
        self.frontiers = FrontierIndex(float(p(self.mapper + "/min_frontier_area", 0.01)))
        self.blacklist_radius = float(p(self.mapper + "/blacklist_radius", 0.3))
        self.explorer = Explorer(self.config, self.planner, self.frontiers)
        self.tf = tf2_ros.Buffer(rospy.Duration(120.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf)
        self.frames = queue.Queue()
        self.maps = queue.Queue()
        self.collisions = 0
        self.stats = []         # (frame_ms, keyframe) per frame
        self.trajectory = []    # (stamp, tx ty tz qx qy qz qw) of the camera's optical frame
        self.progress = []      # per measure: sim time, volume, areas, path length
        self.position = None    # the robot's, at the last frame
        self.path_length_m = 0.0
        self.paths_sent = 0
        self.last_measure = None
        self._blacklisted = 0      # blacklist entries logged
        self._logged_goal = None
        self.seconds = {"tf": 0.0, "map": 0.0, "measure": 0.0, "decide": 0.0, "wait": 0.0}
        self.path_pub = rospy.Publisher("robot/path", Path, queue_size=10)
        self.marker_pub = rospy.Publisher("explore/markers", MarkerArray, queue_size=2, latch=True)
        rospy.Subscriber(p("~stats_topic", "/scan_stats"), ScanStats, self.frames.put,
                         queue_size=100)
        goals = p("~frontier_goals", "")  # a cloud topic instead of the map's frontier faces
        if goals:
            rospy.Subscriber(goals, PointCloud2, self.maps.put, queue_size=10)
        else:
            rospy.Subscriber("/map", PolyhedralMap, self.maps.put, queue_size=10)
        rospy.Subscriber("robot/status", RobotStatus, self._on_status, queue_size=10)
        # Last: a lockstep simulator starts when it sees this publisher, and the frames' stats
        # must find the subscriber above by then.
        self.ready_pub = rospy.Publisher("explore/ready", LoopReady, queue_size=10)

    def _on_status(self, msg):
        self.collisions = max(self.collisions, msg.collisions)

    def _pose(self, frame, stamp):
        deadline = time.time() + 10.0
        while not rospy.is_shutdown():
            try:
                return self.tf.lookup_transform(self.world_frame, frame, stamp).transform
            except (tf2_ros.LookupException, tf2_ros.ExtrapolationException,
                    tf2_ros.ConnectivityException) as error:
                if time.time() > deadline:
                    raise ExploreError("no transform %s <- %s at %.3f s: %s"
                                       % (self.world_frame, frame, stamp.to_sec(), error))
                time.sleep(0.005)
        raise ExploreError("shut down")

    def _latest_map(self, stamp):
        """The map as of `stamp` (the mapper publishes it before that frame's stats)."""
        deadline = time.time() + 10.0
        while self.frontiers.stamp < stamp and time.time() < deadline:
            try:
                self.frontiers.update(self.maps.get(timeout=0.05))
            except queue.Empty:
                pass
        while not self.maps.empty():
            self.frontiers.update(self.maps.get())

    def run(self):
        rospy.loginfo("explore: bounds %s, time limit %g s" % (self.config.bounds,
                                                               self.config.time_limit_s))
        decision = None
        while not rospy.is_shutdown():
            waited = time.time()
            try:
                stats = self.frames.get(timeout=self.frame_timeout)
                self.seconds["wait"] += time.time() - waited
            except queue.Empty:
                raise ExploreError("no frame from the mapper for %g s: is the robot's camera "
                                   "running?" % self.frame_timeout) from None
            decision = self._frame(stats)
            if decision.status is not None:
                break
        if decision is not None and decision.status is not None:
            self._finish(decision)

    def _frame(self, stats):
        stamp = stats.header.stamp
        clock = time.time()
        base = self._pose(self.base_frame, stamp)
        optical = self._pose(self.camera_frame, stamp)
        self.seconds["tf"] += time.time() - clock
        position = np.array([base.translation.x, base.translation.y, base.translation.z])
        if not self.trajectory and not self.config.contains(position):
            raise ExploreError("the robot's start (%.2f %.2f %.2f) lies outside the bounds %s"
                               % (position[0], position[1], position[2], self.config.bounds))
        t, q = optical.translation, optical.rotation
        self.trajectory.append((stamp.to_sec(), t.x, t.y, t.z, q.x, q.y, q.z, q.w))
        if self.position is not None:
            self.path_length_m += float(np.linalg.norm(position - self.position))
        self.position = position
        self.stats.append((stats.frame_ms, stats.keyframe))
        clock = time.time()
        if stats.keyframe:
            self._latest_map(stamp)
        self.seconds["map"] += time.time() - clock
        clock = time.time()
        sim_time = stamp.to_sec() - self.trajectory[0][0]
        volume = area = None
        if self.last_measure is None or sim_time - self.last_measure >= self.measure_period - 1e-6:
            self.last_measure = sim_time
            measured = self.measure(bounds=list(self.config.bounds))
            volume, area = measured.volume_m3, measured.obstacle_area_m2
            self.progress.append({"sim_time_s": sim_time, "free_volume_m3": volume,
                                  "obstacle_area_m2": area,
                                  "frontier_area_m2": measured.frontier_area_m2,
                                  "path_length_m": self.path_length_m})
        self.seconds["measure"] += time.time() - clock
        clock = time.time()
        decision = self.explorer.step(Observation(sim_time, position, yaw_of(base.rotation),
                                                  stats.keyframe, volume, area))
        self.seconds["decide"] += time.time() - clock
        self._log_events()
        if decision.path is not None:
            self._send_path(decision.path, stamp)
        self._publish_markers(stamp, optical)
        ready = LoopReady()
        ready.header.stamp = stamp
        ready.paths_sent = self.paths_sent
        self.ready_pub.publish(ready)
        return decision

    def _log_events(self):
        """One line per new goal and per blacklisted frontier (rare events, for the log)."""
        explorer = self.explorer
        for centroid, why in explorer.blacklist[self._blacklisted:]:
            rospy.loginfo("explore: frontier at (%.2f %.2f %.2f) blacklisted: %s"
                          % (centroid[0], centroid[1], centroid[2], why))
        self._blacklisted = len(explorer.blacklist)
        goal = None if explorer.goal is None else tuple(np.round(explorer.goal, 2))
        if goal is not None and goal != self._logged_goal:
            how = "approached along its path" if explorer.view is None else \
                "looked at from (%.2f %.2f %.2f)" % tuple(explorer.view[0])
            facing = "" if explorer.goal_normal is None else \
                " facing (%.2f %.2f %.2f)" % tuple(explorer.goal_normal)
            rospy.loginfo("explore: goal frontier at (%.2f %.2f %.2f)%s, %s"
                          % (goal + (facing, how)))
        self._logged_goal = goal

    def _send_path(self, waypoints, stamp):
        msg = Path()
        msg.header.stamp = stamp
        msg.header.frame_id = self.world_frame
        for x, y, z, yaw in waypoints:
            pose = PoseStamped()
            pose.header = msg.header
            pose.pose.position = point_msg((x, y, z))
            if yaw is not None:  # an all-zero orientation: keep the yaw
                pose.pose.orientation.z = math.sin(yaw / 2)
                pose.pose.orientation.w = math.cos(yaw / 2)
            msg.poses.append(pose)
        self.path_pub.publish(msg)
        self.paths_sent += 1

    def _publish_markers(self, stamp, optical):
        markers = MarkerArray()

        def marker(ns, kind, rgba, scale):
            m = Marker()
            m.header.stamp = stamp
            m.header.frame_id = self.world_frame
            m.ns, m.id, m.type, m.action = ns, 0, kind, Marker.ADD
            m.pose.orientation.w = 1.0
            m.scale.x = m.scale.y = m.scale.z = scale
            m.color = ColorRGBA(*rgba)
            markers.markers.append(m)
            return m

        goal = marker("goal", Marker.SPHERE, (0.1, 0.4, 1.0, 0.9), 0.2)
        if self.explorer.goal is not None:
            goal.pose.position = point_msg(self.explorer.goal)
        else:
            goal.action = Marker.DELETE
        trajectory = marker("trajectory", Marker.LINE_STRIP, (1.0, 0.8, 0.0, 1.0), 0.03)
        trajectory.points = [point_msg(p[1:4]) for p in self.trajectory]
        if len(trajectory.points) < 2:
            trajectory.action = Marker.DELETE
        blacklist = marker("blacklist", Marker.SPHERE_LIST, (0.3, 0.3, 0.3, 0.5),
                           2.0 * self.blacklist_radius)
        blacklist.points = [point_msg(c) for c, _ in self.explorer.blacklist]
        if not blacklist.points:
            blacklist.action = Marker.DELETE
        frustum = marker("frustum", Marker.LINE_LIST, (0.0, 1.0, 1.0, 1.0), 0.01)
        t, q = optical.translation, optical.rotation
        R = quaternion_matrix((q.x, q.y, q.z, q.w))
        origin = np.array([t.x, t.y, t.z])
        corners = [origin + R.dot(np.array([u, v, 1.0]) * 1.5)
                   for u, v in ((-0.61, -0.46), (0.61, -0.46), (0.61, 0.46), (-0.61, 0.46))]
        for i in range(4):
            frustum.points += [point_msg(origin), point_msg(corners[i]),
                               point_msg(corners[i]), point_msg(corners[(i + 1) % 4])]
        self.marker_pub.publish(markers)

    def _finish(self, decision):
        wall = time.time() - self.wall_start
        measured = self.measure(bounds=list(self.config.bounds))
        last_plan = self.explorer.last_plan
        frame_ms = [s[0] for s in self.stats]
        result = {
            "status": decision.status, "reason": decision.reason,
            "sim_time_s": self.trajectory[-1][0] - self.trajectory[0][0] if self.trajectory else 0,
            "wall_time_s": wall, "path_length_m": self.path_length_m,
            "frames": len(self.stats), "keyframes": sum(1 for s in self.stats if s[1]),
            "plans": len(self.planner.plan_ms),
            "plan_ms": {"median": median(self.planner.plan_ms),
                        "max": max(self.planner.plan_ms, default=0.0)},
            "frame_ms": {"median": median(frame_ms), "max": max(frame_ms, default=0.0)},
            "collisions": self.collisions, "goals_reached": self.explorer.goals_reached,
            "frontiers_blacklisted": len(self.explorer.blacklist),
            "frontiers_left": last_plan.frontiers_in_bounds if last_plan else 0,
            "free_volume_m3": measured.volume_m3, "obstacle_area_m2": measured.obstacle_area_m2,
            "frontier_area_m2": measured.frontier_area_m2, "map_faces": measured.map_faces,
            "map_bytes": measured.map_bytes, "bounds": list(self.config.bounds),
            "loop_wall_s": {k: round(v, 2) for k, v in self.seconds.items()},
        }
        rospy.loginfo("explore: %s after %.1f simulated s (%.1f s wall), %.1f m: %s"
                      % (result["status"], result["sim_time_s"], wall, result["path_length_m"],
                         result["reason"]))
        if self.output:
            self._write(result)

    def _write(self, result):
        os.makedirs(self.output, exist_ok=True)
        answer = self.save_map(os.path.abspath(os.path.join(self.output, self.map_file)))
        if not answer.success:
            raise ExploreError("save_map: %s" % answer.message)
        with atomic_open(os.path.join(self.output, "trajectory.txt")) as stream:
            stream.write("# the camera's optical frame in the world frame (TUM format)\n"
                         "# timestamp tx ty tz qx qy qz qw\n")
            for row in self.trajectory:
                stream.write("%.6f %.6f %.6f %.6f %.7f %.7f %.7f %.7f\n" % row)
        with atomic_open(os.path.join(self.output, "progress.jsonl")) as stream:
            for row in self.progress:
                stream.write(json.dumps(row) + "\n")
        with atomic_open(os.path.join(self.output, "exploration.json")) as stream:
            json.dump(result, stream, indent=1)
        plot_progress(self.progress, os.path.join(self.output, "progress.png"), result)


def quaternion_matrix(q):
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def plot_progress(progress, path, result):
    """Free volume, observed area and frontier area within the bounds against simulated time."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    t = [row["sim_time_s"] for row in progress]
    figure, axes = plt.subplots(1, 3, figsize=(12, 3.4))
    for ax, key, label in zip(axes, ("free_volume_m3", "obstacle_area_m2", "frontier_area_m2"),
                              ("free space (m³)", "observed surface (m²)", "frontier (m²)")):
        ax.plot(t, [row[key] for row in progress])
        ax.set_xlabel("simulated time (s)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    figure.suptitle("%s after %.0f s, %.1f m" % (result["status"], result["sim_time_s"],
                                                 result["path_length_m"]))
    figure.tight_layout()
    with atomic_path(path) as temporary:
        figure.savefig(temporary, dpi=90, format="png")
    plt.close(figure)
