"""pytest: the live evaluation's parts (ROS-free): the backlog keeps one map a period, thins
itself and keeps the newest apart; the timeline's rows (ratio, path length at the map's time,
the first time at 50% and 90%) on a unit box's faces as the ground truth; a map message read
into faces, and a cloud (the OctoMap baseline's) into points, measured as evaluate_map --octomap
measures them; and the plot."""
import math
from types import SimpleNamespace

import numpy as np
import pytest

from polyhedral_exploration.evaluation import completion_ratio, evaluate, sample_triangles
from polyhedral_exploration.live_evaluation import MapBacklog, Timeline, plot_timeline
from polyhedral_exploration.map_message import cloud_points, map_faces

from test_evaluation import box_triangles


def test_the_backlog_keeps_one_map_a_period_and_the_newest_apart():
    backlog = MapBacklog(period_s=10.0, max_backlog=4)
    for t in np.arange(0.0, 35.0, 0.2):
        backlog.offer(float(t), "map at %.1f" % t)
    backlog.offer(3.0, "late")  # older than the newest: ignored
    assert len(backlog) == 4
    assert [backlog.pop()[0] for _ in range(4)] == pytest.approx([0.0, 10.0, 20.0, 30.0])
    assert backlog.pop() is None
    assert backlog.latest == (pytest.approx(34.8), "map at 34.8")


def test_a_long_backlog_thins_to_every_other_map_over_the_whole_run():
    backlog = MapBacklog(period_s=1.0, max_backlog=4)
    for t in range(9):
        backlog.offer(float(t), t)
    assert [backlog.pop()[1] for _ in range(len(backlog))] == [0, 4, 8]
    # Emptied, it keeps one map a period again.
    backlog.offer(9.0, 9)
    backlog.offer(10.0, 10)
    assert [backlog.pop()[1] for _ in range(len(backlog))] == [9, 10]


def test_bad_settings_are_refused():
    with pytest.raises(ValueError, match="period_s"):
        MapBacklog(period_s=-1.0)
    with pytest.raises(ValueError, match="period_s"):
        MapBacklog(period_s=math.nan)
    with pytest.raises(ValueError, match="observable"):
        Timeline(np.zeros((0, 3)))
    with pytest.raises(ValueError, match="threshold"):
        Timeline(np.zeros((1, 3)), threshold=0.0)


def test_the_timeline_measures_the_ratio_and_the_path_at_each_map():
    observable = sample_triangles(box_triangles(), 10000.0, seed=7)
    timeline = Timeline(observable)
    for t, length in ((0.0, 0.0), (5.0, 1.0), (10.0, 2.5), (20.0, 4.0)):
        timeline.robot_status(t, length)
    faces = box_triangles()  # two triangles a face
    first = timeline.measure(1.0, np.zeros((0, 3, 3)))
    half = timeline.measure(12.0, faces[:6])
    full = timeline.measure(25.0, faces)
    assert first["completion_ratio"] == 0.0 and first["path_length_m"] == 0.0
    assert half["path_length_m"] == 2.5 and full["path_length_m"] == 4.0
    # Three faces of six, and the 5 cm bands of the other three along their shared edges.
    assert 0.5 < half["completion_ratio"] < 0.6
    assert full["completion_ratio"] > 0.999 and full["obstacle_area_m2"] == pytest.approx(6.0)
    summary = timeline.summary()
    assert summary["reached"]["0.5"] == {"sim_time_s": 12.0, "path_length_m": 2.5}
    assert summary["reached"]["0.9"] == {"sim_time_s": 25.0, "path_length_m": 4.0}
    assert summary["last"] == full and summary["measurements"] == 3


@pytest.mark.parametrize("shift", [0.0, 0.03, 0.049, 0.07])
def test_the_bounded_ratio_is_evaluates_ratio(shift):
    observable = sample_triangles(box_triangles(), 10000.0, seed=7)
    faces = box_triangles()[2:] + np.array([0.0, 0.0, shift])
    assert completion_ratio(faces, observable) == pytest.approx(
        evaluate(faces, observable, observable)["completion_ratio"], abs=1e-6)


def message(vertices, triangles, types):
    points = [SimpleNamespace(x=v[0], y=v[1], z=v[2]) for v in vertices]
    return SimpleNamespace(vertices=points, triangles=list(np.ravel(triangles)),
                           face_types=bytes(types))


def test_a_map_message_reads_into_faces_and_a_bad_one_is_refused():
    vertices = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
    faces, types = map_faces(message(vertices, [[0, 1, 2], [0, 1, 3]], [0, 1]))
    assert faces.shape == (2, 3, 3) and list(types) == [0, 1]
    assert faces[1, 2].tolist() == [0, 0, 1]
    with pytest.raises(ValueError, match="2 faces, 1 types"):
        map_faces(message(vertices, [[0, 1, 2], [0, 1, 3]], [0]))
    with pytest.raises(ValueError, match="4 vertices"):
        map_faces(message(vertices, [[0, 1, 7]], [0]))
    faces, types = map_faces(message([], [], []))
    assert faces.shape == (0, 3, 3) and len(types) == 0


def cloud(points, point_step=12, padding=b""):
    data = b"".join(np.asarray(p, dtype="<f4").tobytes() + padding for p in points)
    fields = [SimpleNamespace(name=n, offset=4 * i, datatype=7, count=1)
              for i, n in enumerate("xyz")]
    return SimpleNamespace(fields=fields, is_bigendian=False, point_step=point_step,
                           width=len(points), height=1, data=data)


def test_a_cloud_reads_into_points_and_a_bad_one_is_refused():
    points = [(0.5, -1.0, 2.25), (3.0, 4.0, 5.0)]
    assert cloud_points(cloud(points)).tolist() == [list(p) for p in points]
    # A wider point (an intensity after x y z) reads the same.
    assert cloud_points(cloud(points, 16, b"\0" * 4)).tolist() == [list(p) for p in points]
    assert cloud_points(cloud([])).shape == (0, 3)
    short = cloud(points)
    short.data = short.data[:-1]
    with pytest.raises(ValueError, match="2 points in 23 bytes"):
        cloud_points(short)
    no_z = cloud(points)
    no_z.fields = no_z.fields[:2]
    with pytest.raises(ValueError, match="float32 x, y, z"):
        cloud_points(no_z)


def test_surface_points_are_measured_as_evaluate_measures_them():
    observable = sample_triangles(box_triangles(), 10000.0, seed=7)
    points = sample_triangles(box_triangles()[:6], 2000.0, seed=3) + np.array([0.0, 0.0, 0.02])
    row = Timeline(observable).measure(1.0, points)
    assert row["surface_points"] == len(points) and row["obstacle_area_m2"] == 0.0
    assert row["completion_ratio"] == pytest.approx(evaluate(
        None, observable, observable, map_points=points)["completion_ratio"], abs=1e-6)
    assert 0.4 < row["completion_ratio"] < 0.7


def test_the_plot_is_written(tmp_path):
    rows = [{"sim_time_s": t, "path_length_m": t / 2, "completion_ratio": t / 40}
            for t in (0.0, 10.0, 20.0)]
    plot_timeline(rows, str(tmp_path / "evaluation.png"), "a title")
    assert (tmp_path / "evaluation.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
