"""The completion ratio of a growing map against fixed ground-truth samples, over the time of an
exploration (ROS-free; evaluate_live runs it beside explore_sim.launch). Maps arrive faster than
they can be measured on a large scene, and the ground truth takes minutes to make there: a
backlog keeps at most one map each `period_s` simulated seconds and thins itself to every other
map when it grows too long, so that the curve spans the whole run however slow the measuring, and
the newest map is kept apart to be measured at the end."""
import bisect
import math

import numpy as np

from polyhedral_exploration.atomic_output import atomic_path
from polyhedral_exploration.evaluation import completion_ratio, triangle_areas


class MapBacklog(object):
    """The maps waiting to be measured: at most one each `period_s` simulated seconds. Past
    `max_backlog` it keeps every other one and doubles its period, so that the kept maps stay
    evenly spread over the run; the period is `period_s` again when the backlog has emptied. The
    newest map offered is kept apart for the end."""

    def __init__(self, period_s=10.0, max_backlog=32):
        if not (math.isfinite(period_s) and period_s >= 0.0):
            raise ValueError("period_s must be a number of seconds >= 0, not %r" % period_s)
        if max_backlog < 2:
            raise ValueError("max_backlog must be at least 2, not %r" % max_backlog)
        self.period_s = period_s
        self.max_backlog = max_backlog
        self._period_s = period_s  # doubled while the measuring is behind
        self.latest = None      # (time_s, map) newest offered, kept or not
        self._kept = []         # (time_s, map) in time order
        self._kept_s = -math.inf

    def offer(self, time_s, item):
        if self.latest is not None and time_s <= self.latest[0]:
            return
        self.latest = (time_s, item)
        if time_s >= self._kept_s + self._period_s:
            self._kept.append(self.latest)
            self._kept_s = time_s
            if len(self._kept) > self.max_backlog:
                self._kept = self._kept[::2]
                self._period_s = 2.0 * max(self._period_s, 1e-3)

    def __len__(self):
        return len(self._kept)

    def pop(self):
        """The oldest kept (time_s, map), or None."""
        if not self._kept:
            return None
        item = self._kept.pop(0)
        if not self._kept:
            self._period_s = self.period_s
        return item


class Timeline(object):
    """The rows of a run: per measured map its simulated time, the robot's path length then, the
    completion ratio at `threshold` metres and the map's obstacle area."""

    def __init__(self, observable, threshold=0.05):
        if len(observable) == 0:
            raise ValueError("the ground truth has no observable sample")
        if not (math.isfinite(threshold) and threshold > 0.0):
            raise ValueError("threshold must be a positive number of metres, not %r" % threshold)
        self.observable = observable
        self.threshold = threshold
        self.rows = []
        self._status = ([], [])  # the robot's (time_s, path_length_m), in time order

    def robot_status(self, time_s, path_length_m):
        """The robot's travelled path (metres) at a simulated time (seconds)."""
        times, lengths = self._status
        if times and time_s < times[-1]:
            return
        times.append(time_s)
        lengths.append(path_length_m)

    def path_length_at(self, time_s):
        times, lengths = self._status
        i = bisect.bisect_right(times, time_s)
        return lengths[i - 1] if i else 0.0

    def measured_s(self):
        """The simulated time of the last row (-inf before the first)."""
        return self.rows[-1]["sim_time_s"] if self.rows else -math.inf

    def measure(self, time_s, surface):
        """A row for the map's surface as of `time_s`: its obstacle triangles ((N, 3, 3) metres),
        or its surface points ((M, 3): an OcTree's occupied voxel centres, as evaluate_map
        --octomap measures them)."""
        row = {"sim_time_s": time_s, "path_length_m": self.path_length_at(time_s)}
        surface = np.asarray(surface, dtype=float)
        if surface.ndim == 2:
            row.update(completion_ratio=completion_ratio(None, self.observable, self.threshold,
                                                         map_points=surface),
                       obstacle_area_m2=0.0, surface_points=int(len(surface)))
        else:
            row.update(completion_ratio=completion_ratio(surface, self.observable, self.threshold),
                       obstacle_area_m2=float(triangle_areas(surface).sum()),
                       obstacle_faces=int(len(surface)))
        self.rows.append(row)
        return row

    def summary(self, ratios=(0.5, 0.9)):
        """The last row, and the first simulated time and path length at which each ratio was
        measured (None if never)."""
        reached = {}
        for ratio in ratios:
            first = next((r for r in self.rows if r["completion_ratio"] >= ratio), None)
            reached["%g" % ratio] = None if first is None else {
                "sim_time_s": first["sim_time_s"], "path_length_m": first["path_length_m"]}
        return {"threshold_m": self.threshold, "ground_truth_samples": int(len(self.observable)),
                "measurements": len(self.rows), "last": self.rows[-1] if self.rows else None,
                "reached": reached}


def plot_timeline(rows, path, title):
    """The completion ratio against simulated time and against path length, as a PNG."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    figure, axes = plt.subplots(1, 2, figsize=(9, 3.4), sharey=True)
    ratio = [r["completion_ratio"] for r in rows]
    for ax, key, label in zip(axes, ("sim_time_s", "path_length_m"),
                              ("simulated time (s)", "path length (m)")):
        ax.plot([r[key] for r in rows], ratio, marker=".")
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
        ax.set_ylim(0.0, 1.0)
    axes[0].set_ylabel("completion ratio")
    figure.suptitle(title)
    figure.tight_layout()
    with atomic_path(path) as temporary:
        figure.savefig(temporary, dpi=90, format="png")
    plt.close(figure)
