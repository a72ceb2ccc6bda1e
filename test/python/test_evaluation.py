"""pytest: evaluate_map's figures on maps whose answers are known (a unit box's faces as the
ground truth): the map equal to it, missing one face, shifted by 3 and by 7 cm; its OctoMap reader
and voxel surface on trees written by hand; and its readers on bad files."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from polyhedral_exploration.evaluation import COVERED, MISSED, OCTOMAP_DEPTH, UNOBSERVABLE, \
    camera_coverage, distance_colours, frontier_area, read_ground_truth_samples, sample_states, \
    PlyError, evaluate, octomap_occupied_centres, read_ground_truth, read_map_obstacles, \
    read_octomap, read_octomap_obstacles, sample_triangles

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "scripts", "evaluate_map")


def box_triangles():
    """The 12 triangles of the unit cube's 6 faces, face by face (2 triangles each)."""
    c = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], dtype=float)
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    return np.array([[c[a], c[b], c[d]] for a, b, _, d in quads] +
                    [[c[b], c[e], c[d]] for _, b, e, d in quads])[np.argsort(
                        [i for i in range(6)] + [i for i in range(6)], kind="stable")]


@pytest.fixture(scope="module")
def truth():
    samples = sample_triangles(box_triangles(), 10000.0, seed=7)
    return samples, samples


def test_a_map_equal_to_the_ground_truth_is_complete_and_exact(truth):
    result = evaluate(box_triangles(), *truth)
    assert result["completion_ratio"] > 0.999
    assert result["accuracy_m"] < 0.01 and result["completion_m"] < 0.01
    assert result["map_obstacle_area_m2"] == pytest.approx(6.0)


def test_a_missing_face_is_its_share(truth):
    result = evaluate(box_triangles()[2:], *truth)  # without the first face (2 triangles)
    # The face's samples within 5 cm of its 4 neighbours stay covered: a 5 cm band.
    assert 1 - 1 / 6 - 0.01 <= result["completion_ratio"] <= 1 - 1 / 6 * 0.8 + 0.01


@pytest.mark.parametrize("shift,covered", [(0.03, True), (0.07, False)])
def test_a_shifted_map_is_within_or_beyond_the_threshold(truth, shift, covered):
    result = evaluate(box_triangles() + np.array([0.0, 0.0, shift]), *truth)
    # The top and bottom faces (a third of the area) lie `shift` off; the sides slide in place.
    assert shift / 3 - 0.005 <= result["accuracy_m"] <= shift / 3 + 0.01
    if covered:
        assert result["completion_ratio"] > 0.99
    else:
        assert result["completion_ratio"] == pytest.approx(2 / 3, abs=0.03)


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)
    return str(path)


def test_bad_plys_are_one_error_naming_the_file(tmp_path):
    header = (b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\n"
              b"property double y\nproperty double z\nelement face 1\n"
              b"property list uchar int vertex_indices\nproperty uchar type\nend_header\n")
    good = np.zeros(3, dtype="<f8").tobytes() * 3 + bytes([3]) + \
        np.array([0, 1, 2], dtype="<i4").tobytes() + bytes([0])
    assert len(read_map_obstacles(write(tmp_path / "ok.ply", header + good))) == 1
    cases = {
        "truncated": header + good[:-3],
        "index": header + good[:-13] + np.array([0, 1, 9], dtype="<i4").tobytes() + bytes([0]),
        "quad": header + good[:72] + bytes([4]) + good[73:],
        "format": header.replace(b"binary_little_endian", b"binary_big_endian") + good,
        "garbage": b"\x00" * 64,
    }
    for name, data in cases.items():
        path = write(tmp_path / (name + ".ply"), data)
        with pytest.raises(PlyError) as error:
            read_map_obstacles(path)
        assert path in str(error.value), name
    with pytest.raises(PlyError):
        read_ground_truth(write(tmp_path / "map_as_truth.ply", header + good))


def test_the_cli_reports_bad_input_in_one_line_and_exit_1(tmp_path):
    bad = write(tmp_path / "bad.ply", b"not a ply")
    run = subprocess.run([sys.executable, SCRIPT, "--map", bad, "--ground-truth", bad],
                         capture_output=True, text=True,
                         env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert run.returncode == 1
    assert run.stderr.strip().count("\n") == 0 and "bad.ply" in run.stderr
    tree = subprocess.run([sys.executable, SCRIPT, "--octomap", bad, "--ground-truth", bad],
                          capture_output=True, text=True,
                          env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert tree.returncode == 1 and tree.stderr.strip().count("\n") == 0
    assert "not an OctoMap" in tree.stderr
    usage = subprocess.run([sys.executable, SCRIPT, "--map", bad, "--ground-truth", bad,
                            "--threshold", "nan"], capture_output=True, text=True,
                           env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert usage.returncode == 2


def octomap_bt(leaves, resolution=0.05):
    """An OctoMap binary tree (.bt) of finest-level leaves {child index at the last level: 1 free,
    2 occupied}, all in the finest node whose lowest corner is the world origin."""
    # The path from the root to that node: child 7 (x, y, z >= 0) first, then child 0.
    nodes = [3 << 14] + [3] * (OCTOMAP_DEPTH - 2)
    nodes.append(sum(code << (2 * child) for child, code in leaves.items()))
    data = b"".join(int(n).to_bytes(2, "little") for n in nodes)
    return (b"# Octomap OcTree binary file\nid OcTree\nsize %d\nres %g\ndata\n"
            % (len(nodes) + len(leaves), resolution)) + data


def test_an_octomap_trees_leaves_and_voxel_centres_are_read_exactly(tmp_path):
    # Voxels 0 and 1 (x and x + 5 cm) occupied, voxel 2 (y + 5 cm) free.
    path = write(tmp_path / "two.bt", octomap_bt({0: 2, 1: 2, 2: 1}))
    keys, sizes, occupied, resolution = read_octomap(path)
    origin = 1 << (OCTOMAP_DEPTH - 1)
    assert resolution == pytest.approx(0.05) and list(sizes) == [1, 1, 1]
    assert sorted(map(tuple, keys[occupied].tolist())) == \
        [(origin, origin, origin), (origin + 1, origin, origin)]
    assert keys[~occupied].tolist() == [[origin, origin + 1, origin]]
    centres = read_octomap_obstacles(path)
    assert np.allclose(sorted(centres.tolist()), [(0.025, 0.025, 0.025), (0.075, 0.025, 0.025)])
    # A pruned leaf (one level up, 10 cm) counts as its 8 finest voxels.
    pruned = octomap_occupied_centres(np.array([[origin, origin, origin]]), np.array([2]),
                                      np.array([True]), 0.05)
    assert len(pruned) == 8 and np.allclose(pruned.mean(0), (0.05, 0.05, 0.05))


def test_a_voxel_map_of_a_surface_is_complete_and_accurate_within_half_a_voxel():
    # The plane z = 0.01 over 1 x 1 m, in the 5 cm voxels that hold it.
    truth = np.stack(np.meshgrid(np.linspace(0, 1, 101), np.linspace(0, 1, 101), [0.01],
                                 indexing="ij"), axis=-1).reshape(-1, 3)
    origin = 1 << (OCTOMAP_DEPTH - 1)
    keys = np.array([[origin + i, origin + j, origin] for i in range(20) for j in range(20)])
    centres = octomap_occupied_centres(keys, np.ones(len(keys), dtype=np.int64),
                                       np.ones(len(keys), dtype=bool), 0.05)
    result = evaluate(None, truth, truth, map_points=centres)
    assert result["completion_ratio"] == 1.0
    assert result["accuracy_m"] == pytest.approx(0.015, abs=0.002)  # the centres at z = 0.025


def test_bad_octomap_trees_are_one_error_naming_the_file(tmp_path):
    good = octomap_bt({0: 2})
    cases = {"truncated": good[:-3], "trailing": good + b"\0\0", "header": good.replace(b"binary", b"text"),
             "resolution": good.replace(b"res 0.05", b"res -1"), "empty": b"",
             "color": good.replace(b"id OcTree", b"id ColorOcTree")}
    for name, data in cases.items():
        path = write(tmp_path / (name + ".bt"), data)
        with pytest.raises(PlyError) as error:
            read_octomap(path)
        assert path in str(error.value), name


def test_each_sample_is_covered_missed_or_unobservable_and_faces_carry_their_distance(truth):
    samples, _ = truth
    triangles = box_triangles()
    observable = samples[:, 2] > 1e-9  # the bottom face (z = 0) is not observable
    without_top = triangles[[i for i in range(12) if not np.all(triangles[i][:, 2] == 1.0)]]
    states, distances = sample_states(without_top + [0.0, 0.0, 0.01], samples, observable)
    top = samples[:, 2] > 1.0 - 1e-9
    inner = np.all((samples[:, :2] > 0.06) & (samples[:, :2] < 0.94), axis=1)  # > 5 cm from sides
    assert np.all(states[~observable] == UNOBSERVABLE)
    assert np.all(states[top & inner] == MISSED) and (top & inner).any()
    assert np.all(states[observable & ~top] == COVERED)
    assert len(distances) == len(without_top) and np.all(distances < 0.02)
    colours = distance_colours([0.0, 0.025, 0.05, 1.0], 0.05)
    assert np.allclose(colours[0], (0.1, 0.3, 1.0)) and np.allclose(colours[2], colours[3])
    assert np.all((colours >= 0) & (colours <= 1))


def test_the_frontier_area_counts_frontier_faces_inside_the_bounds():
    triangles = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]] * 5, dtype=float) + \
        np.array([0.0, 0.0, 0.0, 0.0, 5.0])[:, None, None]  # the last one 5 m away in x, y, z
    types = np.array([0, 1, 2, 4, 3])  # obstacle, far, side, block wall, occlusion
    assert frontier_area(triangles, types) == pytest.approx(1.5)
    assert frontier_area(triangles, types, np.array([-1, -1, -1, 2, 2, 2.0])) == \
        pytest.approx(1.0)


def ascii_mesh_ply(path, triangles, types=None):
    """An ASCII PLY of triangles (a scene mesh; with types, a typed map)."""
    vertices = np.asarray(triangles, dtype=float).reshape(-1, 3)
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex %d\nproperty double x\nproperty double y\n"
                "property double z\nelement face %d\nproperty list uchar int vertex_indices\n"
                % (len(vertices), len(triangles)))
        f.write("property uchar type\nend_header\n" if types is not None else "end_header\n")
        for v in vertices:
            f.write("%.6f %.6f %.6f\n" % tuple(v))
        for i in range(len(triangles)):
            f.write("3 %d %d %d%s\n" % (3 * i, 3 * i + 1, 3 * i + 2,
                                          "" if types is None else " %d" % types[i]))
    return str(path)


def test_the_cli_culls_a_scene_to_a_trajectorys_views_and_refuses_a_bad_one(tmp_path):
    # A 4 x 4 x 3 m box room (centred at 0, 0, 1.5), its faces as the map, seen from one pose at
    # its centre looking along +x: only what that view saw is ground truth, all of it covered.
    room = (box_triangles() - 0.5) * [4.0, 4.0, 3.0] + [0.0, 0.0, 1.5]
    scene = ascii_mesh_ply(tmp_path / "room.ply", room)
    map_path = ascii_mesh_ply(tmp_path / "map.ply", room, [0] * len(room))
    trajectory = tmp_path / "trajectory.txt"
    # Optical frame looking along world +x: z forward = x, x right = -y, y down = -z.
    trajectory.write_text("1.0 0 0 1.5 -0.5 0.5 -0.5 0.5\n")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    base = [sys.executable, SCRIPT, "--map", map_path, "--scene", scene, "--bounds", "-2", "-2",
            "0", "2", "2", "3"]
    run = subprocess.run(base + ["--trajectory", str(trajectory), "--output",
                                 str(tmp_path / "eval.json")], capture_output=True, text=True,
                         env=env)
    assert run.returncode == 0, run.stderr
    result = json.load(open(tmp_path / "eval.json"))
    truth, observable = read_ground_truth_samples(str(tmp_path / "eval_ground_truth.ply"))
    seen = truth[observable]
    assert result["completion_ratio"] > 0.99 and len(seen) > 100
    assert np.all(seen[:, 0] > 0.0), "only what lies ahead of the camera"
    trajectory.write_text("1.0 0 0 nan -0.5 0.5 -0.5 0.5\n")
    bad = subprocess.run(base + ["--trajectory", str(trajectory)], capture_output=True,
                         text=True, env=env)
    assert bad.returncode == 1 and bad.stderr.strip().count("\n") == 0, bad.stderr
    assert "trajectory.txt" in bad.stderr


def heldout_ply(path, points, states):
    """heldout_eval's --points PLY, written by hand (binary, 13 bytes a point)."""
    record = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("state", "u1")])
    body = np.zeros(len(points), dtype=record)
    body["x"], body["y"], body["z"] = np.asarray(points, dtype=float).T
    body["state"] = states
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\n"
              "property float y\nproperty float z\nproperty uchar state\nend_header\n"
              % len(points)).encode()
    return write(path, header + body.tobytes())


def test_the_cli_shows_held_out_points_and_refuses_bad_ones(tmp_path):
    map_path = ascii_mesh_ply(tmp_path / "map.ply", box_triangles(), [0] * 12)
    points = heldout_ply(tmp_path / "points.ply", [[0.5, 0.5, 0.0]] * 6 + [[0.5, 0.5, 0.5]] * 3 +
                         [[2.0, 2.0, 2.0]], [0] * 6 + [1] * 3 + [2])
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    run = subprocess.run([sys.executable, SCRIPT, "--map", map_path, "--heldout", points,
                          "--output", str(tmp_path / "heldout.json")], capture_output=True,
                         text=True, env=env)
    assert run.returncode == 0, run.stderr
    result = json.load(open(tmp_path / "heldout.json"))
    assert result["points"] == 10
    assert result["near_share"] == pytest.approx(0.6)
    assert result["contradicted_share"] == pytest.approx(0.3)
    bad = heldout_ply(tmp_path / "bad.ply", [[0, 0, 0]], [7])
    refused = subprocess.run([sys.executable, SCRIPT, "--map", map_path, "--heldout", bad],
                             capture_output=True, text=True, env=env)
    assert refused.returncode == 1 and refused.stderr.strip().count("\n") == 0, refused.stderr
    assert "bad.ply" in refused.stderr and "state" in refused.stderr


def trajectory_samples_ply(path, first_seen_s):
    """observable_surface --trajectory's PLY, written by hand (binary, 17 bytes a sample)."""
    record = np.dtype([("x", "<f4"), ("y", "<f4"), ("z", "<f4"), ("observable", "u1"),
                       ("first_seen_s", "<f4")])
    body = np.zeros(len(first_seen_s), dtype=record)
    body["first_seen_s"] = first_seen_s
    body["observable"] = np.isfinite(first_seen_s)
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\n"
              "property float y\nproperty float z\nproperty uchar observable\n"
              "property float first_seen_s\nend_header\n" % len(first_seen_s)).encode()
    return write(path, header + body.tobytes())


def test_camera_coverage_is_the_share_seen_and_when_a_share_was_first_seen(tmp_path):
    # Ten observable samples, first seen at 1..9 s and never; one more, seen, not observable.
    path = trajectory_samples_ply(tmp_path / "seen.ply", [5, 1, 2, 3, 4, float("nan"), 6, 7, 8,
                                                          9, 0.5])
    observable = np.array([True] * 10 + [False])
    assert camera_coverage(path, observable) == (pytest.approx(0.9), 9.0)
    assert camera_coverage(path, observable, share=0.5) == (pytest.approx(0.9), 5.0)
    assert camera_coverage(path, observable, share=0.95)[1] is None
    assert camera_coverage(path, observable, share=0.0)[1] == 1.0  # the first sample seen
    with pytest.raises(PlyError):
        camera_coverage(path, observable[:-1])  # not the same samples
