"""The graph skeleton: a centre line ordered by geodesic distance along the cloud.

Needs no box centre to wrap around, so it describes straight and S-shaped rods beside the box
too. It works in the top view (xy): seen obliquely, the side of a rod is sampled so sparsely in
height that in 3D its rows of points would not join the top. The downsampled points are joined to their neighbours within a radius (pieces cut apart
by an occlusion are bridged at their closest points, up to ``max_gap_m``); one end of the
object is the point geodesically farthest from an arbitrary point. Slices of geodesic distance
from it give a first centre line (their means); geodesic slices near an end are fanned about
that end point, so the sections used are slices of ``graph_step_m`` of arc length along that
first centre line, each point taking the arc length of its projection on it.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components, dijkstra
from scipy.spatial import cKDTree

from leobt.perception.config import PerceptionConfig
from leobt.perception.filtering import gaps_between
from leobt.perception.skeleton import smooth_polyline


def neighbour_graph(points: np.ndarray, radius_m: float, max_gap_m: float) -> coo_matrix:
    """Symmetric weighted graph of neighbours, with bridges of at most ``max_gap_m`` between pieces."""
    pairs = cKDTree(points).query_pairs(radius_m, output_type="ndarray")
    rows, cols = list(pairs[:, 0]), list(pairs[:, 1])
    n = len(points)
    count, labels = connected_components(coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n)), directed=False)
    if count > 1:
        for distance, i, j in sorted(gaps_between(points, labels, list(range(count)))):
            if distance <= max_gap_m and labels[i] != labels[j]:
                rows.append(i)
                cols.append(j)
                labels[labels == labels[j]] = labels[i]
    rows, cols = np.asarray(rows, dtype=int), np.asarray(cols, dtype=int)
    weight = np.linalg.norm(points[rows] - points[cols], axis=1) + 1e-9
    return coo_matrix((weight, (rows, cols)), shape=(n, n))


def geodesic_sections(down: np.ndarray, config: PerceptionConfig, step_m: float) -> np.ndarray:
    """Section index of each downsampled point (−1 where not reached from the main piece)."""
    graph = neighbour_graph(down[:, :2], config.cluster_radius_m, config.max_gap_m).tocsr()
    start = dijkstra(graph, directed=False, indices=0)
    reached = np.isfinite(start)
    if np.count_nonzero(reached) < 0.5 * len(down):  # point 0 sat on a stray piece
        labels = connected_components(graph, directed=False)[1]
        seed = int(np.nonzero(labels == np.argmax(np.bincount(labels)))[0][0])
        start = dijkstra(graph, directed=False, indices=seed)
        reached = np.isfinite(start)
    end = int(np.argmax(np.where(reached, start, -1)))
    along = dijkstra(graph, directed=False, indices=end)
    return np.where(np.isfinite(along), np.floor(np.nan_to_num(along, posinf=0) / step_m), -1).astype(int)


def arc_length_on(points_xy: np.ndarray, polyline_xy: np.ndarray) -> np.ndarray:
    """Arc length along a polyline of each point's nearest point on it, the two end segments
    extended beyond the ends (so points past an end get lengths below 0 or past the end)."""
    a, b = polyline_xy[:-1], polyline_xy[1:]
    seg = b - a
    seg_len2 = np.maximum(np.sum(seg * seg, axis=1), 1e-18)
    t = np.einsum("nmk,mk->nm", points_xy[:, None, :] - a[None], seg) / seg_len2
    low = np.zeros(len(a))
    high = np.ones(len(a))
    low[0], high[-1] = -np.inf, np.inf
    t = np.clip(t, low, high)
    nearest = a[None] + t[..., None] * seg[None]
    j = np.argmin(np.sum((points_xy[:, None, :] - nearest) ** 2, axis=2), axis=1)
    start = np.concatenate([[0.0], np.cumsum(np.sqrt(seg_len2))])
    return start[j] + t[np.arange(len(points_xy)), j] * np.sqrt(seg_len2[j])


def _section_means(points_xy: np.ndarray, sections: np.ndarray) -> np.ndarray:
    """Means of the occupied sections, in section order."""
    _, inverse = np.unique(sections, return_inverse=True)
    counts = np.bincount(inverse)
    return np.column_stack([np.bincount(inverse, points_xy[:, k]) / counts for k in range(2)])


def centre_line_sections(down: np.ndarray, config: PerceptionConfig) -> np.ndarray:
    """Section index of each downsampled point along the object (−1: not part of it).

    The first centre line (geodesic slices about one width long) is refined
    ``graph_refinements`` times: slicing across the current centre line makes the sections
    near the ends true cross-sections.
    """
    xy_all = down[:, :2]
    first = geodesic_sections(down, config, config.graph_step_m)
    reached = first >= 0
    xy = xy_all[reached]
    # The first slices are about one object width long (top-view area over length), so that
    # their means already lie near the centre line even where the object bends.
    cells = len(np.unique(np.floor(xy / config.voxel_m).astype(np.int64), axis=0))
    width = cells * config.voxel_m**2 / max((first.max() + 1) * config.graph_step_m, config.graph_step_m)
    coarse = max(1, int(round(width / config.graph_step_m)))
    sections = np.where(reached, first // coarse, -1)
    for _ in range(config.graph_refinements + 1):
        centres = _section_means(xy, sections[reached])
        if len(centres) < 2:
            return sections
        along = arc_length_on(xy, smooth_polyline(centres, config.skeleton_smoothing))
        sections = np.full(len(down), -1)
        sections[reached] = np.floor((along - along.min()) / config.graph_step_m).astype(int)
    return sections
