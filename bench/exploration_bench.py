#!/usr/bin/env python3
"""The exploration benchmark: explore_sim.launch on the built-in scenes (procedural rooms, and
the real buildings of ../shared/data/scenes) with each mapper (the polyhedral one, and the
OctoMap baseline: mapper:=octomap) and each seed of the simulated Kinect's noise, each run
measured against what the camera could observe from the reachable free space
(observable_surface), live during the run (evaluate_live: the time and path length to a completion
ratio of 0.9) and at its end (evaluate_map; an OcTree's occupied voxel centres as its surface).
What the camera saw along the run's trajectory, whatever the map kept of it, is measured beside
it (observable_surface --trajectory: the share seen, and the time and path length to 0.9 of it).
Prints JSON and a table, the OctoMap rows' figures also as ratios to the polyhedral run of the
same scene and seed; writes both to --results (bench/results/exploration_bench.{json,md}).

  exploration_bench.py --out DIR [--scenes rooms_2x2 cafe ...] [--mappers polyhedral octomap]
                       [--seeds 1 2 3] [--results bench/results] [--reuse]

Not a test: a run of a real building takes tens of minutes.
"""
import argparse
import json
import os
import sys

import numpy as np

from polyhedral_exploration.evaluation import (camera_coverage, evaluate,
                                               read_ground_truth_samples, read_map_obstacles,
                                               read_octomap_obstacles)
from polyhedral_exploration.explore_launch import observable_surface, run_explore_sim, words
from polyhedral_exploration.scene_generator import make_scene, write_scene

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED_SCENES = os.path.normpath(os.path.join(HERE, "..", "..", "shared", "data", "scenes"))

# name: (layout, size, seed) for make_scene, or (file, start "x y z yaw", bounds); time limit s.
SCENES = {
    "room_1x1": (("rooms", [1, 1], 3), 300),
    "rooms_2x2": (("rooms", [2, 2], 1), 900),
    "corridor_3": (("corridor", [3], 2), 900),
    "cafe": (("cafe.ply", "0 0 1.2 0", "-5.0 -11.0 0 4.2 12.0 2.8"), 900),
}

# The map file each mapper's save_map writes (explore_sim.launch), and how it is evaluated.
MAPPERS = {"polyhedral": ("map.ply", lambda path: (read_map_obstacles(path), None)),
           "octomap": ("map.bt", lambda path: (None, read_octomap_obstacles(path)))}


def prepare(name, spec, out):
    if spec[0].endswith(".ply"):
        path = os.path.join(SHARED_SCENES, spec[0])
        return path, [float(v) for v in spec[1].split()], [float(v) for v in spec[2].split()]
    layout, size, seed = spec
    scene, start, bounds = make_scene(layout, size, seed)
    path = os.path.join(out, name + ".ply")
    write_scene(scene, start, bounds, path, seed, layout)
    return path, start, bounds


def run_folder(out, name, mapper, seed):
    """Where the run of scene `name` with `mapper` and Kinect noise `seed` writes its outputs."""
    return os.path.join(out, "%s_%s_seed%d" % (name, mapper, seed))


def run_scene(name, mapper, seed, out, reuse=False):
    spec, time_limit = SCENES[name]
    scene, start, bounds = prepare(name, spec, out)
    run = run_folder(out, name, mapper, seed)
    os.makedirs(run, exist_ok=True)
    result_path = os.path.join(run, "exploration.json")
    truth = os.path.join(out, name + "_truth.ply")
    if not os.path.exists(truth):
        observable_surface(scene, bounds, start, truth)
    if not (reuse and os.path.exists(result_path)):
        run_explore_sim(os.path.join(run, "launch.log"), scene=scene, start=words(start),
                        bounds=words(bounds), output=run, time_limit=time_limit,
                        evaluate="true", ground_truth=truth, mapper=mapper, seed=seed)
    row = {"scene": name, "mapper": mapper, "seed": seed}
    if not os.path.exists(result_path):
        row.update(status="failed", reason="no exploration.json; see " +
                   os.path.join(run, "launch.log"))
        return row
    result = json.load(open(result_path))
    map_file, read_map = MAPPERS[mapper]
    triangles, points = read_map(os.path.join(run, map_file))
    samples, observable = read_ground_truth_samples(truth)
    figures = evaluate(triangles, samples[observable], samples, map_points=points)
    with open(os.path.join(run, "eval.json"), "w") as stream:
        json.dump(figures, stream, indent=1)
    live = os.path.join(run, "evaluation.json")
    reached = json.load(open(live))["reached"]["0.9"] if os.path.exists(live) else None
    row.update({"status": result["status"], "reason": result["reason"],
                "sim_time_s": result["sim_time_s"], "wall_time_s": round(result["wall_time_s"], 1),
                "path_length_m": round(result["path_length_m"], 1),
                "collisions": result["collisions"], "keyframes": result["keyframes"],
                "frames": result["frames"], "frame_ms_median": result["frame_ms"]["median"],
                "frame_ms_max": result["frame_ms"]["max"],
                "plan_ms_median": result["plan_ms"]["median"],
                "plan_ms_max": result["plan_ms"]["max"],
                "completion_ratio": round(figures["completion_ratio"], 3),
                "sim_time_to_90_s": reached and reached["sim_time_s"],
                "path_length_to_90_m": reached and round(reached["path_length_m"], 1),
                "accuracy_m": round(figures["accuracy_m"], 4), "map_faces": result["map_faces"],
                "map_bytes": result["map_bytes"],
                "map_file_bytes": os.path.getsize(os.path.join(run, map_file))})
    row.update(seen_figures(scene, bounds, observable, run, reuse))
    return row


def seen_figures(scene, bounds, observable, run, reuse=False):
    """What the camera saw along the run (observable_surface --trajectory on the ground truth's
    samples, `observable` their flags; with `reuse`, a seen_surface.ply already made is read): the
    share of the observable ones, and the simulated time and path length by which it saw 0.9 of
    them (progress.jsonl's path length at that time)."""
    seen_path = os.path.join(run, "seen_surface.ply")
    if not (reuse and os.path.exists(seen_path)):
        observable_surface(scene, bounds, None, seen_path,
                           trajectory=os.path.join(run, "trajectory.txt"))
    share, time_s = camera_coverage(seen_path, observable)
    figures = {"seen_ratio": round(share, 3), "seen_time_to_90_s": time_s,
               "seen_path_to_90_m": None}
    if time_s is not None:
        progress = [json.loads(line) for line in open(os.path.join(run, "progress.jsonl"))]
        figures["seen_path_to_90_m"] = round(float(np.interp(
            time_s, [p["sim_time_s"] for p in progress],
            [p["path_length_m"] for p in progress])), 1)
    return figures


def with_ratios(rows):
    """Each OctoMap row gets the polyhedral run's figures of its scene and seed divided by its own
    (polyhedral / OctoMap: below 1, the polyhedral explorer needs less)."""
    polyhedral = {(r["scene"], r["seed"]): r for r in rows
                  if r["mapper"] == "polyhedral" and "completion_ratio" in r}
    for r in rows:
        p = polyhedral.get((r["scene"], r["seed"]))
        if r["mapper"] != "octomap" or p is None or "completion_ratio" not in r:
            continue
        ratios = {}
        for key in ("sim_time_s", "path_length_m", "sim_time_to_90_s", "path_length_to_90_m",
                    "seen_time_to_90_s", "seen_path_to_90_m", "map_file_bytes", "map_bytes"):
            if p.get(key) is not None and r.get(key):
                ratios[key] = round(p[key] / r[key], 3)
        r["polyhedral_over_octomap"] = ratios
    return rows


def write_results(folder, name, rows, markdown):
    """The rows as NAME.json and the markdown as NAME.md in `folder`."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, name + ".json"), "w") as stream:
        json.dump(rows, stream, indent=1)
    with open(os.path.join(folder, name + ".md"), "w") as stream:
        stream.write(markdown + "\n")


def table(rows):
    lines = ["| scene | mapper | seed | status | sim s | wall s | path m | collisions "
             "| completion ratio at 5 cm | accuracy cm | 90%: sim s, path m "
             "| camera saw | it saw 90%: sim s, path m "
             "| frame ms (median, max) | plan ms (median, max) | map file bytes "
             "| polyhedral / octomap: sim s, path m, to 90% sim s, path m, "
             "saw 90% sim s, path m, file bytes |",
             "|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for r in rows:
        if "completion_ratio" not in r:
            lines.append("| %s | %s | %d | %s |%s" % (r["scene"], r["mapper"], r["seed"],
                                                      r["status"], " |" * 13))
            continue
        to_90 = "%.0f, %.1f" % (r["sim_time_to_90_s"], r["path_length_to_90_m"]) \
            if r["sim_time_to_90_s"] is not None else "not reached"
        saw_90 = "%.0f, %.1f" % (r["seen_time_to_90_s"], r["seen_path_to_90_m"]) \
            if r["seen_time_to_90_s"] is not None else "not reached"
        ratios = r.get("polyhedral_over_octomap")
        ratio_text = ", ".join("%.2f" % ratios[k] if k in ratios else "-" for k in (
            "sim_time_s", "path_length_m", "sim_time_to_90_s", "path_length_to_90_m",
            "seen_time_to_90_s", "seen_path_to_90_m", "map_file_bytes")) if ratios else ""
        lines.append("| %s | %s | %d | %s | %.1f | %.0f | %.1f | %d | %.3f | %.1f | %s | %.3f | %s "
                     "| %.0f, %.0f | %.0f, %.0f | %d | %s |"
                     % (r["scene"], r["mapper"], r["seed"], r["status"], r["sim_time_s"],
                        r["wall_time_s"], r["path_length_m"], r["collisions"],
                        r["completion_ratio"], 100 * r["accuracy_m"], to_90, r["seen_ratio"],
                        saw_90, r["frame_ms_median"], r["frame_ms_max"], r["plan_ms_median"],
                        r["plan_ms_max"], r["map_file_bytes"], ratio_text))
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True, help="folder for the runs")
    parser.add_argument("--scenes", nargs="+", default=sorted(SCENES), choices=sorted(SCENES))
    parser.add_argument("--mappers", nargs="+", default=sorted(MAPPERS), choices=sorted(MAPPERS))
    parser.add_argument("--seeds", nargs="+", type=int, default=[1],
                        help="of the simulated Kinect's noise: one run each")
    parser.add_argument("--results", default=os.path.join(HERE, "results"))
    parser.add_argument("--reuse", action="store_true",
                        help="measure the runs already in --out instead of running them again")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    rows = with_ratios([run_scene(name, mapper, seed, args.out, args.reuse)
                        for name in args.scenes for seed in args.seeds for mapper in args.mappers])
    print(json.dumps(rows, indent=1))
    text = table(rows)
    print(text)
    write_results(args.results, "exploration_bench", rows,
                  "# Exploration benchmark\n\n`make bench-explore` (bench/exploration_bench.py): "
                  "explore_sim.launch on each scene with each mapper and seed, then "
                  "observable_surface and evaluate_map (\"camera saw\": observable_surface "
                  "--trajectory, what the run's camera saw). Release build; wall times from one "
                  "shared 2-core host (compare within a run only).\n\n" + text)
    sys.exit(0 if all(r["status"] != "failed" for r in rows) else 1)


if __name__ == "__main__":
    main()
