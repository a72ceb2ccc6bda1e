#!/usr/bin/env python3
"""evaluate_map's figures beside an independent evaluator's, on the exploration benchmark's maps.

The independent evaluator follows NICE-SLAM's eval_recon.py with its libraries and none of this
package's code: trimesh (PyPI 5.1.0, in the bench venv) reads the scene and the map (the map's
face types from the PLY's raw data) and samples 200,000 points on each (trimesh.sample.
sample_surface; at least 2,000 a square metre on a large scene); scipy's k-d tree gives accuracy
(map samples to the scene's), completion and the completion ratio at 5 cm (scene samples to the
map's). evaluation.py measures the same pair with its own reader and sampling (about 1 sample a
cm²). Both take the scene's whole surface with a floor at z = 0 (the simulator's), inside the
bounds: each evaluator's culling to the observable surface is its own, so the culling stays out
of the comparison.

  independent_evaluation.py --runs DIR [--scenes room_1x1 ...] [--results bench/results]

DIR is exploration_bench.py's --out (the polyhedral map of each scene's seed-1 run,
DIR/NAME_polyhedral_seed1/map.ply; the procedural scenes' DIR/NAME.ply).
Prints JSON and a table; writes both to --results (independent_evaluation.{json,md}).
"""
import argparse
import json
import os
import sys

import numpy as np
import trimesh
from scipy.spatial import cKDTree

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from exploration_bench import SCENES, SHARED_SCENES, run_folder, write_results  # noqa: E402

from polyhedral_exploration.evaluation import evaluate, read_map_obstacles, read_ply, \
    sample_triangles  # noqa: E402

THRESHOLD_M = 0.05
SAMPLES = 200000  # NICE-SLAM's count a mesh ...
PER_M2 = 2000.0   # ... and at least its density in a Replica room (about 100 m²), for the cafe


def scene_of(name, runs):
    spec = SCENES[name][0]
    if spec[0].endswith(".ply"):
        return os.path.join(SHARED_SCENES, spec[0]), [float(v) for v in spec[2].split()]
    with open(os.path.join(run_folder(runs, name, "polyhedral", 1), "exploration.json")) as stream:
        bounds = json.load(stream)["bounds"]
    return os.path.join(runs, name + ".ply"), bounds


def floor(bounds):
    x0, y0, _, x1, y1, _ = bounds
    return np.array([[[x0, y0, 0], [x1, y0, 0], [x1, y1, 0]], [[x0, y0, 0], [x1, y1, 0],
                                                                [x0, y1, 0]]], dtype=float)


def inside(points, bounds):
    b = np.asarray(bounds)
    return points[np.all((points >= b[:3] - 1e-6) & (points <= b[3:] + 1e-6), axis=1)]


def independent(scene_path, map_path, bounds, per_m2, seed=1):
    """NICE-SLAM's figures with trimesh's reading and sampling (at least per_m2 samples a m²)."""
    scene = trimesh.load(scene_path, process=False, force="mesh")
    scene = trimesh.util.concatenate([scene, trimesh.Trimesh(*_mesh(floor(bounds)),
                                                             process=False)])
    rec = trimesh.load(map_path, process=False)
    types = rec.metadata["_ply_raw"]["face"]["data"]["type"]
    rec = trimesh.Trimesh(rec.vertices, rec.faces[types == 0], process=False)
    # The scene's part inside the bounds (its whole mesh sampled, the samples outside dropped,
    # with more drawn so that about SAMPLES stay); all of the map (its walls on the bounds lie
    # half outside them, by the sensor's noise).
    gt = _sample_inside(scene, bounds, per_m2, seed)
    ours = trimesh.sample.sample_surface(rec, max(SAMPLES, int(per_m2 * rec.area)),
                                         seed=seed)[0]
    to_gt, _ = cKDTree(gt).query(ours)
    to_rec, _ = cKDTree(ours).query(gt)
    return {"completion_ratio": float(np.mean(to_rec < THRESHOLD_M)),
            "completion_m": float(np.mean(to_rec)), "accuracy_m": float(np.mean(to_gt)),
            "scene_samples": int(len(gt)), "map_samples": int(len(ours))}


def _mesh(triangles):
    return triangles.reshape(-1, 3), np.arange(3 * len(triangles)).reshape(-1, 3)


def _sample_inside(mesh, bounds, per_m2, seed):
    first = inside(trimesh.sample.sample_surface(mesh, SAMPLES, seed=seed)[0], bounds)
    share = max(len(first) / SAMPLES, 1e-3)
    wanted = max(SAMPLES, int(per_m2 * share * mesh.area))
    return inside(trimesh.sample.sample_surface(mesh, int(wanted / share), seed=seed + 1)[0],
                  bounds)


def package(scene_path, map_path, bounds):
    """evaluation.py's figures for the same pair: every scene sample in the bounds counts."""
    ply = read_ply(scene_path)
    v = ply["vertex"]
    vertices = np.stack([v["x"], v["y"], v["z"]], axis=1).astype(float)
    scene = np.concatenate([vertices[ply["face"]["vertex_indices"].astype(np.int64)],
                            floor(bounds)])
    truth = inside(sample_triangles(scene, 10000.0, seed=3), bounds)
    result = evaluate(read_map_obstacles(map_path), truth, truth, THRESHOLD_M)
    return {k: result[k] for k in ("completion_ratio", "completion_m", "accuracy_m")}


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", required=True, help="exploration_bench.py's --out")
    parser.add_argument("--scenes", nargs="+", default=sorted(SCENES), choices=sorted(SCENES))
    parser.add_argument("--results", default=os.path.join(HERE, "results"))
    parser.add_argument("--per-m2", type=float, default=PER_M2,
                        help="the independent evaluator's least samples a square metre (default "
                        "2000; 10000 is evaluation.py's density)")
    args = parser.parse_args()
    rows = []
    for name in args.scenes:
        scene_path, bounds = scene_of(name, args.runs)
        map_path = os.path.join(run_folder(args.runs, name, "polyhedral", 1), "map.ply")
        a = package(scene_path, map_path, bounds)
        b = independent(scene_path, map_path, bounds, args.per_m2)
        rows.append({"scene": name, "package": a, "independent": b,
                     "ratio_difference": a["completion_ratio"] - b["completion_ratio"],
                     "accuracy_difference_m": a["accuracy_m"] - b["accuracy_m"]})
    print(json.dumps(rows, indent=1))
    lines = ["| scene | completion ratio: package | independent | difference (points) "
             "| accuracy cm: package | independent | difference mm |",
             "|---|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append("| %s | %.4f | %.4f | %+.2f | %.2f | %.2f | %+.1f |"
                     % (r["scene"], r["package"]["completion_ratio"],
                        r["independent"]["completion_ratio"], 100 * r["ratio_difference"],
                        100 * r["package"]["accuracy_m"], 100 * r["independent"]["accuracy_m"],
                        1000 * r["accuracy_difference_m"]))
    text = "\n".join(lines)
    print(text)
    name = "independent_evaluation" if args.per_m2 == PER_M2 else \
        "independent_evaluation_%g" % args.per_m2
    write_results(args.results, name, rows,
                  "# evaluate_map beside an independent evaluator\n\n"
                  "`bench/run_independent_evaluation.sh RUNS` (bench/independent_evaluation.py): "
                  "the exploration benchmark's final maps against each scene's whole surface and "
                  "floor inside the bounds, at 5 cm; the independent evaluator is NICE-SLAM's "
                  "procedure with trimesh 5.1.0 and scipy (200,000 samples a mesh, at least %g a "
                  "square metre).\n\n" % args.per_m2 + text)

if __name__ == "__main__":
    main()
