"""The arc-length correspondence p̂_i between the template P* and the skeleton P^O.

p̂_i is the point of P^O whose arc length to the object's end p^O_N equals the arc length of
p*_i to the template's end p*_M (paper, section Modeling). P^O is ordered from where the object
leaves the box (or its first end) to its far end p^O_N.
"""

from __future__ import annotations

import numpy as np


def cumulative_length(points: np.ndarray) -> np.ndarray:
    """Arc length from the first point to each point of a polyline."""
    steps = np.linalg.norm(np.diff(np.asarray(points, dtype=float), axis=0), axis=1)
    return np.concatenate([[0.0], np.cumsum(steps)])


def point_at_length_to_end(skeleton: np.ndarray, length_to_end: np.ndarray) -> np.ndarray:
    """Points of a polyline at given arc lengths before its last point; NaN where the polyline
    is shorter than asked (those template points have no correspondence: they are packed)."""
    skeleton = np.asarray(skeleton, dtype=float)
    along = cumulative_length(skeleton)
    from_start = along[-1] - np.asarray(length_to_end, dtype=float)
    out = np.column_stack([np.interp(from_start, along, skeleton[:, k]) for k in range(skeleton.shape[1])])
    out[(from_start < -1e-9) | (from_start > along[-1] + 1e-9)] = np.nan
    return out


def split_index(template_length_to_end: np.ndarray, outside_length_m: float) -> int:
    """s: how many template points belong to the packed part, i.e. lie farther from the
    template's end than the length of object left outside the box."""
    return int(np.count_nonzero(template_length_to_end > outside_length_m + 1e-9))


def correspondences(template_length_to_end: np.ndarray, skeleton: np.ndarray) -> np.ndarray:
    """p̂_i for every template point (M, 3); NaN rows for i ≤ s."""
    return point_at_length_to_end(skeleton, template_length_to_end)
