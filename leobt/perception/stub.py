"""A short end left outside the box (a stub): sections along the straight line it sticks out on.

When all but a few centimetres of the object are packed, its free end sticks out over a wall,
often propped up on the rim. Seen from above it is a blob about as long as it is wide: the
polar rays from the box centre then run along it (their sections cut it lengthwise, and the
skeleton crosses it sideways: PEF-972's last look, 43° off), and the geodesic graph finds too
few slices. A stub is straight over so short a length, so its axis is the line from its root
(the band of points next to the box) to its tip (the band farthest from the box), and its
sections are slices across it.
"""

from __future__ import annotations

import numpy as np

from leobt.catalog import Box
from leobt.perception.config import PerceptionConfig


def outside_distance(points_xy: np.ndarray, box: Box) -> np.ndarray:
    """Horizontal distance from points to the box footprint (0 inside it)."""
    gap = np.maximum(np.abs(points_xy) - [box.length_m / 2, box.width_m / 2], 0.0)
    return np.linalg.norm(gap, axis=1)


def stub_sections(down: np.ndarray, box: Box, config: PerceptionConfig) -> np.ndarray | None:
    """Section index of each downsampled outside point along the stub's axis, root first;
    None when the outside part is no stub (it reaches farther than ``stub_max_m`` from its root)."""
    xy = down[:, :2]
    distance = outside_distance(xy, box)
    band = max(2 * config.voxel_m, 0.2 * float(distance.max() - distance.min()))
    root = xy[distance <= distance.min() + band].mean(axis=0)
    if np.linalg.norm(xy - root, axis=1).max() > config.stub_max_m:
        return None
    # The tip: the band of points farthest from the box. (The farthest points from the root
    # are the corners of a stub shorter than it is wide, and swung its axis by up to 60°.)
    tip = xy[distance >= distance.max() - band].mean(axis=0)
    axis = tip - root
    if not np.linalg.norm(axis) > config.voxel_m:
        return None
    axis /= np.linalg.norm(axis)
    along = (xy - root) @ axis
    count = config.min_sections + 3
    spacing = max(float(along.max()) / count, config.voxel_m)
    return np.clip(np.floor(np.maximum(along, 0.0) / spacing).astype(int), 0, count - 1)
