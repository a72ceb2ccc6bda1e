"""Scan-reduction benchmark: our reduction against peers on real TUM frames, in one run.

For every frame it builds the valid-pixel grid mesh (reduction_bench grid), reduces it with the
peers -- fast-simplification (PyPI) and Open3D's quadric decimation -- at each target face count,
then lets `reduction_bench measure` time our reduction and CGAL's edge collapse and measure every
result against the frame's measured points with one metric (RMS and max point-to-mesh distance,
mm). Writes results.json and results.md to the output folder and prints the table.

Not a test: timings come from a shared machine; compare methods within one run, as ratios.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bin", required=True, help="folder holding the reduction_bench executable")
    p.add_argument("--tum", required=True, help="TUM folder (depth.txt, depth/*.png)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--frames", type=int, default=3, help="number of frames, evenly spaced (default 3)")
    p.add_argument("--targets", default="1294,20518", help="face counts (default: the thesis's 1294,20518)")
    p.add_argument("--repeat", type=int, default=3, help="timed runs per method, best kept (default 3)")
    return p.parse_args()


def depth_frames(tum, count):
    names = []
    with open(os.path.join(tum, "depth.txt")) as listing:
        for line in listing:
            if line.strip() and not line.startswith("#"):
                names.append(line.split()[1])
    step = max(1, len(names) // count)
    return [os.path.join(tum, n) for n in names[::step][:count]]


def run_peers(grid_ply, stem, targets, repeat, out):
    import fast_simplification
    import open3d as o3d

    mesh = o3d.io.read_triangle_mesh(grid_ply)
    vertices = np.asarray(mesh.vertices)
    triangles = np.asarray(mesh.triangles)
    peers, times = [], {}
    for target in targets:
        best = float("inf")
        for _ in range(repeat):
            start = time.perf_counter()
            v, t = fast_simplification.simplify(vertices.astype(np.float32), triangles.astype(np.int64),
                                                1.0 - target / len(triangles))
            best = min(best, time.perf_counter() - start)
        path = os.path.join(out, "%s_fast_simplification_%d.ply" % (stem, target))
        o3d.io.write_triangle_mesh(path, o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(v.astype(np.float64)),
                                                                   o3d.utility.Vector3iVector(t.astype(np.int32))))
        peers.append(("fast_simplification", path))
        times[("fast_simplification", target)] = 1000 * best
        best = float("inf")
        for _ in range(max(1, repeat - 2)):  # Open3D takes seconds per run
            start = time.perf_counter()
            reduced = mesh.simplify_quadric_decimation(target)
            best = min(best, time.perf_counter() - start)
        path = os.path.join(out, "%s_open3d_%d.ply" % (stem, target))
        o3d.io.write_triangle_mesh(path, reduced)
        peers.append(("open3d", path))
        times[("open3d", target)] = 1000 * best
    return peers, times


def table(results, targets):
    rows = ["| frame | target | method | faces (surface) | time ms | RMS mm | max mm | RMS / best peer |",
            "|---|---|---|---|---|---|---|---|"]
    for frame in results:
        for target in targets:
            entries = [r for r in frame["results"] if r["target"] == target]
            peers = [r["rms_mm"] for r in entries if r["method"] in ("fast_simplification", "open3d",
                                                                     "cgal_garland_heckbert", "cgal_lindstrom_turk")]
            best = min(peers) if peers else float("nan")
            for r in entries:
                name = r["method"] + (" (%s faces)" % r["count"] if r["method"].startswith("ours") else "")
                faces = "%d" % r["faces"] + (" (%d)" % r["surface_faces"] if "surface_faces" in r else "")
                rows.append("| %s | %d | %s | %s | %.0f | %.2f | %.1f | %.2f |" % (
                    os.path.basename(frame["frame"])[:-4], target, name, faces, r.get("time_ms", float("nan")),
                    r["rms_mm"], r["max_mm"], r["rms_mm"] / best))
    return "\n".join(rows)


def main():
    args = parse_args()
    os.makedirs(args.out, exist_ok=True)
    targets = [int(t) for t in args.targets.split(",")]
    tool = os.path.join(args.bin, "reduction_bench")
    results = []
    try:
        from tqdm import tqdm
    except ImportError:
        tqdm = lambda x, **_: x
    for frame in tqdm(depth_frames(args.tum, args.frames), desc="frames", unit="frame"):
        stem = os.path.basename(frame)[:-4]
        grid = os.path.join(args.out, stem + "_grid.ply")
        subprocess.run([tool, "grid", frame, grid], check=True)
        peers, times = run_peers(grid, stem, targets, args.repeat, args.out)
        command = [tool, "measure", frame, "--targets", args.targets, "--repeat", str(args.repeat)]
        for name, path in peers:
            command += ["--peer", "%s=%s" % (name, path)]
        measured = json.loads(subprocess.run(command, check=True, capture_output=True, text=True).stdout)
        for r in measured["results"]:
            if (r["method"], r["target"]) in times:
                r["time_ms"] = times[(r["method"], r["target"])]
        results.append(measured)
    with open(os.path.join(args.out, "results.json"), "w") as out:
        json.dump(results, out, indent=1)
    text = table(results, targets)
    with open(os.path.join(args.out, "results.md"), "w") as out:
        out.write(text + "\n")
    print(json.dumps({"frames": len(results), "output": args.out}))
    print(text)


if __name__ == "__main__":
    sys.exit(main())
