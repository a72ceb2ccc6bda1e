"""pytest: the Python readers of TUM folders and bags, and tum_to_bag's outputs, under mutated
input: a clean result or one ValueError / PlaybackError line naming the file; never a traceback
from inside, never a partial bag."""
import os
import random
import shutil
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image as PilImage

from polyhedral_exploration.lockstep_player import PlaybackError, check_bag
from polyhedral_exploration.tum_bag import read_depth_png, write_tum_bag
from polyhedral_exploration.tum_folder import read_tum_folder

HOSTILE = ["0", "-1", "nan", "inf", "-inf", "1e400", "1e300", "abc", "", "../x.png",
           "/etc/passwd", "depth/../../x.png", "4294967296", "1.5"]


def tum_folder(root, frames=4):
    """A small TUM folder: `frames` depth PNGs (16-bit, 64 x 48) with poses."""
    os.makedirs(os.path.join(root, "depth"), exist_ok=True)
    depth_lines, truth_lines = ["# depth maps"], ["# ground truth"]
    for i in range(frames):
        stamp = 1305031102.1 + 0.1 * i
        counts = np.full((48, 64), 5000 + 100 * i, dtype=np.uint16)
        counts[::7, ::5] = 0
        PilImage.fromarray(counts).save(os.path.join(root, "depth", "%d.png" % i))
        depth_lines.append("%.6f depth/%d.png" % (stamp, i))
        truth_lines.append("%.6f %.2f 0.5 1.2 0 0 0.3826834 0.9238795" % (stamp - 0.005, 0.1 * i))
    for name, lines in (("depth.txt", depth_lines), ("groundtruth.txt", truth_lines)):
        with open(os.path.join(root, name), "w") as stream:
            stream.write("\n".join(lines) + "\n")
    return root


def mutate_text(text, rng):
    words = text.split(" ")
    for _ in range(rng.randrange(1, 4)):
        choice = rng.randrange(4)
        at = rng.randrange(len(words))
        if choice == 0:
            words[at] = rng.choice(HOSTILE)
        elif choice == 1:
            del words[at]
        elif choice == 2:
            words.insert(at, rng.choice(HOSTILE))
        else:
            words[at] = words[at][:rng.randrange(len(words[at]) + 1)]
    return " ".join(words)


def test_mutated_folders_are_read_or_refused_with_one_line(tmp_path):
    root = tum_folder(str(tmp_path / "tum"))
    seeds = {name: open(os.path.join(root, name)).read()
             for name in ("depth.txt", "groundtruth.txt")}
    rng = random.Random(26)
    outcomes = {"read": 0, "refused": 0}
    for i in range(300):
        name = "depth.txt" if i % 2 else "groundtruth.txt"
        for other, text in seeds.items():
            with open(os.path.join(root, other), "w") as stream:
                stream.write(mutate_text(text, rng) if other == name else text)
        try:
            frames, _ = read_tum_folder(root)
        except ValueError as error:
            outcomes["refused"] += 1
            assert "\n" not in str(error)
            assert root in str(error), str(error)
            continue
        outcomes["read"] += 1
        for frame in frames:
            relative = os.path.relpath(frame.depth_path, root)
            assert not relative.startswith("..") and not os.path.isabs(relative), frame.depth_path
            assert np.all(np.isfinite(frame.pose)) and frame.stamp > 0
    assert outcomes["refused"] > 50 and outcomes["read"] > 50, outcomes


def test_mutated_depth_pngs_are_read_or_refused_with_one_line(tmp_path):
    root = tum_folder(str(tmp_path / "tum"), frames=1)
    seed = open(os.path.join(root, "depth", "0.png"), "rb").read()
    rng = random.Random(27)
    path = str(tmp_path / "mutated.png")
    refused = 0
    for _ in range(200):
        data = bytearray(seed)
        for _ in range(rng.randrange(1, 4)):
            at = rng.randrange(len(data))
            if rng.random() < 0.3:
                data = data[:at]
                break
            data[at] ^= 1 << rng.randrange(8)
        with open(path, "wb") as stream:
            stream.write(data)
        try:
            depth = read_depth_png(path)
            assert depth.ndim == 2 and depth.dtype == np.float32
        except ValueError as error:
            refused += 1
            assert "\n" not in str(error) and path in str(error), str(error)
    assert refused > 20


def run_tool(*args):
    return subprocess.run([sys.executable] + list(args), stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, timeout=120)


def script(name):
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.join(here, "..", "..", "scripts", name)


def test_tum_to_bag_is_all_or_nothing(tmp_path):
    root = tum_folder(str(tmp_path / "tum"))
    bag = str(tmp_path / "out.bag")
    with open(bag, "w") as stream:
        stream.write("the old bag")
    # The third frame's PNG is cut short: the bag fails half-way.
    png = os.path.join(root, "depth", "2.png")
    data = open(png, "rb").read()
    with open(png, "wb") as stream:
        stream.write(data[:len(data) // 2])
    run = run_tool(script("tum_to_bag"), root, bag)
    assert run.returncode == 1, run.stderr
    last = run.stderr.decode().strip().splitlines()[-1]  # above it: the progress bar
    assert last.startswith("tum_to_bag: ") and "2.png" in last, run.stderr
    assert "Traceback" not in run.stderr.decode()
    assert open(bag).read() == "the old bag"
    assert sorted(os.listdir(str(tmp_path))) == ["out.bag", "tum"]  # no temporary file left
    with open(png, "wb") as stream:
        stream.write(data)
    run = run_tool(script("tum_to_bag"), root, bag)
    assert run.returncode == 0, run.stderr
    assert check_bag(bag) == 4
    assert run_tool(script("tum_to_bag"), root, bag, "--max-frames", "-1").returncode == 2
    shutil.rmtree(os.path.join(root, "depth"))
    os.makedirs(os.path.join(root, "depth"))
    assert run_tool(script("tum_to_bag"), root, str(tmp_path / "other.bag")).returncode == 1
    assert not os.path.exists(str(tmp_path / "other.bag"))


def test_damaged_bags_are_refused_with_one_line(tmp_path):
    root = tum_folder(str(tmp_path / "tum"), frames=2)
    bag = str(tmp_path / "seed.bag")
    write_tum_bag(root, bag)
    data = open(bag, "rb").read()
    rng = random.Random(28)
    path = str(tmp_path / "mutated.bag")
    outcomes = {"read": 0, "refused": 0}
    for i in range(120):
        mutated = bytearray(data)
        if i % 4 == 0:
            mutated = mutated[:rng.randrange(len(mutated))]
        else:
            for _ in range(rng.randrange(1, 6)):
                mutated[rng.randrange(len(mutated))] ^= 1 << rng.randrange(8)
        with open(path, "wb") as stream:
            stream.write(mutated)
        try:
            check_bag(path)
            outcomes["read"] += 1
        except PlaybackError as error:
            outcomes["refused"] += 1
            assert "\n" not in str(error) and path in str(error), str(error)
    assert outcomes["refused"] > 20, outcomes
    # play_tum refuses before it needs a ROS master; usage mistakes exit 2.
    with open(path, "wb") as stream:
        stream.write(data[:len(data) // 3])
    run = run_tool(script("play_tum"), path)
    assert run.returncode == 1 and run.stderr.decode().startswith("play_tum: "), run.stderr
    for bad in (["--rate", "nan"], ["--rate", "-1"], ["--timeout", "0"], ["--max-frames", "x"]):
        assert run_tool(script("play_tum"), bag, *bad).returncode == 2, bad


if __name__ == "__main__":
    sys.exit(pytest.main([__file__, "-q"]))
