"""Where the packed object stands above its layer: the place a last press should push down.

The template lays the whole object in one layer, its top d_O above the floor. An elastic rod
carried round a box end can end with its bend propped up a wall (held there by friction: PUF-558
in 270x207x80 on MuJoCo, 40 mm up the −x wall, e twice e*), or a loop lifted off the floor. The
packed points P are binned in top-view cells; a cell's excess is its mean height above the
layer's top at the nearest template point; the most raised cell is where to press. A cell
can hold one flank of a round rod only, and a press there rolls the rod sideways, off its
layer onto the turn beside it; a cell centred more than d_O/4 off the crest is pressed on the
crest instead (within d_O/4 the closed jaws, across the rod, meet it on the crest anyway).
The cell's centre is kept beside it: the planner compares the two presses once inset from the
walls (behaviors/settle.py).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree


RAISED_CELL_M = 0.02
"""The side of the top-view cells the packed points are binned in."""
CREST_REACH = 0.25
"""A press within this fraction of d_O of the crest meets it: the closed jaws lie across the rod."""


@dataclass(frozen=True)
class RaisedPlace:
    """The most raised cell of the packed object: where to press (x, y; the cell's centre, or
    the crest when more than d_O/4 off it), the nearest template index, how far (m) the
    object's top stands above the layer there, and the cell's centre with its template index."""

    xy: np.ndarray
    template_index: int
    excess_m: float
    cell_xy: np.ndarray
    cell_index: int


def most_raised(inside_points: np.ndarray, template_points: np.ndarray, width_m: float, cell_m: float = RAISED_CELL_M) -> RaisedPlace | None:
    """The cell of P (n, 3; z the object's top surface) standing highest above the template's
    layer (template z is the centre line, so the layer's top is z + d_O/2); None without P."""
    points = np.asarray(inside_points, dtype=float).reshape(-1, 3)
    template = np.asarray(template_points, dtype=float)
    if len(points) == 0:
        return None
    tree = cKDTree(template[:, :2])
    nearest = tree.query(points[:, :2])[1]
    excess = points[:, 2] - (template[nearest, 2] + width_m / 2)
    _, cell, counts = np.unique(np.floor(points[:, :2] / cell_m).astype(np.int64), axis=0, return_inverse=True, return_counts=True)
    cell = cell.reshape(-1)
    mean_excess = np.bincount(cell, excess) / counts
    if not (counts >= 5).any():
        return None
    best = int(np.argmax(np.where(counts >= 5, mean_excess, -np.inf)))  # a few stray points are no place
    centre = points[cell == best, :2].mean(axis=0)
    crest = crest_xy(points, centre, width_m)
    xy = crest if np.linalg.norm(crest - centre) > CREST_REACH * width_m else centre
    return RaisedPlace(xy=xy, template_index=int(tree.query(xy)[1]), excess_m=float(mean_excess[best]),
                       cell_xy=centre, cell_index=int(tree.query(centre)[1]))


def crest_xy(points: np.ndarray, near_xy: np.ndarray, width_m: float, passes: int = 2) -> np.ndarray:
    """The xy of the object's crest near ``near_xy``: the centroid of the points within d_O/2
    that stand within d_O/8 of their top (the 95th percentile of their heights, so that a
    stray point does not set it; on a round top, a strip along the ridge ±0.66 of the radius
    wide), re-centred ``passes`` times."""
    xy = np.asarray(near_xy, dtype=float)
    for _ in range(passes):
        near = points[np.linalg.norm(points[:, :2] - xy, axis=1) <= width_m / 2]
        if len(near) == 0:
            break
        xy = near[near[:, 2] >= np.percentile(near[:, 2], 95) - width_m / 8, :2].mean(axis=0)
    return xy
