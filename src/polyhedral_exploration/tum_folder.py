"""A TUM RGB-D folder (depth.txt, groundtruth.txt, depth PNGs, rgb.txt and rgb PNGs if present).

Depth frames are associated with the ground-truth pose nearest in time, within 0.02 s (as the
benchmark's associate.py and the C++ readTumSequence); frames without one are skipped and counted.
"""
import bisect
import os

MAX_POSE_OFFSET_S = 0.02


def read_list(path):
    """(stamp, rest-of-line fields) for every non-comment line of a TUM list file."""
    entries = []
    with open(path) as stream:
        for line in stream:
            fields = line.split()
            if not fields or fields[0].startswith("#"):
                continue
            entries.append((float(fields[0]), fields[1:]))
    return entries


class TumFrame(object):
    def __init__(self, stamp, depth_path, pose, rgb_path=None):
        self.stamp = stamp            # depth timestamp, Unix seconds
        self.depth_path = depth_path  # absolute path of the 16-bit depth PNG (5000 counts per metre)
        self.pose = pose              # (tx, ty, tz, qx, qy, qz, qw): world <- optical frame
        self.rgb_path = rgb_path      # nearest RGB image within the tolerance, or None


def read_tum_folder(folder):
    """Returns (frames in time order, number of depth frames without a pose)."""
    depth = read_list(os.path.join(folder, "depth.txt"))
    truth = read_list(os.path.join(folder, "groundtruth.txt"))
    if not depth:
        raise ValueError("%s: depth.txt lists no frame" % folder)
    if not truth:
        raise ValueError("%s: groundtruth.txt lists no pose" % folder)
    truth_stamps = [t for t, _ in truth]
    rgb_path = os.path.join(folder, "rgb.txt")
    rgb = read_list(rgb_path) if os.path.exists(rgb_path) else []
    rgb_stamps = [t for t, _ in rgb]

    def nearest(stamps, t):
        i = bisect.bisect_left(stamps, t)
        best = None
        for j in (i - 1, i):
            if 0 <= j < len(stamps) and (best is None or abs(stamps[j] - t) < abs(stamps[best] - t)):
                best = j
        return best if best is not None and abs(stamps[best] - t) <= MAX_POSE_OFFSET_S else None

    frames, without_pose = [], 0
    for stamp, fields in depth:
        k = nearest(truth_stamps, stamp)
        if k is None:
            without_pose += 1
            continue
        pose = tuple(float(x) for x in truth[k][1][:7])
        r = nearest(rgb_stamps, stamp) if rgb else None
        frames.append(TumFrame(stamp, os.path.join(folder, fields[0]), pose,
                               os.path.join(folder, rgb[r][1][0]) if r is not None else None))
    return frames, without_pose
