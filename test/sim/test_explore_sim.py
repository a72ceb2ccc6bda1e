"""pytest: explore_sim.launch as a user starts it (its own ROS master on a free port): a small
procedural room explored to `complete`, its collisions reported, most of its walls observed, and the
launch's bad inputs (a missing scene, a start in an obstacle, bounds without the start) ended in
one clear line each."""
import json
import re
import subprocess

import numpy as np
import pytest

from polyhedral_exploration.evaluation import evaluate, read_ground_truth, read_map_obstacles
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
                    output=str(out), time_limit=300)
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

    truth = str(tmp_path / "truth.ply")
    observable_surface(scene, bounds, start, truth, density=1000)
    observable, samples = read_ground_truth(truth)
    walls = (observable[:, 2] > 0.1) & (observable[:, 2] < bounds[5] - 0.1)
    walls &= np.min(np.abs(np.stack([observable[:, 0] - bounds[0], observable[:, 0] - bounds[3],
                                     observable[:, 1] - bounds[1], observable[:, 1] - bounds[4]],
                                    axis=1)), axis=1) < 0.15
    triangles = read_map_obstacles(str(out / "map.ply"))
    assert evaluate(triangles, observable[walls], samples)["completion_ratio"] > 0.85, \
        "most of the room's walls observed"
    assert evaluate(triangles, observable, samples)["completion_ratio"] > 0.8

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
