#!/usr/bin/env python3
"""The polyhedral map beside OctoMap (5 and 2 cm), built from the same depth frames with the same
poses and the same missing-data rule, in one run:

- the shipped TUM frames, held out (OctoMap's cross-validation protocol): both maps from every
  second frame (build_map, octomap_frames), tested on the others (heldout_eval): the share of
  held-out points within 5 cm of the map's surface, and the share inside its free space by more;
- a built-in scene with exact ground truth: the frames along an exploration's trajectory
  (render_frames), against the surface observable from the reachable free space (evaluate_map):
  completion ratio at 5 cm and accuracy; the free space each claims through the scene's surfaces
  (claimed_free_space);
- bytes on disk and in memory, and ms per frame.

  map_comparison_bench.py --out DIR [--exploration DIR/room_1x1] [--results bench/results]

--exploration takes a finished run of exploration_bench (its trajectory.txt); without it, the
room_1x1 exploration is run first. Prints JSON and a table; writes both to --results
(map_comparison.{json,md}). Not a test: timings come from a shared machine; compare within a run.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys

from polyhedral_exploration.evaluation import evaluate, read_ground_truth, read_map_obstacles, \
    read_octomap_obstacles
from polyhedral_exploration.explore_launch import observable_surface

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import exploration_bench  # noqa: E402  (the scenes and their exploration runs)

HERE = os.path.dirname(os.path.abspath(__file__))
TUM = os.path.normpath(os.path.join(HERE, "..", "..", "shared", "data", "tum",
                                    "rgbd_dataset_freiburg1_xyz"))
RESOLUTIONS = (0.05, 0.02)
# The exploration's missing-data rule and keyframes (config/explore.yaml), for both maps of the
# scene's frames.
EXPLORE_SCAN = ["--bound-missing-within", "640", "--bound-missing-nearest", "1"]
EXPLORE_MAP = ["--keyframe-distance", "0.3", "--keyframe-angle", "20", "--sensor-clearance", "0.5"]


def tool(name, *args):
    """Runs a tool of the package; its stdout's last line."""
    done = subprocess.run(["rosrun", "polyhedral_exploration", name] + [str(a) for a in args],
                          capture_output=True, text=True, check=True)
    return done.stdout.strip().splitlines()[-1] if done.stdout.strip() else ""


def polyhedral_row(frames, out, name, every, scan_args=(), map_args=()):
    path, stats = os.path.join(out, name + ".ply"), os.path.join(out, name + ".jsonl")
    tool("build_map", frames, "--every", every, "--output", path, "--stats", stats,
         *scan_args, *map_args)
    lines = [json.loads(line) for line in open(stats)]
    return {"map": "polyhedral", "path": path, "file_bytes": os.path.getsize(path),
            "memory_bytes": lines[-1]["map_bytes"], "faces": lines[-1]["map_faces"],
            "frame_ms_median": statistics.median(l["frame_ms"] for l in lines),
            "frame_ms_mean": statistics.mean(l["frame_ms"] for l in lines)}


def octomap_row(frames, out, name, every, resolution, scan_args=()):
    path, stats = os.path.join(out, name + ".bt"), os.path.join(out, name + ".json")
    tool("octomap_frames", frames, "--every", every, "--resolution", resolution, "--output", path,
         "--stats", stats, *scan_args)
    s = json.load(open(stats))
    return {"map": "octomap %g cm" % (100 * resolution), "path": path,
            "file_bytes": s["file_bytes"], "memory_bytes": s["memory_bytes"],
            "leaves": s["occupied_leaves"] + s["free_leaves"],
            "frame_ms_median": s["frame_ms_median"], "frame_ms_mean": None}


def held_out(row, out):
    result = os.path.join(out, os.path.basename(row["path"]) + ".heldout.json")
    kind = "--map" if row["map"] == "polyhedral" else "--octomap"
    tool("heldout_eval", TUM, kind, row["path"], "--every", 2, "--first", 1, "--output", result)
    h = json.load(open(result))
    row.update(heldout_near=h["near_share"], heldout_contradicted=h["contradicted_share"])


def tum_rows(out):
    rows = [polyhedral_row(TUM, out, "tum_polyhedral", 2)]
    rows += [octomap_row(TUM, out, "tum_octomap_%g" % r, 2, r) for r in RESOLUTIONS]
    for row in rows:
        held_out(row, out)
    return rows


def scene_rows(out, exploration):
    name = "room_1x1"
    spec, _ = exploration_bench.SCENES[name]
    scene, start, bounds = exploration_bench.prepare(name, spec, out)
    if exploration is None:
        exploration = os.path.join(out, name)
        exploration_bench.run_scene(name, out)
    frames = os.path.join(out, name + "_frames")
    tool("render_frames", "--scene", scene, "--trajectory",
         os.path.join(exploration, "trajectory.txt"), "--output", frames)
    truth = os.path.join(out, name + "_truth.ply")
    if not os.path.exists(truth):
        observable_surface(scene, bounds, start, truth)
    observable, samples = read_ground_truth(truth)
    rows = [polyhedral_row(frames, out, "scene_polyhedral", 1, EXPLORE_SCAN, EXPLORE_MAP)]
    rows += [octomap_row(frames, out, "scene_octomap_%g" % r, 1, r, EXPLORE_SCAN)
             for r in RESOLUTIONS]
    for row in rows:
        if row["map"] == "polyhedral":
            figures = evaluate(read_map_obstacles(row["path"]), observable, samples)
        else:
            figures = evaluate(None, observable, samples,
                               map_points=read_octomap_obstacles(row["path"]))
        row.update(completion_ratio=figures["completion_ratio"], accuracy_m=figures["accuracy_m"])
        claimed = os.path.join(out, os.path.basename(row["path"]) + ".claimed.json")
        tool("claimed_free_space", "--map" if row["map"] == "polyhedral" else "--octomap",
             row["path"], "--scene", scene, "--bounds", " ".join(map(str, bounds)), "--start",
             " ".join(map(str, start[:3])), "--output", claimed)
        c = json.load(open(claimed))
        row.update(free_m3=c["free_m3"], claimed_m3=c["claimed_through_surfaces_m3"])
    return rows


def table(tum, scene):
    lines = ["| frames | map | held-out within 5 cm | held-out contradicted | completion ratio at "
             "5 cm | accuracy cm | free m³: in bounds, through surfaces | file bytes | "
             "memory bytes | memory / OctoMap 5 cm | ms a frame |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for frames, rows in (("TUM fr1/xyz, held out", tum), ("room_1x1, exploration", scene)):
        ref = {r["map"]: r for r in rows}["octomap 5 cm"]
        for r in rows:
            held = ("%.4f | %.4f" % (r["heldout_near"], r["heldout_contradicted"])
                    if "heldout_near" in r else " | ")
            truth = ("%.3f | %.1f | %.2f, %.3f" % (r["completion_ratio"], 100 * r["accuracy_m"],
                                                   r["free_m3"], r["claimed_m3"])
                     if "completion_ratio" in r else " | | ")
            # The polyhedral map unions keyframes only: its mean over all frames; a tree inserts
            # every frame alike: its median.
            ms = ("%.0f (mean)" % r["frame_ms_mean"] if r["frame_ms_mean"] is not None
                  else "%.0f (median)" % r["frame_ms_median"])
            lines.append("| %s | %s | %s | %s | %d | %d | %.3f | %s |" % (
                frames, r["map"], held, truth, r["file_bytes"], r["memory_bytes"],
                r["memory_bytes"] / ref["memory_bytes"], ms))
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True, help="folder for the maps and frames")
    parser.add_argument("--exploration", help="a finished room_1x1 run of exploration_bench")
    parser.add_argument("--results", default=os.path.join(HERE, "results"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    tum, scene = tum_rows(args.out), scene_rows(args.out, args.exploration)
    print(json.dumps({"tum": tum, "scene": scene}, indent=1))
    write_results(tum, scene, args.results)


def write_results(tum, scene, folder):
    text = table(tum, scene)
    print(text)
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "map_comparison.json"), "w") as stream:
        json.dump({"tum": tum, "scene": scene}, stream, indent=1)
    with open(os.path.join(folder, "map_comparison.md"), "w") as stream:
        stream.write("# The polyhedral map beside OctoMap\n\n`make bench-maps` "
                     "(bench/map_comparison_bench.py): the same frames, poses and missing-data "
                     "rule for both. Release build, one run on a shared 2-core host (compare "
                     "times within a run only). Held out: built from every second frame, tested "
                     "on the others (heldout_eval). Exploration: the frames along the room_1x1 "
                     "run's trajectory against its observable surface (evaluate_map).\n\n" +
                     text + "\n")


if __name__ == "__main__":
    main()
