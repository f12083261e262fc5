"""Benchmark: chained Hover-follow trajectories against stopping at every waypoint.

For each of the paper's 13 objects, two Hover-follow paths are planned with the default
limits and the 3 mm deviation bound:

- grasp: from the Left arm's home pose to Δh above a grasping point on the object's
  skeleton P^O. The skeleton is synthetic (no perception here): the object lies with its
  first part along the Spiral template inside the box and its rest draped over the +x wall
  onto the table, bending gently sideways;
- place: from above the end of the placed part, along the template P* to the next p^L.

Printed per path: waypoint segments, the chained duration, the duration of the same path
with a stop at every waypoint, their ratio, the planning time per segment, and the bound on
the deviation from the waypoint polyline. The planning time is the wall-clock time of a whole
``through_waypoints`` call (deviation checks, re-planning rounds and the Trajectory included)
divided by the path's segment count, in this one process pinned to one core; the median and
the best of REPEATS calls are printed, and the median CPU time of the process per segment
(the figure other processes' load on the same core cannot inflate).

Run: ``python bench/trajectory.py`` (it pins itself to core 0, like ``taskset -c 0``)
"""

from __future__ import annotations

import math
import os
import statistics
import time

import numpy as np

from leobt.catalog import PAPER_BOXES, PAPER_OBJECTS, parse_box, parse_object
from leobt.geometry.template import capacity_m, spiral_template
from leobt.motion import MotionLimits, through_waypoints
from leobt.motion.follow import hover_follow_waypoints

HOVER_M = 0.05
HOME = np.array([-0.25, 0.0, 0.30, 0.0])
REPEATS = 7


def draped_skeleton(box, leo, inside_fraction: float = 0.4, points: int = 120) -> np.ndarray:
    """A skeleton P^O: the first part along the Spiral's first segment inside the box, then
    up over the +x rim and down onto the table, curving sideways."""
    d = leo.width_m
    s = np.linspace(0.0, leo.length_m, points)
    inside = inside_fraction * leo.length_m
    x0 = -box.length_m / 2 + box.width_m / 2
    x = x0 + s
    y = -(box.width_m - d) / 2 + 0.25 * box.width_m * np.clip((s - inside) / leo.length_m, 0, None) ** 2 * 4
    wall = box.length_m / 2
    bump = np.exp(-(((x - wall) / 0.05) ** 2))
    z = d / 2 + (box.height_m + d / 2 - d / 2) * bump
    z = np.maximum(z, np.where(x < wall + d, d / 2, d / 2))
    return np.column_stack([x, y, z])


def tangent_yaw(curve: np.ndarray) -> np.ndarray:
    """θ along a curve: the tangent's direction; a parallel gripper grips alike at θ and θ + π,
    so θ is unwrapped with period π (no half-turns between neighbours)."""
    tangent = np.gradient(curve[:, :2], axis=0)
    theta = np.arctan2(tangent[:, 1], tangent[:, 0])
    return np.unwrap((theta + math.pi / 2) % math.pi - math.pi / 2, period=math.pi)


def measure(path: np.ndarray, limits: MotionLimits) -> tuple[float, float, float, float, float, float]:
    """Chained duration, stop-at-every-waypoint duration, median and best wall-clock ms per
    segment, median CPU ms per segment, deviation bound."""
    times, cpu = [], []
    for _ in range(REPEATS):
        start, start_cpu = time.perf_counter(), time.process_time()
        chained = through_waypoints(path, limits)
        times.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
    stopped = through_waypoints(path, limits, stop_at_waypoints=True)
    segments = len(chained.segment_durations)
    per_segment = 1e3 / segments
    return chained.duration, stopped.duration, statistics.median(times) * per_segment, min(times) * per_segment, statistics.median(cpu) * per_segment, chained.max_deviation_m


def main() -> None:
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    limits = MotionLimits()
    rows = []
    for spec in PAPER_OBJECTS:
        leo = parse_object(spec)
        box = next((parse_box(b) for b in PAPER_BOXES if capacity_m(parse_box(b), leo.width_m) >= leo.length_m), None)
        if box is None:
            continue
        skeleton = draped_skeleton(box, leo)
        grasp_index = int(0.75 * (len(skeleton) - 1))
        grasp = hover_follow_waypoints(HOME, skeleton, grasp_index, HOVER_M, box, tangent_yaw(skeleton))
        template = spiral_template(box, leo)
        placed = int(0.4 * (template.count - 1))
        start = np.array([*template.points[placed - 5, :2], box.height_m + HOVER_M, 0.0])
        target = min(placed + template.count // 4, template.count - 1)
        place = hover_follow_waypoints(start, template.points, target, HOVER_M, box, tangent_yaw(template.points), entry_index=placed - 5)
        for name, path in (("grasp", grasp), ("place", place)):
            rows.append((spec, box.name, name, len(path) - 1, *measure(path, limits)))
    print(f"limits: v {limits.velocity}, a {limits.acceleration}, j {limits.jerk}; Δh {HOVER_M * 1e3:g} mm; bound 3 mm")
    print(f"{'object':<10} {'box':<11} {'path':<6} {'segs':>4} {'chained s':>9} {'stop s':>7} {'ratio':>6} {'ms/seg':>7} {'best':>6} {'cpu':>6} {'dev mm':>7}")
    for spec, box, name, segs, chained, stopped, ms, best, cpu, dev in rows:
        print(
            f"{spec:<10} {box:<11} {name:<6} {segs:>4} {chained:>9.2f} {stopped:>7.2f} {chained / stopped:>6.2f} "
            f"{ms:>7.3f} {best:>6.3f} {cpu:>6.3f} {dev * 1e3:>7.2f}"
        )
    total_chained = sum(r[4] for r in rows)
    total_stopped = sum(r[5] for r in rows)
    print(
        f"overall: ratio {total_chained / total_stopped:.2f} (worst {max(r[4] / r[5] for r in rows):.2f}), "
        f"median {statistics.median(r[6] for r in rows):.3f} ms/segment (worst path {max(r[6] for r in rows):.3f}; "
        f"best-of-{REPEATS} median {statistics.median(r[7] for r in rows):.3f}, CPU-time median "
        f"{statistics.median(r[8] for r in rows):.3f}), max deviation {max(r[9] for r in rows) * 1e3:.2f} mm"
    )


if __name__ == "__main__":
    main()
