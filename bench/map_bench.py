"""World-map benchmark: per-frame union and simplification time against map size over a TUM
sequence, and the same unions done side by side by manifold3d (PyPI) in the same run.

Runs `build_map` over the sequence twice (once saving every unioned scan polyhedron, once timed
with stats per frame), then unions the same scan polyhedra, in the same order, with manifold3d
into one whole-world mesh (its natural use: no blocks), timing each union, and once more followed
by manifold3d's own simplify() at our obstacle tolerance. Writes results.json, results.md and
map_bench.png (map faces and time per frame) to the output folder and prints the table.

Not a test: timings come from a shared machine; compare within one run, as ratios.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

import numpy as np


def parse_args():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--bin", required=True, help="folder holding the build_map executable")
    p.add_argument("--tum", required=True, help="TUM folder (depth.txt, groundtruth.txt, depth/*.png)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--max-frames", type=int, default=0, help="frames to use (default all)")
    p.add_argument("--tolerance", type=float, default=0.01, help="manifold3d simplify() tolerance, metres")
    return p.parse_args()


def read_ply(path, with_types=False):
    """Vertices (float64) and triangles (and, with_types, face types) of a binary little-endian typed
    polyhedron PLY: a scan, or a map (whose vertices and faces also carry block ids)."""
    with open(path, "rb") as f:
        props, counts, current = {"vertex": [], "face": []}, {}, None
        while True:
            line = f.readline().decode().strip()
            if line.startswith("element"):
                _, current, n = line.split()
                counts[current] = int(n)
            elif line.startswith("property list"):
                props[current].append(("i", "list"))
            elif line.startswith("property"):
                _, kind, name = line.split()
                props[current].append((name, kind))
            elif line == "end_header":
                break
        ptype = {"float": "<f4", "double": "<f8", "int": "<i4", "uchar": "u1"}
        vdt = np.dtype([(name, ptype[kind]) for name, kind in props["vertex"]])
        v = np.frombuffer(f.read(counts["vertex"] * vdt.itemsize), dtype=vdt)
        xyz = np.stack([v["x"], v["y"], v["z"]], axis=1).astype(np.float64)
        fields = []
        for name, kind in props["face"]:  # triangles: a uchar count, then three int corners
            fields += [("n", "u1"), ("i", "<i4", 3)] if kind == "list" else [(name, ptype[kind])]
        faces = np.frombuffer(f.read(counts["face"] * np.dtype(fields).itemsize), dtype=np.dtype(fields))
        triangles = faces["i"].astype(np.uint32)
        return (xyz, triangles, faces["type"].copy()) if with_types else (xyz, triangles)


FACE_TYPE_NAMES = ("obstacle", "frontier_far", "frontier_side", "frontier_occlusion", "block_wall")


def map_composition(path):
    """Faces and area (m^2) of a map PLY per face type."""
    xyz, triangles, types = read_ply(path, with_types=True)
    a, b, c = xyz[triangles[:, 0]], xyz[triangles[:, 1]], xyz[triangles[:, 2]]
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    return {name: {"faces": int(np.sum(types == code)), "area_m2": float(area[types == code].sum())}
            for code, name in enumerate(FACE_TYPE_NAMES)}


def quaternion_matrix(qx, qy, qz, qw):
    return np.array([[1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
                     [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
                     [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)]])


def observed_surface_voxels(tum, frame_count, voxel_sizes_m, max_frames=0):
    """How much surface the frames see, against which the map's growth is judged: for each voxel
    size, the number of voxels (world frame) that the valid depth points of the first frame_count
    frames fall in, and of all frames. Every second pixel; depth frames get the nearest ground-truth
    pose within 0.02 s, as build_map does; intrinsics the ROS/TUM default set. Also returns the
    points of every fourth pixel of all frames (world frame, float32)."""
    from PIL import Image

    frames = [l.split() for l in open(os.path.join(tum, "depth.txt")) if l.strip() and not l.startswith("#")]
    truth = np.array([[float(v) for v in l.split()] for l in open(os.path.join(tum, "groundtruth.txt"))
                      if l.strip() and not l.startswith("#")])
    u, v = np.meshgrid(np.arange(0, 640, 2), np.arange(0, 480, 2))
    seen = {size: set() for size in voxel_sizes_m}
    early, used, sampled = {}, 0, []
    for stamp, name in frames:
        nearest = int(np.argmin(np.abs(truth[:, 0] - float(stamp))))
        if abs(truth[nearest, 0] - float(stamp)) > 0.02:
            continue
        used += 1
        depth = np.asarray(Image.open(os.path.join(tum, name)))[::2, ::2] / 5000.0
        valid = depth > 0.05
        z = depth[valid]
        camera = np.stack([(u[valid] - 319.5) / 525.0 * z, (v[valid] - 239.5) / 525.0 * z, z], axis=1)
        pose = truth[nearest]
        world = camera @ quaternion_matrix(*pose[4:8]).T + pose[1:4]
        sampled.append(world[((u[valid] % 4) == 0) & ((v[valid] % 4) == 0)].astype(np.float32))
        for size, voxels in seen.items():
            voxels.update(map(tuple, np.unique(np.floor(world / size).astype(np.int64), axis=0)))
        if used == frame_count:
            early = {size: len(voxels) for size, voxels in seen.items()}
        if max_frames and used >= max_frames:
            break
    final = {size: len(voxels) for size, voxels in seen.items()}
    return (early or final), final, np.concatenate(sampled)


def frontier_on_observed_surface(map_path, points, distance_m=0.02, share=0.9):
    """The map's frontier regions (edge-connected frontier faces of any kind, within a block) and,
    of them, those on observed surface: at least `share` of their area within `distance_m` of a
    measured depth point (`points`; the faces sampled about once per 4 cm^2, at least 3 times). Such
    a region is a speck of one view's frontier where another view measured the surface."""
    from scipy.spatial import cKDTree

    xyz, triangles, types = read_ply(map_path, with_types=True)
    frontier = np.flatnonzero((types >= 1) & (types <= 3))
    a, b, c = (xyz[triangles[frontier, k]] for k in range(3))
    area = 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    counts = np.clip((area / 4e-4).astype(int), 3, 300)
    owner = np.repeat(np.arange(len(frontier)), counts)
    rng = np.random.default_rng(0)
    r1, r2 = np.sqrt(rng.random(len(owner))), rng.random(len(owner))
    samples = ((1 - r1)[:, None] * a[owner] + (r1 * (1 - r2))[:, None] * b[owner] +
               (r1 * r2)[:, None] * c[owner])
    near = cKDTree(points).query(samples, distance_upper_bound=distance_m)[0] <= distance_m
    near_area = np.bincount(owner, weights=near * (area / counts)[owner], minlength=len(frontier))
    # Regions: union-find over the edges the frontier faces share.
    parent = np.arange(len(frontier))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    first_face_of_edge = {}
    for index, corners in enumerate(triangles[frontier]):
        for p, q in ((corners[0], corners[1]), (corners[1], corners[2]), (corners[2], corners[0])):
            key = (min(p, q), max(p, q))
            other = first_face_of_edge.setdefault(key, index)
            if other != index:
                parent[find(index)] = find(other)
    roots = np.array([find(i) for i in range(len(frontier))], dtype=np.int64)
    region_area = np.bincount(roots, weights=area, minlength=len(frontier))
    region_near = np.bincount(roots, weights=near_area, minlength=len(frontier))
    regions = np.unique(roots)
    on_surface = regions[region_near[regions] >= share * region_area[regions]]
    return {"frontier_regions": int(len(regions)), "frontier_regions_on_observed_surface": int(len(on_surface)),
            "frontier_faces_in_them": int(np.isin(roots, on_surface).sum()),
            "frontier_m2_within_2cm_of_points": float(near_area.sum()),
            "frontier_m2": float(area.sum())}


def manifold_unions(scan_paths, tolerance):
    import manifold3d

    rows = []
    for simplify in (False, True):
        world = None
        for path in scan_paths:
            xyz, tris = read_ply(path)
            mesh = manifold3d.Mesh(vert_properties=np.ascontiguousarray(xyz, dtype=np.float32), tri_verts=tris)
            scan = manifold3d.Manifold(mesh)
            start = time.perf_counter()
            world = scan if world is None else world + scan
            if simplify:
                world = world.simplify(tolerance)
            faces = world.num_tri()  # forces the lazy boolean
            ms = 1000.0 * (time.perf_counter() - start)
            rows.append({"scan": os.path.basename(path), "simplify": simplify, "ms": ms, "faces": faces,
                         "status": str(world.status())})
    return rows


def main():
    args = parse_args()
    os.makedirs(args.out, exist_ok=True)
    scans_dir = os.path.join(args.out, "scans")
    os.makedirs(scans_dir, exist_ok=True)
    for name in os.listdir(scans_dir):
        os.remove(os.path.join(scans_dir, name))
    stats_path = os.path.join(args.out, "stats.jsonl")
    scans_stats_path = os.path.join(args.out, "stats_saving_scans.jsonl")

    def build_map(output, stats, *extra):
        command = [os.path.join(args.bin, "build_map"), args.tum, "--output", output, "--stats", stats]
        command += list(extra) + (["--max-frames", str(args.max_frames)] if args.max_frames else [])
        print(" ".join(command), file=sys.stderr)
        return subprocess.run(command, check=True, stdout=subprocess.PIPE, text=True).stdout

    # The scans for the peer come from a run of their own: writing them slowed the unions and
    # simplifications of the same run by ~10% (summed over the keyframes), though the writes are
    # outside the timed stages (why, not isolated: the heap or the page cache). That run also
    # measures how far the re-simplifications moved the obstacle surface (which changes nothing).
    # The timed run follows; its map must be the same (the maps are deterministic up to rare ties,
    # see docs/world_map.md).
    build_map(os.path.join(args.out, "map_saving_scans.ply"), scans_stats_path, "--save-scans", scans_dir,
              "--measure-simplification")
    summary = build_map(os.path.join(args.out, "map.ply"), stats_path)
    # The map after the first 20 frames (what the growth is measured from), for its composition;
    # and both maps on the block grid of before, walls at multiples of the block size.
    def quiet_map(output, *extra):
        subprocess.run([os.path.join(args.bin, "build_map"), args.tum, "--output", output] + list(extra),
                       check=True, stdout=subprocess.DEVNULL)
        return output

    early_map = quiet_map(os.path.join(args.out, "map_after_20.ply"), "--max-frames", "20")
    # Every frame a view (the keyframe rule off): a union per frame, so that the time per frame can
    # be compared between frames 20-50 and 150-200 (with the rules, no keyframe falls after 162).
    every_stats_path = os.path.join(args.out, "stats_every_frame.jsonl")
    build_map(os.path.join(args.out, "map_every_frame.ply"), every_stats_path, "--keyframe-distance", "0",
              "--keyframe-angle", "0")
    unshifted = {"final": quiet_map(os.path.join(args.out, "map_shift0.ply"), "--block-grid-shift", "0"),
                 "after_20": quiet_map(os.path.join(args.out, "map_shift0_after_20.ply"), "--block-grid-shift", "0",
                                       "--max-frames", "20")}
    print(summary, file=sys.stderr)
    frames = [json.loads(line) for line in open(stats_path)]
    scans_run = [json.loads(line) for line in open(scans_stats_path)]
    if [f.get("map_faces") for f in scans_run] != [f.get("map_faces") for f in frames]:
        print("map_bench: the run saving the scans built another map than the timed run", file=sys.stderr)
    ours = [f for f in frames if "map_faces" in f]
    keyframes = [f for f in ours if f["keyframe"]]
    scan_paths = sorted(os.path.join(scans_dir, n) for n in os.listdir(scans_dir) if n.startswith("scan_"))
    peer = manifold_unions(scan_paths, args.tolerance)

    def med(values):
        return statistics.median(values) if values else float("nan")

    per_frame = [f["union_ms"] + f["simplify_ms"] for f in ours]
    per_key = [f["union_ms"] + f["simplify_ms"] for f in keyframes]
    # All of integrate(): also the news tests of the blocks, the checks of every result and the welds
    # (validate_ms) and what no stage covers (other_ms). manifold3d's union needs no such checks.
    per_key_whole = [f["union_ms"] + f["simplify_ms"] + f["validate_ms"] + f["other_ms"] for f in keyframes]
    every = [f for f in (json.loads(line) for line in open(every_stats_path)) if "map_faces" in f]
    every_ms = [f["union_ms"] + f["simplify_ms"] for f in every]
    every_whole_ms = [f["union_ms"] + f["simplify_ms"] + f["validate_ms"] + f["other_ms"] for f in every]
    faces_at = lambda n: ours[min(n, len(ours)) - 1]["map_faces"]
    peer_plain = [r for r in peer if not r["simplify"]]
    peer_simpl = [r for r in peer if r["simplify"]]
    result = {
        "frames": len(frames),
        "keyframes": len(keyframes),
        "failed_unions": sum(1 for f in ours if not f["union_status"].startswith("ok")),
        "ours_median_ms_per_keyframe": med(per_key),
        "ours_median_ms_per_keyframe_whole_integrate": med(per_key_whole),
        "ours_median_ms_keyframes_first_half": med(per_key[: len(per_key) // 2]),
        "ours_median_ms_keyframes_second_half": med(per_key[len(per_key) // 2:]),
        "ours_map_faces_after_20": faces_at(20),
        "ours_map_faces_final": ours[-1]["map_faces"] if ours else 0,
        "manifold3d_median_ms_per_keyframe": med([r["ms"] for r in peer_plain]),
        "manifold3d_final_faces": peer_plain[-1]["faces"] if peer_plain else 0,
        "manifold3d_simplify_median_ms_per_keyframe": med([r["ms"] for r in peer_simpl]),
        "manifold3d_simplify_final_faces": peer_simpl[-1]["faces"] if peer_simpl else 0,
        "build_map_summary": summary.strip().splitlines(),
        "simplification_measured_m2": sum(f.get("simplification_measured_m2", 0.0) for f in scans_run),
        "simplification_beyond_tolerance_m2": sum(f.get("simplification_beyond_m2", 0.0) for f in scans_run),
        "simplification_max_m": max([f.get("simplification_max_m", 0.0) for f in scans_run] or [0.0]),
        "peer_rows": peer,
        "every_frame": {
            "frames": len(every),
            "unions": sum(1 for f in every if f["keyframe"]),
            "failed_unions": sum(1 for f in every if not f["union_status"].startswith("ok")),
            "median_ms_per_frame": med(every_ms),
            "median_ms_per_frame_whole_integrate": med(every_whole_ms),
            "median_ms_frames_20_50": med(every_ms[20:50]),
            "median_ms_frames_150_200": med(every_ms[150:200]),
            "map_faces_after_20": every[min(20, len(every)) - 1]["map_faces"] if every else 0,
            "map_faces_final": every[-1]["map_faces"] if every else 0,
            "late_over_early": med(every_ms[150:200]) / max(1e-9, med(every_ms[20:50])),
        },
    }
    # The surface seen, at 20 frames and at the end, for the map's growth between them.
    early, final, points = observed_surface_voxels(args.tum, 20, (0.05, 0.02), args.max_frames)
    for voxel_m in (0.05, 0.02):
        result["observed_voxels_%dcm_after_20" % round(100 * voxel_m)] = early[voxel_m]
        result["observed_voxels_%dcm_final" % round(100 * voxel_m)] = final[voxel_m]
    result["ours_map_faces_growth"] = result["ours_map_faces_final"] / max(1, result["ours_map_faces_after_20"])
    # Where the growth is: faces and area per face type, after 20 frames and at the end. Faces per
    # square metre of observed surface staying put means the map grows with what it observes.
    result["composition_after_20"] = map_composition(early_map)
    result["composition_final"] = map_composition(os.path.join(args.out, "map.ply"))
    result["frontier_on_observed_surface"] = frontier_on_observed_surface(os.path.join(args.out, "map.ply"), points)
    result["grid_shift_0"] = {when: map_composition(path) for when, path in unshifted.items()}
    result["grid_shift_0"]["frontier_on_observed_surface"] = frontier_on_observed_surface(unshifted["final"], points)
    for when in ("after_20", "final"):
        composition = result["composition_" + when]
        result["faces_per_obstacle_m2_" + when] = (sum(t["faces"] for t in composition.values()) /
                                                   max(1e-12, composition["obstacle"]["area_m2"]))
    result["observed_surface_growth_5cm"] = (result["observed_voxels_5cm_final"] /
                                             max(1, result["observed_voxels_5cm_after_20"]))
    # What the union time follows: the vertices the corefinement cuts (intersection curves), not the
    # size of the scan.
    cut = [f for f in keyframes if f.get("intersection_vertices", 0) > 0]
    if len(cut) >= 3:
        union_ms = [f["union_ms"] for f in cut]
        vertices = [f["intersection_vertices"] for f in cut]
        result["ours_median_intersection_vertices_per_keyframe"] = med(vertices)
        result["ours_unsimplified_faces_per_keyframe"] = med([f["unsimplified_faces"] for f in cut])
        result["correlation_union_ms_intersection_vertices"] = statistics.correlation(union_ms, vertices)
        result["correlation_union_ms_scan_faces"] = statistics.correlation(union_ms, [f["scan_faces"] for f in cut])
    if result["ours_median_ms_per_keyframe"] > 0:
        result["manifold3d_over_ours_keyframe_time"] = (result["manifold3d_median_ms_per_keyframe"] /
                                                        result["ours_median_ms_per_keyframe"])
    with open(os.path.join(args.out, "results.json"), "w") as f:
        json.dump(result, f, indent=1)

    table = ["| method | median ms / keyframe union | faces at the end |", "|---|---:|---:|",
             "| ours (blocks, corefinement, re-simplified) | %.0f | %d |" % (result["ours_median_ms_per_keyframe"],
                                                                           result["ours_map_faces_final"]),
             "| ours, all of integrate() (news tests of the blocks, checks, welds too) | %.0f | %d |" % (
                 result["ours_median_ms_per_keyframe_whole_integrate"], result["ours_map_faces_final"]),
             "| manifold3d union | %.0f | %d |" % (result["manifold3d_median_ms_per_keyframe"],
                                                 result["manifold3d_final_faces"]),
             "| manifold3d union + simplify(%g) | %.0f | %d |" % (args.tolerance,
                                                                 result["manifold3d_simplify_median_ms_per_keyframe"],
                                                                 result["manifold3d_simplify_final_faces"]),
             "",
             "frames %d, keyframes %d, failed unions %d; ours per keyframe: median %.0f ms in the first half of the "
             "keyframes, %.0f ms in the second; map faces after 20 frames %d, at the end %d" % (
                 result["frames"], result["keyframes"], result["failed_unions"],
                 result["ours_median_ms_keyframes_first_half"], result["ours_median_ms_keyframes_second_half"],
                 result["ours_map_faces_after_20"], result["ours_map_faces_final"]),
             "",
             "every frame a view (--keyframe-distance 0 --keyframe-angle 0): %d frames, %d unioned, %d failed; "
             "union + simplification per frame: median %.0f ms, frames 20-50 %.0f ms, 150-200 %.0f ms (%.2fx); "
             "all of integrate() per frame: median %.0f ms; map faces after 20 frames %d, at the end %d (%.2fx)" % (
                 result["every_frame"]["frames"], result["every_frame"]["unions"],
                 result["every_frame"]["failed_unions"], result["every_frame"]["median_ms_per_frame"],
                 result["every_frame"]["median_ms_frames_20_50"], result["every_frame"]["median_ms_frames_150_200"],
                 result["every_frame"]["late_over_early"], result["every_frame"]["median_ms_per_frame_whole_integrate"],
                 result["every_frame"]["map_faces_after_20"],
                 result["every_frame"]["map_faces_final"],
                 result["every_frame"]["map_faces_final"] / max(1, result["every_frame"]["map_faces_after_20"])),
             "",
             "growth from 20 frames to the end: map faces %.2fx; surface seen (valid depth points, voxels "
             "of 5 cm) %.2fx, of 2 cm %.2fx" % (
                 result["ours_map_faces_growth"], result["observed_surface_growth_5cm"],
                 result["observed_voxels_2cm_final"] / max(1, result["observed_voxels_2cm_after_20"]))]
    table += ["", "| face type | faces after 20 frames | at the end | growth | area after 20 (m^2) | at the end |"
              " growth |", "|---|---:|---:|---:|---:|---:|---:|"]
    for name in FACE_TYPE_NAMES:
        early_type, final_type = result["composition_after_20"][name], result["composition_final"][name]
        table.append("| %s | %d | %d | %.2fx | %.2f | %.2f | %.2fx |" % (
            name, early_type["faces"], final_type["faces"], final_type["faces"] / max(1, early_type["faces"]),
            early_type["area_m2"], final_type["area_m2"],
            final_type["area_m2"] / max(1e-12, early_type["area_m2"])))
    table += ["", "map faces per m^2 of obstacle surface: %.0f after 20 frames, %.0f at the end" % (
        result["faces_per_obstacle_m2_after_20"], result["faces_per_obstacle_m2_final"])]
    faces_of = lambda composition: sum(t["faces"] for t in composition.values())
    shift0 = result["grid_shift_0"]
    table += ["", "with the block walls at multiples of the block size (--block-grid-shift 0): %d map faces (%d of "
              "them walls) at the end, %d after 20 frames, growth %.2fx; %d of %d frontier regions specks on observed "
              "surface" % (faces_of(shift0["final"]), shift0["final"]["block_wall"]["faces"],
                           faces_of(shift0["after_20"]), faces_of(shift0["final"]) / max(1, faces_of(shift0["after_20"])),
                           shift0["frontier_on_observed_surface"]["frontier_regions_on_observed_surface"],
                           shift0["frontier_on_observed_surface"]["frontier_regions"])]
    specks = result["frontier_on_observed_surface"]
    table += ["", "frontier at the end: %d regions, %d of them (%d faces) specks on observed surface (90%% of their "
              "area within 2 cm of the frames' depth points); %.2f of %.2f m^2 of frontier within 2 cm of them" % (
                  specks["frontier_regions"], specks["frontier_regions_on_observed_surface"],
                  specks["frontier_faces_in_them"], specks["frontier_m2_within_2cm_of_points"],
                  specks["frontier_m2"])]
    if "correlation_union_ms_intersection_vertices" in result:
        table += ["", "union time against the vertices the corefinement cuts: r = %.2f (against the scan's faces: "
                  "r = %.2f); per keyframe (median) %d such vertices, %d faces before re-simplification" % (
                      result["correlation_union_ms_intersection_vertices"], result["correlation_union_ms_scan_faces"],
                      result["ours_median_intersection_vertices_per_keyframe"],
                      result["ours_unsimplified_faces_per_keyframe"])]
    table += ["", "re-simplification (the run saving the scans, --measure-simplification): %.2f of %.1f m^2 of the "
              "unions' obstacle surface moved farther than the tolerance (%.2f%%), at most %.1f mm" % (
                  result["simplification_beyond_tolerance_m2"], result["simplification_measured_m2"],
                  100 * result["simplification_beyond_tolerance_m2"] / max(1e-12, result["simplification_measured_m2"]),
                  1000 * result["simplification_max_m"])]
    with open(os.path.join(args.out, "results.md"), "w") as f:
        f.write("\n".join(table) + "\n")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    index = [f["frame"] for f in ours]
    top.plot(index, [f["map_faces"] for f in ours], label="ours: map faces")
    top.plot([f["frame"] for f in every],
             [f["map_faces"] for f in every], ":", label="ours, every frame a view: map faces")
    key_index = [f["frame"] for f in keyframes]
    if len(peer_plain) == len(key_index):
        top.plot(key_index, [r["faces"] for r in peer_plain], "o-", label="manifold3d: map faces")
        top.plot(key_index, [r["faces"] for r in peer_simpl], "s-", label="manifold3d + simplify: map faces")
    top.set_ylabel("faces")
    top.legend()
    bottom.plot(index, per_frame, label="ours: union + simplify (ms)")
    bottom.plot([f["frame"] for f in every], every_ms, ":", label="ours, every frame a view (ms)")
    if len(peer_plain) == len(key_index):
        bottom.plot(key_index, [r["ms"] for r in peer_plain], "o", label="manifold3d union (ms)")
    bottom.set_xlabel("frame")
    bottom.set_ylabel("ms")
    bottom.legend()
    fig.tight_layout()
    plot_path = os.path.join(args.out, "map_bench.png")
    fig.savefig(plot_path, dpi=90)
    print(json.dumps({k: v for k, v in result.items() if k != "peer_rows"}, indent=1))
    print("\n".join(table))
    print("plot: " + plot_path)


if __name__ == "__main__":
    main()
