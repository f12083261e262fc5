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
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from leobt.perception.config import PerceptionConfig


def object_height(cell_top: np.ndarray) -> float:
    """d_O as the top view shows it: the median top of the occupied cells (m)."""
    return float(np.median(cell_top))


def above_object(points: np.ndarray, config: PerceptionConfig) -> np.ndarray:
    """(n,) True for the points that rise above the object (gripper bodies and fingers)."""
    if len(points) == 0:
        return np.zeros(0, dtype=bool)
    cell = config.ceiling_cell_m
    keys = np.floor(points[:, :2] / cell).astype(np.int64)
    keys -= keys.min(axis=0)
    span = keys.max(axis=0) + 2  # a free column and row, so that shifted keys never wrap
    flat = keys[:, 0] * span[1] + keys[:, 1]
    occupied, point_cell = np.unique(flat, return_inverse=True)
    top = np.full(len(occupied), -np.inf)
    np.maximum.at(top, point_cell, points[:, 2])
    height = object_height(top)
    margin = config.ceiling_margin_m + config.ceiling_margin_ratio * height
    low = points[:, 2] <= height + margin
    seed = np.ones(len(occupied), dtype=bool)
    np.logical_and.at(seed, point_cell, low)  # a cell whose points are all below their ceiling
    if seed.all():
        return np.zeros(len(points), dtype=bool)
    # Neighbouring cells (8-connected) join when their tops differ by no more than a climb.
    step = cell * np.tan(np.radians(config.climb_slope_deg))
    rows, cols = [], []
    for offset in (span[1], 1, span[1] + 1, span[1] - 1):
        neighbour = np.searchsorted(occupied, occupied + offset)
        found = neighbour < len(occupied)
        found[found] = occupied[neighbour[found]] == occupied[found] + offset
        a, b = np.nonzero(found)[0], neighbour[found]
        smooth = np.abs(top[a] - top[b]) <= step
        rows.append(a[smooth])
        cols.append(b[smooth])
    rows, cols = np.concatenate(rows), np.concatenate(cols)
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(len(occupied), len(occupied)))
    labels = connected_components(graph, directed=False)[1]
    reached = np.isin(labels, labels[seed])
    return ~low & ~reached[point_cell]
