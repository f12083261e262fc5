"""What rises above the object: grippers pressing or holding it, seen from the top view.

The object lies on a support (the table, the box floor, an earlier pass inside the box, the
rim where it leaves the box), so its top is about d_O above that support. d_O is estimated from
the cloud itself: the median top of the occupied top-view cells (a gripper covers far fewer
cells than the object). Points higher than d_O plus a margin are not the object, unless their top-view cell is reached from the object's cells by
a climb no steeper than ``climb_slope_deg``: the object rises smoothly where it lies on the rim
or on earlier passes, while a gripper's palm stands above it behind a vertical step (the
palm's sides are vertical, so its cells jump from the object's top to the palm's top).
"""

from __future__ import annotations

import numpy as np
from leobt.perception.cells import Cells
from leobt.perception.config import PerceptionConfig


def object_height(cell_top: np.ndarray) -> float:
    """d_O as the top view shows it: the median top of the occupied cells (m)."""
    return float(np.median(cell_top))


def above_object(points: np.ndarray, config: PerceptionConfig, lying_top_m: float) -> np.ndarray:
    """(n,) True for the points that rise above the object (gripper bodies and fingers); d_O is
    estimated from the cells whose top is below ``lying_top_m`` (an object lying on the rim)."""
    if len(points) == 0:
        return np.zeros(0, dtype=bool)
    cells = Cells.of(points[:, :2], config.ceiling_cell_m)
    top = np.full(len(cells), -np.inf)
    np.maximum.at(top, cells.of_point, points[:, 2])
    lying = top[top <= lying_top_m]
    height = object_height(lying if len(lying) else top)
    margin = config.ceiling_margin_m + config.ceiling_margin_ratio * height
    low = points[:, 2] <= height + margin
    seed = np.ones(len(cells), dtype=bool)
    np.logical_and.at(seed, cells.of_point, low)  # a cell whose points are all below their ceiling
    if seed.all():
        return np.zeros(len(points), dtype=bool)
    # Neighbouring cells (8-connected) join when their tops differ by no more than a climb.
    step = config.ceiling_cell_m * np.tan(np.radians(config.climb_slope_deg))
    a, b = cells.neighbour_pairs()
    smooth = np.abs(top[a] - top[b]) <= step
    labels = cells.labels(a[smooth], b[smooth])
    reached = np.isin(labels, labels[seed])
    return ~low & ~reached[cells.of_point]
