"""The paper's first step: downsample the raw cloud and smooth it with a weighted filter; then
find the object among the connected pieces of what is left.

Voxel downsampling is done in numpy (one sort of integer keys): on the ~10k points of a
640 x 480 frame it measured 1.5 ms against 3.6 ms for open3d's ``voxel_down_sample``, and it
keeps the map from each raw point to its voxel, which the skeleton methods need.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from leobt.perception.cells import Cells


def voxel_downsample(points: np.ndarray, voxel_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Centroids of the occupied voxels (m, 3) and each raw point's voxel index (n,)."""
    keys = np.floor(points / voxel_m).astype(np.int64)
    keys -= keys.min(axis=0)
    span = keys.max(axis=0) + 1
    flat = keys[:, 0] + span[0] * (keys[:, 1] + span[1] * keys[:, 2])
    _, inverse, counts = np.unique(flat, return_inverse=True, return_counts=True)
    centroids = np.column_stack([np.bincount(inverse, points[:, k]) / counts for k in range(3)])
    return centroids, inverse


def weighted_smooth(points: np.ndarray, radius_m: float, sigma_m: float) -> np.ndarray:
    """Each point replaced by the Gaussian-weighted mean of the points within ``radius_m``
    (itself included): the weighted filter that removes depth noise. The pairs come from one
    KD-tree query: half the time of a query of the 8 nearest on the bench's frames)."""
    # balanced_tree=False: the sliding-midpoint tree builds faster (pairs 1.18 -> 1.01 ms); same pairs.
    a, b = cKDTree(points, balanced_tree=False).query_pairs(radius_m, output_type="ndarray").T
    offset = points[a] - points[b]
    weight = np.exp(np.einsum("ij,ij->i", offset, offset) * (-0.5 / sigma_m**2))
    n = len(points)
    total = 1.0 + np.bincount(a, weight, n) + np.bincount(b, weight, n)
    sums = points.copy()
    for k in range(3):  # each pair adds b to a's sum and a to b's
        sums[:, k] += np.bincount(a, weight * points[b, k], n) + np.bincount(b, weight * points[a, k], n)
    return sums / total[:, None]


def components(points_xy: np.ndarray, radius_m: float) -> np.ndarray:
    """Connected-component label of each point: top-view cells of radius/√2 joined to their 8
    neighbours, so that points closer than radius/√2 are always joined and none farther apart
    than 2·radius (on the 4 mm voxels of a 640 x 480 frame: 0.4 ms against 3.3 ms for all pairs
    within the radius from a KD-tree)."""
    cells = Cells.of(points_xy, radius_m / np.sqrt(2))
    return cells.labels(*cells.neighbour_pairs())[cells.of_point]


def gaps_between(points: np.ndarray, labels: np.ndarray, kept: list[int]) -> list[tuple[float, int, int]]:
    """(distance, i, j) of the closest pair of points between every two of the ``kept`` labels."""
    if len(kept) < 2:
        return []
    trees = {label: (np.nonzero(labels == label)[0], cKDTree(points[labels == label])) for label in kept}
    gaps = []
    for n, first in enumerate(kept):
        for second in kept[n + 1 :]:
            index_a, _ = trees[first]
            index_b, tree_b = trees[second]
            distance, nearest = tree_b.query(points[index_a])
            k = int(np.argmin(distance))
            gaps.append((float(distance[k]), int(index_a[k]), int(index_b[nearest[k]])))
    return gaps


def object_mask(points: np.ndarray, radius_m: float, min_points: int, max_gap_m: float) -> np.ndarray:
    """The object: the pieces of at least ``min_points`` that can be joined across gaps no wider
    than ``max_gap_m`` (occlusions), taking the group with the most points."""
    labels = components(points, radius_m)
    counts = np.bincount(labels)
    kept = [int(label) for label in np.nonzero(counts >= min_points)[0]]
    if not kept:
        return np.zeros(len(points), dtype=bool)
    group = {label: label for label in kept}

    def root(label: int) -> int:
        while group[label] != label:
            label = group[label]
        return label

    for distance, i, j in gaps_between(points, labels, kept):
        if distance <= max_gap_m:
            group[root(int(labels[i]))] = root(int(labels[j]))
    roots = np.array([root(label) for label in kept])
    sizes = {r: int(counts[np.array(kept)[roots == r]].sum()) for r in set(roots.tolist())}
    best = max(sizes, key=sizes.get)
    return np.isin(labels, np.array(kept)[roots == best])
