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
from scipy.sparse import coo_matrix, csr_matrix
from scipy.sparse.csgraph import connected_components, dijkstra
from scipy.spatial import cKDTree

from leobt.perception.cells import Cells
from leobt.perception.config import PerceptionConfig
from leobt.geometry.correspondence import cumulative_length
from leobt.perception.filtering import gaps_between, voxel_downsample
from leobt.perception.skeleton import smooth_polyline


def neighbour_graph(points: np.ndarray, radius_m: float, max_gap_m: float) -> csr_matrix:
    """Weighted graph of neighbours, with bridges of at most ``max_gap_m`` between pieces; both
    directions of every edge stored, so that searches need not symmetrise it."""
    rows, cols = cKDTree(points, balanced_tree=False).query_pairs(radius_m, output_type="ndarray").T
    graph = _symmetric(points, rows, cols)
    count, labels = connected_components(graph, directed=False)
    if count > 1:
        bridges = []
        for distance, i, j in sorted(gaps_between(points, labels, list(range(count)))):
            if distance <= max_gap_m and labels[i] != labels[j]:
                bridges.append((i, j))
                labels[labels == labels[j]] = labels[i]
        if bridges:
            extra = np.array(bridges, dtype=int)
            graph = _symmetric(points, np.concatenate([rows, extra[:, 0]]), np.concatenate([cols, extra[:, 1]]))
    return graph


def _symmetric(points: np.ndarray, rows: np.ndarray, cols: np.ndarray) -> csr_matrix:
    """The graph with an edge both ways between each pair (rows[k], cols[k]), weighted by length."""
    weight = np.linalg.norm(points[rows] - points[cols], axis=1) + 1e-9
    n = len(points)
    return coo_matrix((np.concatenate([weight, weight]), (np.concatenate([rows, cols]), np.concatenate([cols, rows]))), shape=(n, n)).tocsr()


def geodesic_sections(xy: np.ndarray, config: PerceptionConfig, step_m: float) -> np.ndarray:
    """Section index of each top-view cell centre (−1 where not reached from the main piece)."""
    graph = neighbour_graph(xy, max(config.cluster_radius_m, 2 * config.graph_cell_m), config.max_gap_m)
    start = dijkstra(graph, indices=0)
    reached = np.isfinite(start)
    if np.count_nonzero(reached) < 0.5 * len(xy):  # point 0 sat on a stray piece
        labels = connected_components(graph, directed=False)[1]
        seed = int(np.nonzero(labels == np.argmax(np.bincount(labels)))[0][0])
        start = dijkstra(graph, indices=seed)
        reached = np.isfinite(start)
    end = int(np.argmax(np.where(reached, start, -1)))
    along = dijkstra(graph, indices=end)
    return np.where(np.isfinite(along), np.floor(np.nan_to_num(along, posinf=0) / step_m), -1).astype(int)


def arc_length_on(points_xy: np.ndarray, polyline_xy: np.ndarray, step_m: float = 0.001) -> np.ndarray:
    """Arc length along a polyline of each point's nearest point on it, the two end segments
    extended beyond the ends (so points past an end get lengths below 0 or past the end).

    The polyline is resampled every ``step_m`` and each point projected on the tangent at its
    nearest sample (one KD-tree query), which places it within step_m²/(8·curvature radius).
    """
    along = cumulative_length(polyline_xy)
    s = np.linspace(0.0, along[-1], max(2, int(np.ceil(along[-1] / step_m)) + 1))
    dense = np.column_stack([np.interp(s, along, polyline_xy[:, k]) for k in range(2)])
    tangent = np.gradient(dense, axis=0)
    tangent /= np.maximum(np.linalg.norm(tangent, axis=1, keepdims=True), 1e-12)
    j = cKDTree(dense, balanced_tree=False).query(points_xy)[1]
    offset = np.sum((points_xy - dense[j]) * tangent[j], axis=1)
    spacing = s[1] - s[0]
    low = np.where(j == 0, -np.inf, -spacing / 2)
    high = np.where(j == len(s) - 1, np.inf, spacing / 2)
    return s[j] + np.clip(offset, low, high)


def _section_means(points_xy: np.ndarray, sections: np.ndarray) -> np.ndarray:
    """Means of the occupied sections, in section order."""
    _, inverse = np.unique(sections, return_inverse=True)
    counts = np.bincount(inverse)
    return np.column_stack([np.bincount(inverse, points_xy[:, k]) / counts for k in range(2)])


def centre_line_sections(down: np.ndarray, config: PerceptionConfig) -> np.ndarray:
    """Section index of each downsampled point along the object (−1: not part of it).

    The geodesic stage runs on coarse top-view cells of ``graph_cell_m`` (it only needs a first
    centre line). That line (geodesic slices about one width long) is refined
    ``graph_refinements`` times by slicing across it; before each slicing the centres within
    half a width of either end are left out, the line going on along its interior tangent:
    near an end the slices fan about the corner the geodesic started from, and their means
    lean towards it (on a wide object this swung the ends sideways by half a width).
    """
    xy_all = down[:, :2]
    cells, cell_of = voxel_downsample(np.column_stack([xy_all, np.zeros(len(xy_all))]), config.graph_cell_m)
    cell_first = geodesic_sections(cells[:, :2], config, config.graph_step_m)
    reached = cell_first[cell_of] >= 0
    first = cell_first[cell_first >= 0]
    xy, cells_xy = xy_all[reached], cells[cell_first >= 0, :2]
    # The first slices are about one object width long (top-view area over length), so that
    # their means already lie near the centre line even where the object bends.
    area = len(Cells.of(xy, config.voxel_m)) * config.voxel_m**2
    width = area / max((first.max() + 1) * config.graph_step_m, config.graph_step_m)
    coarse = max(1, int(round(width / config.graph_step_m)))
    sections, slice_m = first // coarse, coarse * config.graph_step_m
    for refinement in range(config.graph_refinements + 1):
        centres = smooth_polyline(_section_means(cells_xy, sections), config.skeleton_smoothing)
        trim = int(np.ceil(width / 2 / slice_m))
        if len(centres) - 2 * trim >= 2:
            centres = centres[trim : len(centres) - trim]
        if len(centres) < 2 or refinement == config.graph_refinements:
            break
        along = arc_length_on(cells_xy, centres)
        sections, slice_m = np.floor((along - along.min()) / config.graph_step_m).astype(int), config.graph_step_m
    along = arc_length_on(xy, centres) if len(centres) >= 2 else np.zeros(len(xy))
    out = np.full(len(down), -1)
    out[reached] = np.floor((along - along.min()) / config.graph_step_m).astype(int)
    return out
