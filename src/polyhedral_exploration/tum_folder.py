"""A TUM RGB-D folder (depth.txt, groundtruth.txt, depth PNGs, rgb.txt and rgb PNGs if present).

Depth frames are associated with the ground-truth pose nearest in time, within 0.02 s (as the
benchmark's associate.py and the C++ readTumSequence); frames without one are skipped and counted.
Every timestamp must be a finite positive number, every pose finite with a unit quaternion, every
image path relative and inside the folder: anything else is a ValueError naming the file and line.
"""
import bisect
import math
import os

MAX_POSE_OFFSET_S = 0.02


def _number(where, text):
    try:
        value = float(text)
    except ValueError:
        raise ValueError("%s: '%s' is not a number" % (where, text[:40])) from None
    if not math.isfinite(value):
        raise ValueError("%s: '%s' is not a finite number" % (where, text[:40]))
    return value


def _stamp(where, text):
    stamp = _number(where + ": timestamp", text)
    if not 0.0 < stamp <= 1e11:
        raise ValueError("%s: timestamp %s s; allowed: (0, 1e11] s" % (where, text[:40]))
    return stamp


def read_list(path, fields):
    """(stamp, the other fields) of every non-comment line of a TUM list file, each line with
    exactly `fields` fields."""
    entries = []
    with open(path) as stream:
        for number, line in enumerate(stream, 1):
            words = line.split()
            if not words or words[0].startswith("#"):
                continue
            where = "%s line %d" % (path, number)
            if len(words) != fields:
                raise ValueError("%s: %d fields, expected %d" % (where, len(words), fields))
            entries.append((_stamp(where, words[0]), words[1:], where))
    return entries


def _pose(where, words):
    tx, ty, tz, qx, qy, qz, qw = (_number(where, w) for w in words)
    norm = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    if abs(norm - 1.0) > 1e-3:
        raise ValueError("%s: the quaternion's norm is %g, not 1" % (where, norm))
    return (tx, ty, tz, qx / norm, qy / norm, qz / norm, qw / norm)


def _inside(folder, where, relative):
    parts = relative.split("/")
    if not relative or os.path.isabs(relative) or ".." in parts:
        raise ValueError("%s: '%s' is not a path inside the dataset folder" % (where, relative[:80]))
    return os.path.join(folder, relative)


class TumFrame(object):
    def __init__(self, stamp, depth_path, pose, rgb_path=None):
        self.stamp = stamp            # depth timestamp, Unix seconds
        self.depth_path = depth_path  # path of the 16-bit depth PNG (5000 counts per metre)
        self.pose = pose              # (tx, ty, tz, qx, qy, qz, qw): world <- optical frame
        self.rgb_path = rgb_path      # nearest RGB image within the tolerance, or None


def read_tum_folder(folder):
    """Returns (frames in time order, number of depth frames without a pose)."""
    depth = read_list(os.path.join(folder, "depth.txt"), 2)
    truth = sorted((stamp, _pose(where, words), where)
                   for stamp, words, where in read_list(os.path.join(folder, "groundtruth.txt"), 8))
    if not depth:
        raise ValueError("%s: depth.txt lists no frame" % folder)
    if not truth:
        raise ValueError("%s: groundtruth.txt lists no pose" % folder)
    truth_stamps = [t for t, _, _ in truth]
    rgb_path = os.path.join(folder, "rgb.txt")
    rgb = sorted(read_list(rgb_path, 2)) if os.path.exists(rgb_path) else []
    rgb_stamps = [t for t, _, _ in rgb]

    def nearest(stamps, t):
        i = bisect.bisect_left(stamps, t)
        best = None
        for j in (i - 1, i):
            if 0 <= j < len(stamps) and (best is None or abs(stamps[j] - t) < abs(stamps[best] - t)):
                best = j
        return best if best is not None and abs(stamps[best] - t) <= MAX_POSE_OFFSET_S else None

    frames, without_pose = [], 0
    for stamp, words, where in sorted(depth):
        depth_path = _inside(folder, where, words[0])
        k = nearest(truth_stamps, stamp)
        if k is None:
            without_pose += 1
            continue
        r = nearest(rgb_stamps, stamp) if rgb else None
        rgb_file = _inside(folder, rgb[r][2], rgb[r][1][0]) if r is not None else None
        frames.append(TumFrame(stamp, depth_path, truth[k][1], rgb_file))
    return frames, without_pose
