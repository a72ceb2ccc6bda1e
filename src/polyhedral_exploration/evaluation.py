"""A map measured against a scene's ground truth, with the definitions of NICE-SLAM's
eval_recon.py: the completion ratio is the share of the ground truth's observable surface samples
that lie within `threshold` (5 cm) of the map's obstacle faces, completion their mean distance to
them; accuracy is the mean (and 90th percentile) distance of samples of the map's obstacle faces to
the ground truth's surface samples. Distances to a surface are taken to dense samples of it (1 cm
apart by default), which overstates each by at most about half that spacing.

The ground truth is the samples PLY that `observable_surface` writes (float x y z, uchar
observable); the map is a typed polyhedron PLY as build_map, save_map and explore write it, or an
OctoMap binary tree (.bt, octomap_frames), whose surface samples are the centres of its occupied
voxels (a voxel's faces would lie up to a voxel from a surface on a voxel boundary, which the
noise spreads over the voxels on both sides of it).
"""
import math

import numpy as np
from scipy.spatial import cKDTree

OBSTACLE = 0  # the map PLY's face type of observed surface
FRONTIER_TYPES = (1, 3)  # its frontier types, first and last: far, side, occlusion

_PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2",
              "int16": "i2", "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4",
              "uint": "u4", "uint32": "u4", "float": "f4", "float32": "f4", "double": "f8",
              "float64": "f8"}


class PlyError(ValueError):
    pass


def _parse_header(data, path):
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise PlyError("%s: not a PLY file (no 'ply' ... 'end_header')" % path)
    body = data.index(b"\n", end) + 1
    fmt, elements = None, []
    for line in data[:end].decode("latin-1").splitlines():
        words = line.split()
        if not words or words[0] in ("ply", "comment", "obj_info"):
            continue
        if words[0] == "format":
            fmt = words[1] if len(words) > 1 else None
        elif words[0] == "element" and len(words) == 3:
            count = int(words[2])
            if count < 0:
                raise PlyError("%s: element %s has a negative count" % (path, words[1]))
            elements.append((words[1], count, []))
        elif words[0] == "property" and elements:
            if words[1] == "list" and len(words) == 5:
                elements[-1][2].append((words[4], (words[2], words[3])))
            elif len(words) == 3:
                elements[-1][2].append((words[2], words[1]))
            else:
                raise PlyError("%s: bad property line '%s'" % (path, line))
        else:
            raise PlyError("%s: unexpected header line '%s'" % (path, line))
    if fmt not in ("binary_little_endian", "ascii"):
        raise PlyError("%s: format %s is not read (binary_little_endian or ascii)" % (path, fmt))
    for _, _, props in elements:
        for _, kind in props:
            for k in (kind if isinstance(kind, tuple) else (kind,)):
                if k not in _PLY_TYPES:
                    raise PlyError("%s: unknown property type '%s'" % (path, k))
    return fmt, elements, body


def read_ply(path):
    """{element: {property: array}} of a PLY file; a list property of triangles comes as an (N, 3)
    array. Lists of other lengths, other formats and truncated files raise PlyError."""
    with open(path, "rb") as f:
        data = f.read()
    fmt, elements, offset = _parse_header(data, path)
    result = {}
    if fmt == "ascii":
        words = data[offset:].split()
        position = 0
        for name, count, props in elements:
            columns = {p: [] for p, _ in props}
            for _ in range(count):
                for prop, kind in props:
                    if isinstance(kind, tuple):
                        n = int(words[position])
                        if n != 3:
                            raise PlyError("%s: a %s list of %d entries (only triangles are read)"
                                           % (path, prop, n))
                        columns[prop].append([int(w) for w in words[position + 1:position + 4]])
                        position += 4
                    else:
                        columns[prop].append(float(words[position]))
                        position += 1
            result[name] = {p: np.array(v) for p, v in columns.items()}
        return result
    for name, count, props in elements:
        fields = []
        for prop, kind in props:
            if isinstance(kind, tuple):
                fields += [(prop + "__count", "<" + _PLY_TYPES[kind[0]]),
                           (prop, "<" + _PLY_TYPES[kind[1]], (3,))]
            else:
                fields.append((prop, "<" + _PLY_TYPES[kind]))
        dtype = np.dtype(fields)
        if offset + dtype.itemsize * count > len(data):
            raise PlyError("%s: truncated: %d %s records of %d bytes need more than the file's %d "
                           "bytes" % (path, count, name, dtype.itemsize, len(data)))
        records = np.frombuffer(data, dtype=dtype, count=count, offset=offset)
        for prop, kind in props:
            if isinstance(kind, tuple) and np.any(records[prop + "__count"] != 3):
                raise PlyError("%s: %s lists other than triangles (only triangles are read)"
                               % (path, prop))
        offset += dtype.itemsize * count
        result[name] = {p: np.array(records[p]) for p, _ in props}
    return result


def read_map_faces(path):
    """The map's triangles (N, 3, 3), metres, and their face types (N,) (the map PLY's types: 0
    obstacle, 1-3 frontier far, side and occlusion, 4 block wall)."""
    ply = read_ply(path)
    if "vertex" not in ply or "face" not in ply or "type" not in ply["face"]:
        raise PlyError("%s: not a typed polyhedron (vertices, and faces with a type)" % path)
    v = ply["vertex"]
    vertices = np.stack([v["x"], v["y"], v["z"]], axis=1).astype(float)
    faces = ply["face"]["vertex_indices"].astype(np.int64)
    if faces.size and (faces.min() < 0 or faces.max() >= len(vertices)):
        raise PlyError("%s: a face names a vertex the file does not have" % path)
    if not np.all(np.isfinite(vertices)):
        raise PlyError("%s: a vertex is not finite" % path)
    return vertices[faces].reshape(-1, 3, 3), np.asarray(ply["face"]["type"]).astype(int)


def read_map_obstacles(path):
    """The map's obstacle triangles as an (N, 3, 3) array of corners, metres."""
    triangles, types = read_map_faces(path)
    return triangles[types == OBSTACLE]


def frontier_area(triangles, types, bounds=None):
    """Square metres of frontier faces (types 1-3), those with their centroid inside `bounds`
    (xmin ymin zmin xmax ymax zmax) when given."""
    frontier = triangles[(types >= FRONTIER_TYPES[0]) & (types <= FRONTIER_TYPES[1])]
    if bounds is not None and len(frontier):
        centroids = frontier.mean(axis=1)
        inside = np.all((centroids >= bounds[:3]) & (centroids <= bounds[3:]), axis=1)
        frontier = frontier[inside]
    return float(triangle_areas(frontier).sum())


OCTOMAP_DEPTH = 16  # levels of an OctoMap OcTree: keys of 16 bits, centred on 2^15


def read_octomap(path):
    """The leaves of an OctoMap binary tree (.bt) as (keys, sizes, occupied, resolution): the
    finest-level key (N, 3) of each leaf's lowest corner, its edge in finest voxels (a power of
    two: pruned leaves are larger) and whether it is occupied; the voxel edge in metres."""
    with open(path, "rb") as f:
        data = f.read()
    start = data.find(b"\ndata\n")
    if not data.startswith(b"# Octomap OcTree binary file") or start < 0:
        raise PlyError("%s: not an OctoMap binary tree (.bt)" % path)
    header = dict(line.split(None, 1) for line in
                  data[:start].decode("latin-1").splitlines()[1:] if line and line[0] != "#")
    try:
        resolution = float(header["res"])
    except (KeyError, ValueError):
        raise PlyError("%s: no resolution ('res') in the header" % path)
    if header.get("id", "").strip() != "OcTree" or not (math.isfinite(resolution) and
                                                         resolution > 0):
        raise PlyError("%s: not an OcTree of a positive resolution" % path)
    body = np.frombuffer(data, dtype=np.uint8, offset=start + 6)
    keys, sizes, occupied = [], [], []
    stack = [((0, 0, 0), 1 << OCTOMAP_DEPTH)] if len(body) else []  # nodes to read, in order
    position = 0
    while stack:
        corner, size = stack.pop()
        if position + 2 > len(body):
            raise PlyError("%s: the tree's data ends early" % path)
        bits = int(body[position]) | (int(body[position + 1]) << 8)
        position += 2
        half = size // 2
        inner = []
        for child in range(8):
            code = (bits >> (2 * child)) & 3  # 1: free leaf, 2: occupied leaf, 3: inner node
            if code == 0:
                continue
            offset = (corner[0] + half * (child & 1), corner[1] + half * ((child >> 1) & 1),
                      corner[2] + half * ((child >> 2) & 1))
            if code == 3:
                if half == 1:
                    raise PlyError("%s: the tree is deeper than %d levels" % (path, OCTOMAP_DEPTH))
                inner.append((offset, half))
            else:
                keys.append(offset)
                sizes.append(half)
                occupied.append(code == 2)
        stack.extend(reversed(inner))  # children are read depth first, in child order
    if position != len(body):
        raise PlyError("%s: %d bytes after the tree's data" % (path, len(body) - position))
    return (np.array(keys, dtype=np.int64).reshape(-1, 3), np.array(sizes, dtype=np.int64),
            np.array(occupied, dtype=bool), resolution)


def octomap_occupied_centres(keys, sizes, occupied, resolution):
    """The centres (N, 3) of an OcTree's occupied voxels at its finest level, metres (a pruned
    leaf counts as its finest voxels). Every point of a voxel lies within half its diagonal (4.3
    cm at 5 cm) of its centre, so a voxel holding the surface is never farther than that."""
    finest = [np.zeros((0, 3), dtype=np.int64)]
    for key, size in zip(keys[occupied], sizes[occupied]):
        r = np.arange(size)
        grid = np.stack(np.meshgrid(r, r, r, indexing="ij"), axis=-1).reshape(-1, 3)
        finest.append(key + grid)
    voxels = np.concatenate(finest)
    return (voxels - (1 << (OCTOMAP_DEPTH - 1)) + 0.5) * resolution


def read_octomap_obstacles(path):
    """An OctoMap binary tree's occupied voxel centres (octomap_occupied_centres), metres."""
    return octomap_occupied_centres(*read_octomap(path))


def read_ground_truth(path):
    """The observable ground-truth samples (M, 3) of an observable_surface PLY, and all of them."""
    points, observable = read_ground_truth_samples(path)
    return points[observable], points


def read_ground_truth_samples(path):
    """All samples (M, 3) of an observable_surface PLY and whether each is observable (M,)."""
    v = read_ply(path).get("vertex", {})
    if not all(k in v for k in ("x", "y", "z", "observable")):
        raise PlyError("%s: not ground-truth samples (x y z observable)" % path)
    points = np.stack([v["x"], v["y"], v["z"]], axis=1).astype(float)
    return points, v["observable"] > 0


def camera_coverage(trajectory_samples, observable, share=0.9):
    """What the camera saw, whatever the map kept: of the `observable` samples (M,) of a ground
    truth, the share that an observable_surface --trajectory PLY of the same samples marks seen,
    and the time stamp (s) by which `share` of them was first seen (None: never)."""
    v = read_ply(trajectory_samples).get("vertex", {})
    if "first_seen_s" not in v or len(v["first_seen_s"]) != len(observable):
        raise PlyError("%s: not the same samples with first_seen_s (observable_surface "
                       "--trajectory)" % trajectory_samples)
    first = np.sort(np.asarray(v["first_seen_s"], dtype=float)[observable])  # NaN last
    if len(first) == 0:
        raise ValueError("no observable sample")
    seen = np.isfinite(first)
    rank = max(int(math.ceil(share * len(first))) - 1, 0)
    return float(np.mean(seen)), (float(first[rank]) if seen[rank] else None)


# The states of heldout_eval's --points PLY.
NEAR, CONTRADICTED, NEITHER = 0, 1, 2
HELDOUT_COLOURS = np.array([[0.1, 0.8, 0.1],   # near the map's surface: green
                            [0.95, 0.1, 0.1],  # deep in its free space: red
                            [0.5, 0.5, 0.5]])  # neither: grey


def read_heldout_points(path):
    """The tested points (M, 3) of a heldout_eval --points PLY and their states (M,) (NEAR,
    CONTRADICTED, NEITHER)."""
    v = read_ply(path).get("vertex", {})
    if not all(k in v for k in ("x", "y", "z", "state")):
        raise PlyError("%s: not heldout_eval points (x y z state)" % path)
    states = np.asarray(v["state"]).astype(np.uint8)
    if np.any(states > NEITHER):
        raise PlyError("%s: a state other than 0 near, 1 contradicted, 2 neither" % path)
    return np.stack([v["x"], v["y"], v["z"]], axis=1).astype(float), states


def heldout_figures(states):
    """The shares of heldout_eval's summary, from its points' states."""
    if len(states) == 0:
        raise ValueError("no held-out point")
    return {"points": int(len(states)), "near_share": float(np.mean(states == NEAR)),
            "contradicted_share": float(np.mean(states == CONTRADICTED))}


def triangle_areas(triangles):
    """The areas (square metres) of an (N, 3, 3) array of triangles."""
    if len(triangles) == 0:
        return np.zeros(0)
    return 0.5 * np.linalg.norm(np.cross(triangles[:, 1] - triangles[:, 0],
                                         triangles[:, 2] - triangles[:, 0]), axis=1)


def sample_triangles(triangles, per_m2, seed=1):
    """About per_m2 uniform samples a square metre over the triangles (at least one on each
    triangle larger than 1/per_m2), seeded."""
    if len(triangles) == 0:
        return np.zeros((0, 3))
    a, b, c = triangles[:, 0], triangles[:, 1], triangles[:, 2]
    areas = triangle_areas(triangles)
    rng = np.random.default_rng(seed)
    counts = np.floor(areas * per_m2 + rng.random(len(areas))).astype(np.int64)
    index = np.repeat(np.arange(len(triangles)), counts)
    u, w = rng.random(len(index)), rng.random(len(index))
    flip = u + w > 1.0
    u[flip], w[flip] = 1.0 - u[flip], 1.0 - w[flip]
    return a[index] + u[:, None] * (b - a)[index] + w[:, None] * (c - a)[index]


def _tree(points):
    """A k-d tree for nearest-sample queries. Surface samples lie on a few planes, and scipy's
    default tree (median splits, nodes shrunk to their points) answers the queries far from every
    sample (the surface a map missed) dozens of times slower than one with sliding-midpoint
    splits and unshrunk nodes."""
    return cKDTree(points, balanced_tree=False, compact_nodes=False)


def map_samples(map_triangles, map_per_m2=10000.0, seed=1, map_points=None):
    """A map's surface samples (M, 3): its obstacle triangles sampled map_per_m2 (seeded), or
    map_points themselves (an OcTree's occupied voxel centres)."""
    if map_points is not None:
        return np.asarray(map_points, dtype=float).reshape(-1, 3)
    return sample_triangles(map_triangles, map_per_m2, seed)


def evaluate(map_triangles, observable, all_samples, threshold=0.05, map_per_m2=10000.0,
             seed=1, map_points=None):
    """The figures of one map against its ground truth (a dict; distances in metres). The map is
    its obstacle triangles, sampled map_per_m2, or (map_points given, map_triangles None) its
    surface samples themselves, as an OcTree's occupied voxel centres."""
    result = {"threshold_m": threshold, "ground_truth_samples": int(len(observable))}
    samples = map_samples(map_triangles, map_per_m2, seed, map_points)
    if map_points is None:
        result["map_obstacle_area_m2"] = float(triangle_areas(map_triangles).sum())
    else:
        result["map_surface_points"] = int(len(samples))
    if len(observable) == 0:
        raise ValueError("the ground truth has no observable sample")
    if len(samples) == 0:
        result.update(completion_ratio=0.0, completion_m=math.inf, accuracy_m=math.inf,
                      accuracy_p90_m=math.inf)
        return result
    to_map, _ = _tree(samples).query(observable)
    to_truth, _ = _tree(all_samples).query(samples)
    result.update(completion_ratio=float(np.mean(to_map <= threshold)),
                  completion_m=float(np.mean(to_map)),
                  accuracy_m=float(np.mean(to_truth)),
                  accuracy_p90_m=float(np.percentile(to_truth, 90)))
    return result


def completion_ratio(map_triangles, observable, threshold=0.05, map_per_m2=10000.0, seed=1,
                     map_points=None):
    """evaluate()'s completion ratio alone, with the same samples: the queries stop at
    `threshold`, which makes it a few times cheaper (the live evaluation beside an exploration)."""
    if len(observable) == 0:
        raise ValueError("the ground truth has no observable sample")
    samples = map_samples(map_triangles, map_per_m2, seed, map_points)
    if len(samples) == 0:
        return 0.0
    to_map, _ = _tree(samples).query(observable, distance_upper_bound=threshold)
    return float(np.mean(np.isfinite(to_map)))


# What an evaluation shows of each ground-truth sample (evaluate_map --publish).
COVERED, MISSED, UNOBSERVABLE = 0, 1, 2


def sample_states(map_triangles, points, observable, threshold=0.05, map_per_m2=10000.0,
                  seed=1, map_points=None):
    """For every ground-truth sample (points (M, 3), observable (M,) bool): COVERED within
    `threshold` of the map's surface, MISSED, or UNOBSERVABLE; and for every map triangle, the
    distance (metres) of its centroid to the nearest ground-truth sample (none for map_points)."""
    samples = map_samples(map_triangles, map_per_m2, seed, map_points)
    states = np.full(len(points), UNOBSERVABLE, dtype=np.uint8)
    if len(samples):
        to_map, _ = _tree(samples).query(points[observable], distance_upper_bound=threshold)
        states[observable] = np.where(np.isfinite(to_map), COVERED, MISSED)
    else:
        states[observable] = MISSED
    face_distances = np.zeros(0)
    if map_triangles is not None and len(map_triangles) and len(points):
        face_distances, _ = _tree(points).query(map_triangles.mean(axis=1))
    return states, face_distances


def distance_colours(distances, scale):
    """RGB (N, 3) in [0, 1] for distances (metres): blue at 0 to yellow at `scale` and beyond."""
    t = np.clip(np.asarray(distances, dtype=float) / scale, 0.0, 1.0)[:, None]
    return (1.0 - t) * np.array([0.1, 0.3, 1.0]) + t * np.array([1.0, 0.9, 0.1])


STATE_COLOURS = np.array([[0.1, 0.8, 0.1],   # covered: green
                          [0.9, 0.1, 0.9],   # missed: magenta
                          [0.5, 0.5, 0.5]])  # unobservable: grey
