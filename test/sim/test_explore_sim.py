"""pytest: explore_sim.launch as a user starts it (its own ROS master on a free port): a small
procedural room explored to `complete`, its collisions reported, most of its walls observed, the
completion ratio measured live beside it (evaluate:=true) ending at the saved map's, the OctoMap
baseline (mapper:=octomap) exploring the same room through the same loop, and the launch's bad
inputs (a missing scene, a start in an obstacle, bounds without the start) ended in
one clear line each."""
import json
import re
import subprocess
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from polyhedral_exploration.evaluation import (evaluate, read_ground_truth, read_map_obstacles,
                                               read_octomap_obstacles)
from polyhedral_exploration.explore_launch import observable_surface, run_explore_sim, words
from polyhedral_exploration.scene_generator import make_scene, write_scene


def roslaunch(tmp_path, timeout_s, **args):
    """The launch's output (stdout and stderr) as text."""
    log = tmp_path / ("launch_%d.log" % len(list(tmp_path.glob("launch_*.log"))))
    run_explore_sim(str(log), timeout_s, **args)
    return log.read_text()


@pytest.fixture(scope="module")
def room(tmp_path_factory):
    folder = tmp_path_factory.mktemp("room")
    scene, start, bounds = make_scene("rooms", [1, 1], 3)
    path = str(folder / "room.ply")
    write_scene(scene, start, bounds, path, 3, "rooms")
    return path, start, bounds


def test_a_small_room_is_explored_to_complete(room, tmp_path):
    scene, start, bounds = room
    out = tmp_path / "run"
    text = roslaunch(tmp_path, 900, scene=scene, start=words(start), bounds=words(bounds),
                    output=str(out), time_limit=300, evaluate="true")
    assert (out / "exploration.json").exists(), text[-3000:]
    result = json.loads((out / "exploration.json").read_text())
    assert result["status"] == "complete", result["reason"]
    # Every refused step is counted and reported (the simulator's warnings, the run's figure),
    # and the robot's paths keep it off the scene.
    refused = [int(n) for n in re.findall(r"step into the scene was refused at .*?; (\d+) so far",
                                          text)]
    assert result["collisions"] == (refused[-1] if refused else 0)
    assert result["collisions"] == 0, "no step into the scene"
    assert result["frames"] > 0 and result["keyframes"] > 0
    for name in ("map.ply", "trajectory.txt", "progress.jsonl", "progress.png"):
        assert (out / name).stat().st_size > 0, name
    trajectory = np.loadtxt(str(out / "trajectory.txt"))
    assert trajectory.shape[1] == 8 and len(trajectory) == result["frames"]

    # evaluate_live made the ground truth (observable from the reachable free space) and
    # measured the maps as they came: its last row is the map the run saved.
    observable, samples = read_ground_truth(str(out / "ground_truth.ply"))
    rows = [json.loads(line) for line in (out / "evaluation.jsonl").read_text().splitlines()]
    times = [r["sim_time_s"] for r in rows]
    assert len(rows) >= 3 and times == sorted(times) and times[-1] <= result["sim_time_s"] + 1
    assert [r["path_length_m"] for r in rows] == sorted(r["path_length_m"] for r in rows)
    assert rows[-1]["path_length_m"] <= result["path_length_m"] + 1e-6
    live = json.loads((out / "evaluation.json").read_text())
    assert live["last"] == rows[-1]
    assert (out / "evaluation.png").stat().st_size > 0
    walls = (observable[:, 2] > 0.1) & (observable[:, 2] < bounds[5] - 0.1)
    walls &= np.min(np.abs(np.stack([observable[:, 0] - bounds[0], observable[:, 0] - bounds[3],
                                     observable[:, 1] - bounds[1], observable[:, 1] - bounds[4]],
                                    axis=1)), axis=1) < 0.15
    triangles = read_map_obstacles(str(out / "map.ply"))
    assert evaluate(triangles, observable[walls], samples)["completion_ratio"] > 0.85, \
        "most of the room's walls observed"
    final = evaluate(triangles, observable, samples)["completion_ratio"]
    assert final > 0.8
    assert rows[-1]["completion_ratio"] == pytest.approx(final, abs=0.002)

    # The run replays offline: its first frames rendered again along trajectory.txt, mapped by
    # build_map.
    first = tmp_path / "first.txt"
    first.write_text("".join((out / "trajectory.txt").read_text().splitlines(True)[:22]))
    frames = tmp_path / "frames"
    subprocess.run(["rosrun", "polyhedral_exploration", "render_frames", "--scene", scene,
                    "--trajectory", str(first), "--output", str(frames)], check=True)
    assert len(list((frames / "depth").glob("*.png"))) == 20
    subprocess.run(["rosrun", "polyhedral_exploration", "build_map", str(frames), "--output",
                    str(tmp_path / "replay.ply"), "--stats", str(tmp_path / "replay.jsonl")],
                   check=True, stdout=subprocess.DEVNULL)
    assert len(read_map_obstacles(str(tmp_path / "replay.ply"))) > 0


def test_a_run_repeats_exactly_beside_another(room, tmp_path):
    """Lockstep on simulated time: two runs at once, on a loaded machine, take the same path, one
    of them evaluated live from a given ground truth into an output folder it makes."""
    scene, start, bounds = room
    truth = str(tmp_path / "truth.ply")
    observable_surface(scene, bounds, start, truth, density=1000)
    runs = [tmp_path / ("run%d" % i) for i in range(2)]
    extra = [{}, {"evaluate": "true", "ground_truth": truth}]
    with ThreadPoolExecutor(2) as pool:
        list(pool.map(lambda i: run_explore_sim(str(runs[i]) + ".log", 300, scene=scene,
                                                start=words(start), bounds=words(bounds),
                                                output=str(runs[i]), time_limit=8, **extra[i]),
                      range(2)))
    assert len((runs[1] / "evaluation.jsonl").read_text().splitlines()) >= 1
    first, second = [(out / "trajectory.txt").read_text() for out in runs]
    assert len(first.splitlines()) > 30 and first == second
    # The measures agree to rounding (the last digit of a volume may differ).
    progress = [[json.loads(line) for line in (out / "progress.jsonl").read_text().splitlines()]
                for out in runs]
    assert len(progress[0]) == len(progress[1]) > 5
    for a, b in zip(*progress):
        assert a == pytest.approx(b, rel=1e-9, abs=1e-12)


def test_the_octomap_baseline_explores_the_room_through_the_same_loop(room, tmp_path):
    """mapper:=octomap: the same simulator, loop and services; the map saved as a .bt, the live
    evaluation on its occupied voxels' centres. 10 cm voxels and a time limit keep it short."""
    scene, start, bounds = room
    out = tmp_path / "run"
    text = roslaunch(tmp_path, 600, scene=scene, start=words(start), bounds=words(bounds),
                     output=str(out), time_limit=60, evaluate="true", mapper="octomap",
                     resolution=0.1)
    assert (out / "exploration.json").exists(), text[-3000:]
    result = json.loads((out / "exploration.json").read_text())
    assert result["status"] in ("complete", "time_limit"), result["reason"]
    assert result["collisions"] == 0
    # Keyframes are new views, at most one a second (map_period).
    assert result["frames"] > 100 and 5 < result["keyframes"] <= result["frames"] // 5 + 1
    assert result["path_length_m"] > 2.0 and result["map_bytes"] > 0
    observable, samples = read_ground_truth(str(out / "ground_truth.ply"))
    centres = read_octomap_obstacles(str(out / "map.bt"))
    # 10 cm voxels' centres lie up to 8.7 cm from the surface they hold: about half of it is
    # within 5 cm of one (0.52 in a run of 60 s).
    final = evaluate(None, observable, samples, map_points=centres)["completion_ratio"]
    assert final > 0.4
    rows = [json.loads(line) for line in (out / "evaluation.jsonl").read_text().splitlines()]
    assert len(rows) >= 3 and rows[-1]["surface_points"] > rows[0]["surface_points"]
    assert rows[0]["completion_ratio"] < rows[-1]["completion_ratio"]
    # The last map measured is the last keyframe's, at most a second before the saved tree.
    assert rows[-1]["completion_ratio"] == pytest.approx(final, abs=0.02)


def one_fatal_line(text, pattern):
    fatal = [line for line in text.splitlines() if "[FATAL]" in line]
    assert len(fatal) == 1 and re.search(pattern, fatal[0]), text[-3000:]


def test_bad_launch_arguments_end_the_launch_in_one_line(room, tmp_path):
    scene, start, bounds = room
    missing = roslaunch(tmp_path, 120, scene=str(tmp_path / "none.ply"), start=words(start),
                        bounds=words(bounds))
    one_fatal_line(missing, r"simulator: .*none\.ply")
    in_wall = roslaunch(tmp_path, 120, scene=scene, start="0.02 1 1 0", bounds=words(bounds))
    one_fatal_line(in_wall, r"simulator: the robot's start .* from the scene")
    outside = list(bounds)
    outside[0] = start[0] + 0.5
    no_start = roslaunch(tmp_path, 120, scene=scene, start=words(start), bounds=words(outside))
    one_fatal_line(no_start, r"explore: the robot's start .* outside the bounds")
    no_truth = roslaunch(tmp_path, 120, scene=scene, start=words(start), bounds=words(bounds),
                         evaluate="true", ground_truth=str(tmp_path / "none_truth.ply"))
    one_fatal_line(no_truth, r"evaluate_live: .*none_truth\.ply")
