"""pytest: evaluate_map's figures on maps whose answers are known (a unit box's faces as the
ground truth): the map equal to it, missing one face, shifted by 3 and by 7 cm; and its PLY
reader on bad files."""
import os
import subprocess
import sys

import numpy as np
import pytest

from polyhedral_exploration.evaluation import PlyError, evaluate, read_ground_truth, \
    read_map_obstacles, sample_triangles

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
    usage = subprocess.run([sys.executable, SCRIPT, "--map", bad, "--ground-truth", bad,
                            "--threshold", "nan"], capture_output=True, text=True,
                           env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert usage.returncode == 2
