"""Procedural indoor scenes for the simulator: rooms joined by doors, or a corridor with rooms on
both sides, with furniture and pillars; walls 10 cm thick, 2.5 m high, no ceiling (as the
building meshes in ../shared/data/scenes: the simulator adds the floor). Seeded: the same seed
gives the same scene. Written as binary PLY (metres, z up), with a JSON beside it giving a start
pose in free space and exploration bounds.
"""
import json
import random

import numpy as np

WALL_HEIGHT = 2.5   # metres
WALL_THICKNESS = 0.1
DOOR_WIDTH = 0.9
DOOR_HEIGHT = 2.05


class Scene(object):
    """Axis-aligned boxes (walls, furniture) and vertical prisms (pillars), as triangles."""

    def __init__(self):
        self.vertices = []
        self.triangles = []
        self.boxes = []  # (lo, hi) of every solid, for clearance checks

    def box(self, lo, hi):
        lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
        if np.any(hi - lo <= 1e-6):
            return
        self.boxes.append((lo, hi))
        base = len(self.vertices)
        for i in range(8):
            self.vertices.append((hi[0] if i & 1 else lo[0], hi[1] if i & 2 else lo[1],
                                  hi[2] if i & 4 else lo[2]))
        for q in ((0, 4, 6, 2), (1, 3, 7, 5), (0, 1, 5, 4), (2, 6, 7, 3), (0, 2, 3, 1),
                  (4, 5, 7, 6)):
            self.triangles.append((base + q[0], base + q[1], base + q[2]))
            self.triangles.append((base + q[0], base + q[2], base + q[3]))

    def pillar(self, centre, radius, height, sides=8):
        """A vertical prism with `sides` sides, its bounding box kept for clearance."""
        cx, cy = centre
        base = len(self.vertices)
        for z in (0.0, height):
            for k in range(sides):
                a = 2.0 * np.pi * k / sides
                self.vertices.append((cx + radius * np.cos(a), cy + radius * np.sin(a), z))
        for k in range(sides):
            a, b = base + k, base + (k + 1) % sides
            self.triangles += [(a, b, b + sides), (a, b + sides, a + sides)]
        for k in range(1, sides - 1):
            self.triangles.append((base, base + k + 1, base + k))
            top = base + sides
            self.triangles.append((top, top + k, top + k + 1))
        self.boxes.append((np.array([cx - radius, cy - radius, 0.0]),
                           np.array([cx + radius, cy + radius, height])))

    def wall_x(self, x0, x1, y, doors=()):
        """A wall along x from x0 to x1 at y, with doors (their centres' x) through it."""
        self._wall(x0, x1, doors, lambda a, b, z0, z1: self.box(
            (a, y - WALL_THICKNESS / 2, z0), (b, y + WALL_THICKNESS / 2, z1)))

    def wall_y(self, y0, y1, x, doors=()):
        self._wall(y0, y1, doors, lambda a, b, z0, z1: self.box(
            (x - WALL_THICKNESS / 2, a, z0), (x + WALL_THICKNESS / 2, b, z1)))

    def _wall(self, a0, a1, doors, piece):
        cuts = sorted(doors)
        start = a0
        for centre in cuts:
            lo, hi = centre - DOOR_WIDTH / 2, centre + DOOR_WIDTH / 2
            piece(start, lo, 0.0, WALL_HEIGHT)
            piece(lo, hi, DOOR_HEIGHT, WALL_HEIGHT)  # the lintel
            start = hi
        piece(start, a1, 0.0, WALL_HEIGHT)

    def clearance(self, point):
        """Metres from `point` to the nearest solid (boxes' distance; pillars by their boxes)."""
        p = np.asarray(point, dtype=float)
        best = np.inf
        for lo, hi in self.boxes:
            d = np.maximum(np.maximum(lo - p, 0.0), p - hi)
            best = min(best, float(np.linalg.norm(d)))
        return best

    def write_ply(self, path):
        with open(path, "wb") as stream:
            stream.write(("ply\nformat binary_little_endian 1.0\n"
                          "comment polyhedral_exploration procedural scene (metres, z up)\n"
                          "element vertex %d\nproperty float x\nproperty float y\n"
                          "property float z\nelement face %d\n"
                          "property list uchar int vertex_indices\nend_header\n"
                          % (len(self.vertices), len(self.triangles))).encode())
            stream.write(np.asarray(self.vertices, dtype="<f4").tobytes())
            faces = np.zeros(len(self.triangles), dtype=[("n", "u1"), ("v", "<i4", 3)])
            faces["n"] = 3
            faces["v"] = np.asarray(self.triangles, dtype="<i4")
            stream.write(faces.tobytes())


def _furnish(scene, rng, x0, y0, x1, y1, keep_clear):
    """A few tables, cabinets and a pillar in a room, off its centre and its doors' paths."""
    for _ in range(rng.randint(1, 3)):
        for _ in range(20):  # a free spot
            w, d = rng.uniform(0.5, 1.4), rng.uniform(0.4, 0.9)
            h = rng.choice([0.75, 0.75, 1.2, 1.8])
            cx, cy = rng.uniform(x0 + 0.3 + w / 2, x1 - 0.3 - w / 2), \
                rng.uniform(y0 + 0.3 + d / 2, y1 - 0.3 - d / 2)
            lo, hi = np.array([cx - w / 2, cy - d / 2, 0.0]), np.array([cx + w / 2, cy + d / 2, h])
            if all(np.linalg.norm(np.maximum(np.maximum(lo[:2] - p, 0), p - hi[:2])) > 0.9
                   for p in keep_clear):
                scene.box(lo, hi)
                break
    if rng.random() < 0.35 and x1 - x0 > 3.0 and y1 - y0 > 3.0:
        cx, cy = rng.uniform(x0 + 0.8, x1 - 0.8), rng.uniform(y0 + 0.8, y1 - 0.8)
        if all(np.linalg.norm(np.array([cx, cy]) - p) > 1.2 for p in keep_clear):
            scene.pillar((cx, cy), 0.2, WALL_HEIGHT)


def rooms_scene(columns, rows, seed):
    """A grid of columns x rows rooms (3 to 5 m a side), every one reachable through doors (a
    random spanning tree of the grid and a few more doors)."""
    rng = random.Random(seed)
    xs = np.cumsum([0.0] + [rng.uniform(3.0, 5.0) for _ in range(columns)])
    ys = np.cumsum([0.0] + [rng.uniform(3.0, 5.0) for _ in range(rows)])
    cells = [(i, j) for i in range(columns) for j in range(rows)]
    # Doors: a random spanning tree (every room reachable), then a few extra.
    joined, doors = {(0, 0)}, set()
    frontier = [((0, 0), n) for n in ((1, 0), (0, 1))]
    while len(joined) < len(cells):
        a, b = frontier.pop(rng.randrange(len(frontier)))
        if b in joined or not (0 <= b[0] < columns and 0 <= b[1] < rows):
            continue
        joined.add(b)
        doors.add((min(a, b), max(a, b)))
        frontier += [(b, (b[0] + di, b[1] + dj)) for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))]
    for _ in range(max(0, (columns * rows) // 3)):
        i, j = rng.randrange(columns), rng.randrange(rows)
        n = (i + 1, j) if rng.random() < 0.5 else (i, j + 1)
        if n[0] < columns and n[1] < rows:
            doors.add(((i, j), n))
    scene = Scene()
    door_points = []
    # Walls along x (between rows j-1 and j, and the outer ones), then along y.
    for j in range(rows + 1):
        for i in range(columns):
            centres = []
            if 0 < j < rows and ((i, j - 1), (i, j)) in doors:
                centres.append(rng.uniform(xs[i] + 0.8, xs[i + 1] - 0.8))
                door_points.append(np.array([centres[-1], ys[j]]))
            scene.wall_x(xs[i] - WALL_THICKNESS / 2, xs[i + 1] + WALL_THICKNESS / 2, ys[j],
                         centres)
    for i in range(columns + 1):
        for j in range(rows):
            centres = []
            if 0 < i < columns and ((i - 1, j), (i, j)) in doors:
                centres.append(rng.uniform(ys[j] + 0.8, ys[j + 1] - 0.8))
                door_points.append(np.array([xs[i], centres[-1]]))
            scene.wall_y(ys[j] + WALL_THICKNESS / 2, ys[j + 1] - WALL_THICKNESS / 2, xs[i],
                         centres)
    centres = [np.array([(xs[i] + xs[i + 1]) / 2, (ys[j] + ys[j + 1]) / 2]) for i, j in cells]
    for (i, j), centre in zip(cells, centres):
        _furnish(scene, rng, xs[i], ys[j], xs[i + 1], ys[j + 1], door_points + [centre])
    start = [float(centres[0][0]), float(centres[0][1]), 1.0, 0.0]
    bounds = [float(xs[0]), float(ys[0]), 0.0, float(xs[-1]), float(ys[-1]), WALL_HEIGHT]
    return scene, start, bounds


def corridor_scene(side_rooms, seed):
    """A corridor (1.6 to 2 m wide) with side_rooms rooms on each side, each with a door."""
    rng = random.Random(seed)
    width = rng.uniform(1.6, 2.0)
    lengths = [rng.uniform(3.0, 4.5) for _ in range(side_rooms)]
    xs = np.cumsum([0.0] + lengths)
    depth = [rng.uniform(3.0, 4.0), rng.uniform(3.0, 4.0)]  # rooms below and above the corridor
    y_corridor = (0.0, width)
    scene = Scene()
    door_points = []
    for side, (y_wall, y_outer) in enumerate(((y_corridor[0], -depth[0]),
                                               (y_corridor[1], width + depth[1]))):
        for i in range(side_rooms):
            centre = rng.uniform(xs[i] + 0.8, xs[i + 1] - 0.8)
            door_points.append(np.array([centre, y_wall]))
            scene.wall_x(xs[i] - WALL_THICKNESS / 2, xs[i + 1] + WALL_THICKNESS / 2, y_wall,
                         [centre])
            scene.wall_x(xs[i] - WALL_THICKNESS / 2, xs[i + 1] + WALL_THICKNESS / 2, y_outer)
        lo, hi = sorted((y_wall, y_outer))
        for i in range(side_rooms + 1):
            scene.wall_y(lo + WALL_THICKNESS / 2, hi - WALL_THICKNESS / 2, xs[i])
    scene.wall_y(y_corridor[0] + WALL_THICKNESS / 2, y_corridor[1] - WALL_THICKNESS / 2, xs[0])
    scene.wall_y(y_corridor[0] + WALL_THICKNESS / 2, y_corridor[1] - WALL_THICKNESS / 2, xs[-1])
    centres = []
    for i in range(side_rooms):
        for lo, hi in ((-depth[0], 0.0), (width, width + depth[1])):
            centre = np.array([(xs[i] + xs[i + 1]) / 2, (lo + hi) / 2])
            centres.append(centre)
            _furnish(scene, rng, xs[i], lo, xs[i + 1], hi, door_points + [centre])
    start = [float(xs[0] + 1.0), float(width / 2), 1.0, 0.0]
    bounds = [float(xs[0]), float(-depth[0]), 0.0, float(xs[-1]), float(width + depth[1]),
              WALL_HEIGHT]
    return scene, start, bounds


def make_scene(layout, size, seed):
    """(scene, start [x y z yaw_deg], bounds [xmin ymin zmin xmax ymax zmax]) of a layout."""
    if layout == "rooms":
        columns, rows = size
        scene, start, bounds = rooms_scene(columns, rows, seed)
    elif layout == "corridor":
        scene, start, bounds = corridor_scene(size[0], seed)
    else:
        raise ValueError("unknown layout '%s'; allowed: rooms, corridor" % layout)
    if scene.clearance(start[:3]) < 0.5:
        raise RuntimeError("the start %s lies within 0.5 m of the scene" % (start,))
    return scene, start, bounds


def write_scene(scene, start, bounds, ply_path, seed, layout):
    scene.write_ply(ply_path)
    info = {"scene": ply_path, "layout": layout, "seed": seed, "start": start, "bounds": bounds,
            "triangles": len(scene.triangles)}
    with open(ply_path[:-4] + ".json" if ply_path.endswith(".ply") else ply_path + ".json",
              "w") as stream:
        json.dump(info, stream, indent=1)
    return info
