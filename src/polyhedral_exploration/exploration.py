"""The exploration loop's logic, free of ROS: which frontier to go to, when to replan, what to
blacklist, and when exploration has ended. The ROS node (explore_node.py) feeds it one
observation per frame and carries out its decisions; the tests feed it fakes.

The loop (thesis chapter 4): turn once around in place; then, again and again, plan a path to the
nearest reachable frontier within the bounds, follow it, and turn to look at the frontier on
arrival. It replans whenever the map changed (a keyframe: the goal's frontier may be observed,
the path may be blocked), keeping its goal unless another is clearly nearer (hysteresis). A
frontier it failed to observe `max_tries` times (arrived and looked, or blocked on the way) is
blacklisted. It ends by itself: `complete` (no reachable frontier left), `time_limit`, or `stuck`
(no new free space or observed surface for `stuck_time_s`), always with the reason.
"""
import math

import numpy as np

COMPLETE, TIME_LIMIT, STUCK = "complete", "time_limit", "stuck"

# Metres: viewpoints nearer each other than this are one viewpoint.
SAME_VIEWPOINT_M = 0.1


class ExplorationConfig(object):
    """The loop's settings (the node's private parameters of the same names)."""

    def __init__(self, bounds, **overrides):
        self.bounds = tuple(float(v) for v in bounds)  # xmin ymin zmin xmax ymax zmax, metres
        self.time_limit_s = 900.0     # simulated seconds
        self.stuck_time_s = 120.0     # simulated seconds without new free space or surface
        self.min_progress_m3 = 0.05   # free volume that counts as new
        self.min_progress_m2 = 0.05   # observed (obstacle) area that counts as new
        self.max_tries = 2            # failed approaches before a frontier is blacklisted
        self.hysteresis = 0.7         # switch goals only for a path this much shorter
        self.goal_radius = 0.4        # metres: a frontier face this near the goal is the goal's
        self.arrival_tolerance = 0.05  # metres from the path's end
        self.yaw_tolerance_deg = 5.0
        self.stall_frames = 10        # frames on a path without moving 1 cm: blocked
        self.replan_period_s = 1.0    # simulated seconds: a changed map is replanned at most this
                                      # often while a path is followed
        self.view_distance = 1.2      # metres: the robot looks at a frontier from this far (the
                                      # sensor sees nothing nearer than its minimum range)
        self.max_view_elevation_deg = 20.0  # the camera looks at most this far up or down
        self.min_view_incidence_deg = 15.0  # a frontier face is looked at at least this far off
                                            # its plane (edge-on, a view reveals nothing behind it)
        self.max_viewpoints = 40      # viewpoints tried (a plan each; one out of free space
                                      # fails at once) before approaching along the path
        self.top_layer = 0.0          # metres under the bounds' top whose frontiers are goals
                                      # only when no other is reachable (a level camera leaves
                                      # the space right above itself unknown; without a ceiling,
                                      # only views from afar close it: docs/exploration.md);
                                      # 0: all frontiers alike
        self.top_layer_last = True    # False: the top layer's frontiers are never goals (the
                                      # bounds' top over walls without a ceiling)
        for key, value in overrides.items():
            if not hasattr(self, key):
                raise ValueError("unknown exploration setting '%s'" % key)
            if isinstance(getattr(self, key), bool) and not isinstance(value, bool):
                raise ValueError("%s must be true or false; got %r" % (key, value))
            setattr(self, key, type(getattr(self, key))(value))
        self.validate()

    def validate(self):
        lo, hi = np.array(self.bounds[:3]), np.array(self.bounds[3:])
        if len(self.bounds) != 6 or not np.all(np.isfinite(self.bounds)) or not np.all(lo < hi):
            raise ValueError("bounds must be 6 finite numbers xmin ymin zmin xmax ymax zmax, each "
                             "minimum below its maximum; got %s" % (self.bounds,))
        for name, low, high in (("time_limit_s", 0.0, 1e6), ("stuck_time_s", 0.0, 1e6),
                                ("min_progress_m3", 0.0, 1e3), ("min_progress_m2", 0.0, 1e3),
                                ("hysteresis", 0.0, 1.0), ("goal_radius", 0.0, 10.0),
                                ("arrival_tolerance", 0.0, 1.0), ("yaw_tolerance_deg", 0.0, 90.0),
                                ("view_distance", -1e-9, 10.0), ("replan_period_s", -1e-9, 1e4),
                                ("max_view_elevation_deg", 0.0, 89.0),
                                ("min_view_incidence_deg", -1e-9, 89.0),
                                ("top_layer", -1e-9, 10.0)):
            value = getattr(self, name)
            if not (math.isfinite(value) and low < value <= high):
                raise ValueError("%s is %g; allowed: (%g, %g]" % (name, value, low, high))
        if not 1 <= self.max_tries <= 100 or not 1 <= self.stall_frames <= 10000 or \
                not 0 <= self.max_viewpoints <= 100:
            raise ValueError("max_tries and stall_frames must be positive, max_viewpoints not "
                             "negative")

    def lower_bounds(self):
        """The bounds in which frontiers are goals first: `bounds` without the top layer."""
        return self.bounds[:5] + (self.bounds[5] - self.top_layer,)

    def layered(self):
        """Whether frontiers under the top layer come first (a layer thinner than the bounds)."""
        return 0.0 < self.top_layer < self.bounds[5] - self.bounds[2]

    def in_top_layer(self, point):
        return self.layered() and float(point[2]) > self.bounds[5] - self.top_layer

    def contains(self, point):
        p = np.asarray(point, dtype=float)
        return bool(np.all(p >= self.bounds[:3]) and np.all(p <= self.bounds[3:]))


# The names of the settings besides the bounds (the node's parameters).
ExplorationConfig.SETTINGS = tuple(name for name in vars(ExplorationConfig((0, 0, 0, 1, 1, 1)))
                                   if name != "bounds")


class Plan(object):
    """What the planner answered (the mapper's PlanPath service, or a fake)."""

    def __init__(self, goal_type="none", path=(), length_m=0.0, frontier=None, message="",
                 frontiers_in_bounds=0, frontiers_blacklisted=0, frontiers_unreached=0,
                 normal=None):
        self.goal_type = goal_type    # "frontier", "point" or "none"
        self.path = [np.asarray(p, dtype=float) for p in path]
        self.length_m = length_m
        self.frontier = None if frontier is None else np.asarray(frontier, dtype=float)
        # The frontier face's unit normal, into the unknown (None: not known).
        self.normal = None if normal is None else np.asarray(normal, dtype=float)
        self.message = message
        self.frontiers_in_bounds = frontiers_in_bounds
        self.frontiers_blacklisted = frontiers_blacklisted
        self.frontiers_unreached = frontiers_unreached

    @property
    def found(self):
        return self.goal_type != "none" and len(self.path) > 0


class Observation(object):
    """One frame, as the loop sees it."""

    def __init__(self, time_s, position, yaw, map_changed, free_volume_m3=None,
                 obstacle_area_m2=None):
        self.time_s = time_s
        self.position = np.asarray(position, dtype=float)
        self.yaw = yaw                        # radians about world z
        self.map_changed = map_changed        # a keyframe was unioned
        self.free_volume_m3 = free_volume_m3  # within the bounds; None when not measured
        self.obstacle_area_m2 = obstacle_area_m2


class Decision(object):
    """What the loop wants done: a new path to follow (waypoints (x, y, z, yaw or None)), and/or
    the end of exploration (status, reason)."""

    def __init__(self, path=None, status=None, reason=""):
        self.path = path
        self.status = status
        self.reason = reason


def yaw_towards(frm, to, default):
    dx, dy = to[0] - frm[0], to[1] - frm[1]
    return math.atan2(dy, dx) if math.hypot(dx, dy) > 1e-3 else default


def cut_path(points, distance):
    """The polyline without its last `distance` metres (its first point at least)."""
    if not points:
        return []
    lengths = [0.0]
    for a, b in zip(points[:-1], points[1:]):
        lengths.append(lengths[-1] + float(np.linalg.norm(b - a)))
    keep = lengths[-1] - distance
    if keep <= 0.0:
        return [points[0]]
    cut = [points[0]]
    for i in range(1, len(points)):
        if lengths[i] < keep:
            cut.append(points[i])
            continue
        t = (keep - lengths[i - 1]) / max(lengths[i] - lengths[i - 1], 1e-12)
        cut.append(points[i - 1] + t * (points[i] - points[i - 1]))
        break
    return cut


def angle_between(a, b):
    return abs(math.atan2(math.sin(a - b), math.cos(a - b)))


class Explorer(object):
    """The loop's state. `planner` answers nearest_frontier(start, bounds, blacklist) and
    path_to(start, goal) with Plans; `frontier_near(point, radius)` says whether the map still has
    a frontier face there."""

    def __init__(self, config, planner, frontier_near):
        self.config = config
        self.planner = planner
        self.frontier_near = frontier_near
        self.state = "start"
        self.goal = None           # the frontier centroid being approached
        self.view = None           # (viewpoint, yaw) the robot looks at the goal from
        self.goal_normal = None
        self.tries = []            # [(centroid, failed approaches)]
        self.blacklist = []        # [(centroid, reason)]
        self._failed_views = []    # [(centroid, viewpoint)] looked from without observing it
        self.command = None        # the last path sent (waypoints)
        self.goals_reached = 0     # frontiers observed (gone from the map) after being goals
        self.plans = 0
        self.last_plan = None
        self._stalled = 0
        self._planned_at = -1e9
        self._last_position = None
        self._progress = None      # (time, volume, area) of the last progress
        self.status = None
        self.reason = ""

    # ----------------------------------------------------------------------------------------
    def step(self, obs):
        """The decision for one frame."""
        if self.status is not None:
            return Decision(status=self.status, reason=self.reason)
        ended = self._check_end(obs)
        if ended:
            return ended
        moving = self._last_position is not None and \
            np.linalg.norm(obs.position - self._last_position) > 0.01
        self._last_position = obs.position
        if self.state == "start":
            self.state = "turning"
            return self._send(self._turn_in_place(obs))
        if self.state == "turning":
            if self._arrived(obs):
                self.state = "navigating"
                return self._replan(obs)
            return Decision()
        if self.goal is not None and not self.frontier_near(self.goal, self.config.goal_radius):
            self.goals_reached += 1  # its frontier is observed: a new goal
            self._forget_tries(self.goal)
            self.goal = None
            return self._replan(obs)
        if self.state == "navigating":
            if self._arrived(obs):
                self.state = "looking"
                look = self.view[1] if self.view is not None else \
                    (yaw_towards(obs.position, self.goal, obs.yaw) if self.goal is not None
                     else obs.yaw)
                return self._send([(obs.position[0], obs.position[1], obs.position[2], look)])
            self._stalled = 0 if moving else self._stalled + 1
            if self._stalled >= self.config.stall_frames:
                # Blocked: the map holds no obstacle where the robot stopped (one it cannot see,
                # nearer than the sensor's range): that way is tried once only.
                self._stalled = 0
                if self.goal is not None:
                    self._failed_without_replan(self.goal, "blocked on the way",
                                                self.config.max_tries)
                self.goal = None
                return self._replan(obs)
            if self.goal is None or (obs.map_changed and obs.time_s - self._planned_at >=
                                     self.config.replan_period_s):
                return self._replan(obs)
            return Decision()
        if self.state == "looking":
            if self._arrived(obs):
                self.state = "navigating"
                return self._failed(obs, "observed from its frontier's node, still a frontier")
            return Decision()
        raise RuntimeError("unknown state " + self.state)

    def end(self, status, reason):
        self.status, self.reason = status, reason
        return Decision(status=status, reason=reason)

    # ----------------------------------------------------------------------------------------
    def _check_end(self, obs):
        c = self.config
        if obs.time_s >= c.time_limit_s:
            return self.end(TIME_LIMIT, "the time limit of %g simulated seconds passed" %
                            c.time_limit_s)
        if obs.free_volume_m3 is not None:
            if self._progress is None or \
                    obs.free_volume_m3 > self._progress[1] + c.min_progress_m3 or \
                    obs.obstacle_area_m2 > self._progress[2] + c.min_progress_m2:
                self._progress = (obs.time_s, obs.free_volume_m3, obs.obstacle_area_m2)
            elif obs.time_s - self._progress[0] >= c.stuck_time_s:
                return self.end(STUCK, "no new free space (%g m^3) or observed surface (%g m^2) "
                                "for %g simulated seconds" % (c.min_progress_m3,
                                                              c.min_progress_m2, c.stuck_time_s))
        return None

    def _turn_in_place(self, obs):
        x, y, z = obs.position
        return [(x, y, z, obs.yaw + k * math.pi / 2) for k in (1, 2, 3, 4)]

    def _arrived(self, obs):
        if not self.command:
            return True
        x, y, z, yaw = self.command[-1]
        if np.linalg.norm(obs.position - np.array([x, y, z])) > self.config.arrival_tolerance:
            return False
        return yaw is None or math.degrees(angle_between(obs.yaw, yaw)) <= \
            self.config.yaw_tolerance_deg

    def _send(self, waypoints):
        self.command = waypoints
        self._stalled = 0
        return Decision(path=waypoints)

    def _waypoints(self, plan, obs, cut):
        """The plan's path, its last `cut` metres cut off, with yaws: along each segment, and at
        the end towards the frontier."""
        points = cut_path(plan.path, cut)
        waypoints, yaw = [], obs.yaw
        for i, p in enumerate(points):
            if i > 0:
                yaw = yaw_towards(points[i - 1], p, yaw)
            waypoints.append((p[0], p[1], p[2], yaw))
        target = plan.frontier if plan.frontier is not None else self.goal
        if target is not None and waypoints:
            x, y, z, _ = waypoints[-1]
            waypoints[-1] = (x, y, z, yaw_towards((x, y), target, yaw))
        return waypoints

    def _blacklist_points(self):
        return [c for c, _ in self.blacklist]

    def viewpoints(self, centroid, normal, approach):
        """Where to look at a frontier from, best first: (point, yaw) pairs from which the level
        camera sees the frontier's centroid within max_view_elevation_deg of its axis and through
        the face (at least min_view_incidence_deg off its plane, from the known side), from
        view_distance and then from 0.75 and 1.5 times it. The first looks against the normal
        (a vertical normal: along the horizontal `approach`), its elevation held within the
        limit; the others turn round the centroid by up to 135 degrees. Sideways views matter
        for the sloping faces that a level camera's lower and upper sides leave: seen against
        their normal, the point to look from lies in the unknown below or above them."""
        c = self.config
        normal = np.asarray(normal, dtype=float) / max(np.linalg.norm(normal), 1e-12)
        horizontal = normal[:2].copy()
        if np.linalg.norm(horizontal) < 1e-3:
            horizontal = np.asarray(approach, dtype=float)[:2].copy()
        if np.linalg.norm(horizontal) < 1e-6:
            horizontal = np.array([1.0, 0.0])
        heading = math.atan2(horizontal[1], horizontal[0])
        limit = math.radians(c.max_view_elevation_deg)
        facing = max(-limit, min(limit, math.atan2(normal[2], float(np.linalg.norm(normal[:2])))))
        min_incidence = math.sin(math.radians(c.min_view_incidence_deg))
        candidates = []
        for scale in (1.0, 0.75, 1.5):
            for turn_deg in (0, 45, -45, 90, -90, 135, -135):
                for elevation in (facing, 0.5 * facing, 0.0):
                    azimuth = heading + math.radians(turn_deg)
                    direction = np.array([math.cos(azimuth) * math.cos(elevation),
                                          math.sin(azimuth) * math.cos(elevation),
                                          math.sin(elevation)])  # from the viewpoint
                    if float(np.dot(direction, normal)) < min_incidence:
                        continue
                    point = np.asarray(centroid, dtype=float) - \
                        scale * c.view_distance * direction
                    if all(np.linalg.norm(point - p) >= SAME_VIEWPOINT_M for p, _ in candidates):
                        candidates.append((point, math.atan2(direction[1], direction[0])))
        return candidates

    def _approach(self, obs, frontier, normal, path, keep=None):
        """A plan to look at `frontier`: to the first of its viewpoints (`keep`, the view
        approached so far, first; at most max_viewpoints tried, inside the bounds) that the
        planner reaches, else along `path` (to the frontier itself) with its last view_distance
        (and at least its last edge) cut off; None without either."""
        if normal is not None:
            tried = 0
            views = self.viewpoints(frontier, normal, frontier - obs.position)
            if keep is not None:  # first, and once
                views = [keep] + [v for v in views
                                  if np.linalg.norm(v[0] - keep[0]) >= SAME_VIEWPOINT_M]
            for view, yaw in views:
                if tried >= self.config.max_viewpoints:
                    break
                if not self.config.contains(view) or self._view_failed(frontier, view):
                    continue
                tried += 1
                to_view = self.planner.path_to(obs.position, view)
                self.plans += 1
                if to_view.found:
                    waypoints = self._waypoints(to_view, obs, cut=0.0)
                    x, y, z, _ = waypoints[-1]
                    waypoints[-1] = (x, y, z, yaw)
                    return waypoints, (view, yaw), to_view.length_m
        if path is None:
            return None, None, 0.0
        # Past the start, the path's last segment (the planner's last edge, into the frontier's
        # node) need not keep the robot's clearance: it is cut off whole.
        last = float(np.linalg.norm(path.path[-1] - path.path[-2])) if len(path.path) > 2 else 0.0
        waypoints = self._waypoints(path, obs, cut=max(self.config.view_distance, last))
        return waypoints, None, path.length_m

    def _replan(self, obs):
        c = self.config
        self.plans += 1
        self._planned_at = obs.time_s
        nearest = self._nearest_frontier(obs.position)
        self.last_plan = nearest
        if self.goal is not None:
            current, view, length = self._approach(obs, self.goal, self.goal_normal, None,
                                                   keep=self.view)
            if current is not None:
                same = nearest.found and np.linalg.norm(nearest.frontier - self.goal) <= \
                    c.goal_radius
                clearly_nearer = nearest.found and not same and \
                    (nearest.length_m < c.hysteresis * length or
                     c.in_top_layer(self.goal) and not c.in_top_layer(nearest.frontier))
                if not clearly_nearer:
                    self.view = view
                    self.state = "navigating"
                    return self._send(current)
        if not nearest.found:
            if self.goal is not None:
                self._failed_without_replan(self.goal, "no longer reachable")
            return self.end(COMPLETE, self._complete_reason(nearest))
        self.goal, self.goal_normal = nearest.frontier, nearest.normal
        waypoints, self.view, _ = self._approach(obs, nearest.frontier, nearest.normal, nearest)
        self.state = "navigating"
        return self._send(waypoints)

    def _nearest_frontier(self, position):
        """The planner's nearest frontier under the top layer, else (none left there, and
        top_layer_last) in the whole bounds."""
        c = self.config
        if c.layered():
            plan = self.planner.nearest_frontier(position, c.lower_bounds(),
                                                 self._blacklist_points())
            if plan.found or not c.top_layer_last:
                return plan
            self.plans += 1
        return self.planner.nearest_frontier(position, c.bounds, self._blacklist_points())

    def _complete_reason(self, plan):
        unreachable = plan.frontiers_unreached
        return ("no reachable frontier left in the bounds: %d goal-sized frontier faces left, %d of "
                "them near the %d blacklisted frontiers, %d unreachable with the robot's clearance"
                % (plan.frontiers_in_bounds, plan.frontiers_blacklisted, len(self.blacklist),
                   unreachable))

    def _tries_of(self, centroid):
        for i, (c, n) in enumerate(self.tries):
            if np.linalg.norm(c - centroid) <= self.config.goal_radius:
                return i
        self.tries.append((np.asarray(centroid, dtype=float), 0))
        return len(self.tries) - 1

    def _forget_tries(self, centroid):
        self.tries = [(c, n) for c, n in self.tries
                      if np.linalg.norm(c - centroid) > self.config.goal_radius]

    def _failed_without_replan(self, centroid, why, count=1):
        i = self._tries_of(centroid)
        c, n = self.tries[i]
        n += count - 1
        self.tries[i] = (c, n + 1)
        if n + 1 >= self.config.max_tries:
            self.blacklist.append((c, why))
            del self.tries[i]

    def _view_failed(self, frontier, view):
        return any(np.linalg.norm(frontier - f) <= self.config.goal_radius and
                   np.linalg.norm(view - v) < 0.3 for f, v in self._failed_views)

    def _failed(self, obs, why):
        if self.goal is not None:
            self._failed_without_replan(self.goal, why)
            if self.view is not None:  # the next try looks from elsewhere
                self._failed_views.append((self.goal, self.view[0]))
        self.goal = None
        return self._replan(obs)
