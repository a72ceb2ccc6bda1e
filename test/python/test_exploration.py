"""pytest: the exploration loop's logic without ROS (polyhedral_exploration.exploration), fed a
fake planner and a fake map: the initial turn, blacklisting after failed tries, hysteresis
between goals, and each way a run ends."""
import math

import numpy as np
import pytest

from polyhedral_exploration.exploration import COMPLETE, STUCK, TIME_LIMIT, \
    ExplorationConfig, Explorer, Observation, Plan, cut_path

BOUNDS = (0.0, 0.0, 0.0, 10.0, 10.0, 3.0)


class FakeWorld(object):
    """Frontiers at fixed centroids; a straight path to any of them (no viewpoints: frontiers
    have no normal, so the loop cuts view_distance off the path to the frontier)."""

    def __init__(self, frontiers):
        self.frontiers = [np.asarray(f, dtype=float) for f in frontiers]
        self.requests = []

    def nearest_frontier(self, start, bounds, blacklist):
        self.requests.append(("nearest", np.asarray(start), list(blacklist)))
        candidates = [f for f in self.frontiers
                      if all(np.linalg.norm(f - b) > 0.5 for b in blacklist)]
        if not candidates:
            return Plan(frontiers_in_bounds=len(self.frontiers),
                        frontiers_blacklisted=len(self.frontiers) - len(candidates))
        best = min(candidates, key=lambda f: np.linalg.norm(f - start))
        return Plan("frontier", [start, best], float(np.linalg.norm(best - start)), best)

    def path_to(self, start, goal):
        return Plan("point", [start, goal], float(np.linalg.norm(goal - start)))

    def frontier_near(self, point, radius):
        return any(np.linalg.norm(f - point) <= radius for f in self.frontiers)


def make(world, **overrides):
    return Explorer(ExplorationConfig(BOUNDS, **overrides), world, world.frontier_near)


def turn_and_plan(explorer, start):
    """The first two frames: the turn in place sent, then done; the decision after it."""
    explorer.step(Observation(0.0, start, 0.0, False))
    return explorer.step(Observation(0.2, start, 2 * math.pi, False))


def follow(explorer, start, steps=200, t0=0.0, changed=lambda t: False):
    """Runs the loop with a robot that is at the end of each sent path one frame later.
    Returns the decisions and the robot's last state."""
    position, yaw, t = np.asarray(start, dtype=float), 0.0, t0
    decisions = []
    for _ in range(steps):
        d = explorer.step(Observation(t, position, yaw, changed(t)))
        decisions.append(d)
        if d.status is not None:
            break
        if d.path:
            x, y, z, w = d.path[-1]
            position = np.array([x, y, z])
            yaw = w if w is not None else yaw
        t += 0.2
    return decisions, position, t


def test_starts_with_one_turn_in_place():
    world = FakeWorld([(5.0, 5.0, 1.0)])
    first = make(world).step(Observation(0.0, (1.0, 1.0, 1.0), 0.0, False))
    assert len(first.path) == 4
    for x, y, z, yaw in first.path:
        assert (x, y, z) == (1.0, 1.0, 1.0)
    turned = [w for _, _, _, w in first.path]
    assert turned[-1] == pytest.approx(2.0 * math.pi)
    assert not world.requests, "no plan before the turn"


def test_a_frontier_that_stays_is_blacklisted_after_max_tries_and_the_run_completes():
    world = FakeWorld([(5.0, 5.0, 1.0)])
    explorer = make(world, max_tries=2)
    decisions, _, _ = follow(explorer, (1.0, 1.0, 1.0))
    assert decisions[-1].status == COMPLETE
    assert len(explorer.blacklist) == 1
    assert np.allclose(explorer.blacklist[0][0], (5.0, 5.0, 1.0))
    assert "1 blacklisted" in decisions[-1].reason
    looked = [r for r in world.requests if r[0] == "nearest"]
    assert 2 <= len(looked) <= 4, "tried twice, then blacklisted, not retried forever"


def test_an_observed_frontier_counts_as_reached_and_the_next_is_taken():
    world = FakeWorld([(3.0, 1.0, 1.0), (8.0, 1.0, 1.0)])
    explorer = make(world)
    position, yaw = np.array([1.0, 1.0, 1.0]), 0.0
    explorer.step(Observation(0.0, position, yaw, False))  # the turn
    d = explorer.step(Observation(0.2, position, 2 * math.pi, False))
    assert np.allclose(explorer.goal, (3.0, 1.0, 1.0))
    world.frontiers.pop(0)  # observed on the way
    d = explorer.step(Observation(0.4, d.path[0][:3], 0.0, True))
    assert explorer.goals_reached == 1
    assert np.allclose(explorer.goal, (8.0, 1.0, 1.0))
    assert d.path


class FakeWorldWithNormals(FakeWorld):
    """Frontier faces facing +x: the loop approaches their viewpoints."""

    def nearest_frontier(self, start, bounds, blacklist):
        plan = FakeWorld.nearest_frontier(self, start, bounds, blacklist)
        plan.normal = np.array([1.0, 0.0, 0.0]) if plan.found else None
        return plan


def test_hysteresis_keeps_the_goal_unless_another_is_clearly_nearer():
    world = FakeWorldWithNormals([(6.0, 1.0, 1.0)])
    explorer = make(world, hysteresis=0.7, replan_period_s=0.0)
    start = np.array([1.0, 1.0, 1.0])
    explorer.step(Observation(0.0, start, 0.0, False))
    explorer.step(Observation(0.2, start, 2 * math.pi, False))
    assert np.allclose(explorer.goal, (6.0, 1.0, 1.0))
    # 4.5 m against 5 m: not clearly nearer; the goal stays.
    world.frontiers.append(np.array([1.0, 5.5, 1.0]))
    explorer.step(Observation(0.4, start, 0.0, True))
    assert np.allclose(explorer.goal, (6.0, 1.0, 1.0))
    # 2 m against 5 m: clearly nearer; the loop switches.
    world.frontiers.append(np.array([1.0, 3.0, 1.0]))
    explorer.step(Observation(0.6, start, 0.0, True))
    assert np.allclose(explorer.goal, (1.0, 3.0, 1.0))


def test_blocked_on_the_way_blacklists_at_once():
    world = FakeWorld([(6.0, 1.0, 1.0)])
    explorer = make(world, stall_frames=3, max_tries=2)
    start = np.array([1.0, 1.0, 1.0])
    explorer.step(Observation(0.0, start, 0.0, False))
    explorer.step(Observation(0.2, start, 2 * math.pi, False))
    d = None
    for i in range(4):  # the robot does not move
        d = explorer.step(Observation(0.4 + 0.2 * i, start, 0.0, False))
        if d.status:
            break
    assert d.status == COMPLETE
    assert explorer.blacklist and explorer.blacklist[0][1] == "blocked on the way"


def test_time_limit_and_stuck_end_the_run_with_a_reason():
    world = FakeWorld([(6.0, 1.0, 1.0)])
    explorer = make(world, time_limit_s=10.0)
    d = explorer.step(Observation(10.0, (1.0, 1.0, 1.0), 0.0, False))
    assert d.status == TIME_LIMIT and "10" in d.reason
    assert explorer.step(Observation(10.2, (1.0, 1.0, 1.0), 0.0, False)).status == TIME_LIMIT

    explorer = make(world, stuck_time_s=5.0)
    d = None
    for i in range(40):  # the robot never finishes its turn, the map never grows
        d = explorer.step(Observation(0.2 * i, (1.0, 1.0, 1.0), min(i, 1), False, free_volume_m3=1.0,
                                      obstacle_area_m2=2.0))
        if d.status:
            break
    assert d.status == STUCK and 4.9 <= 0.2 * i <= 5.3


def test_no_frontier_at_all_completes_after_the_turn():
    world = FakeWorld([])
    decisions, _, _ = follow(make(world), (1.0, 1.0, 1.0))
    assert decisions[-1].status == COMPLETE
    assert "0 goal-sized frontier faces left" in decisions[-1].reason


@pytest.mark.parametrize("overrides", [dict(bounds=(0, 0, 0, 1, 1)), dict(hysteresis=2.0),
                                       dict(time_limit_s=float("nan")), dict(max_tries=0),
                                       dict(top_layer=-1.0), dict(top_layer_last="false"),
                                       dict(no_such_setting=1.0)])
def test_bad_settings_are_refused_with_their_name(overrides):
    bounds = overrides.pop("bounds", BOUNDS)
    with pytest.raises(ValueError) as error:
        ExplorationConfig(bounds, **overrides)
    name = next(iter(overrides), "bounds")
    assert name.split("_")[0] in str(error.value)


class FakeWorldInBounds(FakeWorld):
    """Frontiers are goals only inside the bounds the loop asks with (as the mapper's)."""

    def nearest_frontier(self, start, bounds, blacklist):
        self.asked_bounds = tuple(bounds)
        inside = [f for f in self.frontiers
                  if np.all(f >= bounds[:3]) and np.all(f <= bounds[3:])]
        return FakeWorld(inside).nearest_frontier(start, bounds, blacklist)


def test_frontiers_in_the_top_layer_are_goals_only_when_none_is_left_under_it():
    # The nearer frontier (5, 5, 2.8) is in the 0.3 m layer under the top: the farther one first.
    world = FakeWorldInBounds([(5.0, 5.0, 2.8), (8.0, 8.0, 1.0)])
    decision = turn_and_plan(make(world, top_layer=0.3), (4.0, 4.0, 1.0))
    assert world.asked_bounds == BOUNDS[:5] + (BOUNDS[5] - 0.3,)
    assert decision.path and np.linalg.norm(np.array(decision.path[-1][:3]) - (8, 8, 1)) < 1.5
    # Alone, the frontier in the layer is a goal: asked for in the whole bounds.
    world = FakeWorldInBounds([(5.0, 5.0, 2.8)])
    decision = turn_and_plan(make(world, top_layer=0.3), (1.0, 1.0, 1.0))
    assert world.asked_bounds == BOUNDS
    assert decision.path and np.linalg.norm(np.array(decision.path[-1][:3]) - (5, 5, 2.8)) < 1.5
    # Without a layer (0, or one as deep as the bounds) the nearest frontier is the goal.
    world = FakeWorldInBounds([(5.0, 5.0, 2.8), (8.0, 8.0, 1.0)])
    decision = turn_and_plan(make(world, top_layer=0.0), (4.0, 4.0, 1.0))
    assert world.asked_bounds == BOUNDS
    assert np.linalg.norm(np.array(decision.path[-1][:3]) - (5, 5, 2.8)) < 1.5
    decision = turn_and_plan(make(world, top_layer=3.0), (4.0, 4.0, 1.0))
    assert world.asked_bounds == BOUNDS
    assert np.linalg.norm(np.array(decision.path[-1][:3]) - (5, 5, 2.8)) < 1.5
    # With top_layer_last false, the layer's frontiers are never goals.
    world = FakeWorldInBounds([(5.0, 5.0, 2.8)])
    decisions, _, _ = follow(make(world, top_layer=0.3, top_layer_last=False), (1.0, 1.0, 1.0))
    assert decisions[-1].status == COMPLETE
    assert world.asked_bounds == BOUNDS[:5] + (BOUNDS[5] - 0.3,)


def test_a_goal_in_the_top_layer_gives_way_to_a_frontier_under_it_however_far():
    world = FakeWorldInBounds([(5.0, 5.0, 2.8)])
    explorer = make(world, top_layer=0.3)
    decision = turn_and_plan(explorer, (1.0, 1.0, 1.0))
    assert np.linalg.norm(np.array(decision.path[-1][:3]) - (5, 5, 2.8)) < 1.5
    world.frontiers.append(np.array([9.0, 9.0, 1.0]))  # farther, seen in the next keyframe
    decision = explorer.step(Observation(1.4, (1.5, 1.5, 1.1), 0.0, True))
    assert decision.path and np.linalg.norm(np.array(decision.path[-1][:3]) - (9, 9, 1)) < 1.5


def test_cut_path_keeps_the_start_and_cuts_the_end():
    points = [np.array([0.0, 0, 0]), np.array([2.0, 0, 0]), np.array([2.0, 2, 0])]
    cut = cut_path(points, 1.0)
    assert np.allclose(cut[-1], (2.0, 1.0, 0.0)) and len(cut) == 3
    assert np.allclose(cut_path(points, 10.0), [points[0]])


def test_every_viewpoint_sees_the_frontier_through_its_face_within_the_cameras_view():
    explorer = make(FakeWorld([]))
    c = explorer.config
    cases = [((7.0, 5.0, 1.5), (1.0, 0.0, 0.0)),     # a wall ahead: from straight behind
             ((6.0, 5.0, 0.4), (0.3, 0.0, -0.95)),   # the floor beneath a scan's lower side
             ((6.0, 6.0, 2.4), (0.0, 0.0, 1.0))]     # straight up: from the approach's side
    for centroid, normal in cases:
        normal = np.array(normal) / np.linalg.norm(normal)
        views = explorer.viewpoints(np.array(centroid), normal, np.array([1.0, 0.0, 0.0]))
        assert views
        for point, yaw in views:
            offset = np.array(centroid) - point
            distance = np.linalg.norm(offset)
            assert min(abs(distance - k * c.view_distance) for k in (1.0, 0.75, 1.5)) < 1e-9
            elevation = math.degrees(math.atan2(offset[2], math.hypot(offset[0], offset[1])))
            assert abs(elevation) <= c.max_view_elevation_deg + 1e-9
            assert yaw == pytest.approx(math.atan2(offset[1], offset[0]))
            incidence = math.degrees(math.asin(np.dot(offset, normal) / distance))
            assert incidence >= c.min_view_incidence_deg - 1e-9, "through the face"
    first, yaw = explorer.viewpoints(np.array(cases[0][0]), np.array(cases[0][1]),
                                     np.array([0.0, 1.0, 0.0]))[0]
    assert np.allclose(first, (7.0 - c.view_distance, 5.0, 1.5)) and yaw == pytest.approx(0.0)


def test_a_face_on_a_level_cameras_lower_side_is_looked_at_from_the_space_it_saw():
    # A camera at (0, 0, 1) looking along +x saw the space above its lower side, the plane
    # falling at its half vertical field of view (24.6 degrees); the face's centroid lies on it.
    explorer = make(FakeWorld([]))
    slope = math.tan(math.radians(24.6))
    centroid = np.array([1.6, 0.0, 1.0 - 1.6 * slope])
    normal = np.array([slope, 0.0, -1.0]) / math.hypot(slope, 1.0)  # into the unknown below

    def seen(p):
        return p[0] > 0.5 and p[2] > 1.0 - p[0] * slope + 0.05 and \
            abs(p[1]) < p[0] * math.tan(math.radians(31.3))

    views = explorer.viewpoints(centroid, normal, np.array([1.0, 0.0, 0.0]))
    head_on = views[0][0]
    assert not seen(head_on), "against the normal, the viewpoint lies in the unknown"
    assert any(seen(p) for p, _ in views[:explorer.config.max_viewpoints])


def test_a_look_that_failed_is_not_repeated_from_the_same_viewpoint():
    world = FakeWorldWithNormals([(6.0, 1.0, 1.0)])
    explorer = make(world, max_tries=3)
    d = turn_and_plan(explorer, np.array([1.0, 1.0, 1.0]))
    first = np.array(d.path[-1][:3])
    d = explorer.step(Observation(0.4, first, d.path[-1][3], False))   # arrived: looks
    d = explorer.step(Observation(0.6, first, d.path[-1][3], False))   # still a frontier
    assert np.allclose(explorer.goal, (6.0, 1.0, 1.0)) and d.path
    assert np.linalg.norm(np.array(d.path[-1][:3]) - first) >= 0.3


class FakeWorldWithALongLastEdge(FakeWorld):
    """Paths to a frontier through a cell 2 m short of it (the planner's last edge, which need
    not keep the robot's clearance)."""

    def nearest_frontier(self, start, bounds, blacklist):
        plan = FakeWorld.nearest_frontier(self, start, bounds, blacklist)
        if plan.found:
            frontier = plan.path[-1]
            cell = frontier - 2.0 * (frontier - start) / np.linalg.norm(frontier - start)
            plan.path = [plan.path[0], cell, frontier]
        return plan


def test_the_approach_along_a_path_stops_before_its_last_edge():
    world = FakeWorldWithALongLastEdge([(8.0, 1.0, 1.0)])
    explorer = make(world, view_distance=1.2)
    d = turn_and_plan(explorer, np.array([1.0, 1.0, 1.0]))
    assert d.path and explorer.view is None
    assert np.allclose(d.path[-1][:3], (6.0, 1.0, 1.0)), "2 m (the last edge), not 1.2 m, short"
