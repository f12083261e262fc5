"""A short end left outside the box (a stub): sections along the straight line it sticks out on.

When all but a few centimetres of the object are packed, its free end sticks out over a wall,
often propped up on the rim. Seen from above it is a blob about as long as it is wide: the
polar rays from the box centre then run along it (their sections cut it lengthwise, and the
skeleton crosses it sideways: PEF-972's last look, 43° off), and the geodesic graph finds too
few slices. A stub is straight over so short a length, so its axis is the line from its root
(the band of points next to the box) to its tip (the band farthest from the box), and its
sections are slices across it. A sliver over the rim, sticking out less far than it spreads
along the wall, has no such line: it is sliced across the direction of the rod it belongs to
(``sliver_axis``).
"""

from __future__ import annotations

import numpy as np

from leobt.catalog import Box
from leobt.perception.config import PerceptionConfig


def _gap(points_xy: np.ndarray, box: Box) -> np.ndarray:
    """(n, 2) from the nearest point of the box footprint out to each point (0 inside it)."""
    return np.sign(points_xy) * np.maximum(np.abs(points_xy) - [box.length_m / 2, box.width_m / 2], 0.0)


def outside_distance(points_xy: np.ndarray, box: Box) -> np.ndarray:
    """Horizontal distance from points to the box footprint (0 inside it)."""
    return np.linalg.norm(_gap(points_xy, box), axis=1)


def outward_normal(points_xy: np.ndarray, box: Box) -> np.ndarray | None:
    """The unit mean direction from the box footprint out to the points (None if all lie inside)."""
    gap = _gap(points_xy, box).mean(axis=0)
    size = float(np.linalg.norm(gap))
    return gap / size if size > 0 else None


def sliver_axis(points: np.ndarray, distance: np.ndarray, object_points: np.ndarray, box: Box) -> np.ndarray | None:
    """The rod's direction at an outside part (n, 3) that sticks out less far than it spreads
    along the wall it crosses, from the object's points (m, 3) around it, inside the box too;
    None for a part that is no sliver.

    Such a part is most often a rod end over the rim by less than its width: its root and tip
    bands differ by a few millimetres of sampling, and the line between them swings by up to
    60° (PUF-700 in 300x220x80 on MuJoCo: an end 11 mm over the +x rim, 27 mm wide, its axis
    58° off and the grasp across its flank, closed on nothing three times). The rod it belongs
    to shows its direction: the principal axis of the object's points within twice the
    sliver's spread that rise more than halfway from the object's median top to the rim (the
    rod climbing to the rim; the turns lying on the floor beside it run their own way:
    PEF-972's outer loop along the −x wall swung its tail's axis 42°). The axis runs along the
    wall for a rod lying along the rim, across it for an end pushed over it, obliquely for a
    tail crossing the rim (PEF-972's over the −x rim, 43 mm out and 50 mm along it, a sliver
    by this rule too: 150-155° against the true 150°), and points from the rest of the rod to
    the sliver, towards the free end."""
    xy = points[:, :2]
    normal = outward_normal(xy, box)
    if normal is None:
        return None
    spread = float(np.ptp(xy @ np.array([-normal[1], normal[0]])))
    if not float(np.ptp(distance)) < spread:
        return None
    climbing = object_points[:, 2] > (float(np.median(object_points[:, 2])) + box.height_m) / 2
    return rod_direction(xy, spread, object_points[climbing, :2])


def rod_direction(part_xy: np.ndarray, spread_m: float, object_xy: np.ndarray) -> np.ndarray | None:
    """The unit principal axis of the object's points within twice ``spread_m`` of a part's
    centroid, pointing from the rest of them to the part; None with fewer than three."""
    centre = part_xy.mean(axis=0)
    near = object_xy[np.linalg.norm(object_xy - centre, axis=1) <= 2 * spread_m]
    if len(near) < 3:
        return None
    _, vectors = np.linalg.eigh(np.cov(near.T))
    axis = vectors[:, -1]
    return axis if axis @ (centre - near.mean(axis=0)) >= 0 else -axis  # away from the rest: to the free end


def stub_sections(down: np.ndarray, box: Box, config: PerceptionConfig, object_points: np.ndarray) -> np.ndarray | None:
    """Section index of each downsampled outside point along the stub's axis, root first;
    None when the outside part is no stub (it reaches farther than ``stub_max_m`` from its
    root). ``object_points`` are the whole object's downsampled points, a sliver's axis is taken from."""
    xy = down[:, :2]
    distance = outside_distance(xy, box)
    band = max(2 * config.voxel_m, 0.2 * float(distance.max() - distance.min()))
    root = xy[distance <= distance.min() + band].mean(axis=0)
    if np.linalg.norm(xy - root, axis=1).max() > config.stub_max_m:
        return None
    axis = sliver_axis(down, distance, object_points, box)
    if axis is not None:
        root = xy[np.argmin(xy @ axis)]  # its few sections counted from its innermost point
    else:
        # The tip: the band of points farthest from the box. (The farthest points from the root
        # are the corners of a stub shorter than it is wide, and swung its axis by up to 60°.)
        axis = xy[distance >= distance.max() - band].mean(axis=0) - root
        if not np.linalg.norm(axis) > config.voxel_m:
            return None
        axis /= np.linalg.norm(axis)
    along = (xy - root) @ axis
    count = config.min_sections + 3
    spacing = max(float(along.max()) / count, config.voxel_m)
    return np.clip(np.floor(np.maximum(along, 0.0) / spacing).astype(int), 0, count - 1)
