"""From a depth frame to the object's raw points in the box frame.

Back-projects the pixels with a return, measures heights from the table (a RANSAC plane fitted
beside the box when the pose may be slightly off, else z = 0 of the box frame), and removes
what is not the object: the table and box floor (too low), arms and grippers (above the
ceiling h_B + margin; the grippers where the frame's ``tools`` put them, ``perception.tools``,
or, in a frame without them, what rises above the object's own top, ``ceiling.above_object``),
the box walls (from the known box pose), and whatever lies beyond the workspace. Points near the image border or the workspace limit are kept aside so that an
object cut by them can be recognised.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import maximum_filter

from leobt.catalog import Box
from leobt.perception.ceiling import above_object
from leobt.perception.config import PerceptionConfig
from leobt.perception.frame import DepthFrame
from leobt.perception.plane import ransac_plane
from leobt.perception.tools import on_tools


@dataclass(frozen=True)
class RawCloud:
    """Candidate object points (n, 3) in the box frame (m), z measured from the table.

    ``footprint_m`` (n,) is each point's pixel size on the surface (depth / f), ``edge`` (e, 3)
    the candidates lying at the image border or just beyond the workspace. Pixels without support from their neighbours
(flying pixels at depth edges, lone noise) are dropped first.
    """

    points: np.ndarray
    footprint_m: np.ndarray
    edge: np.ndarray
    valid_fraction: float
    table_plane: np.ndarray | None  # (a, b, c, d) with a·x + b·y + c·z + d = height, if fitted


def _camera_rays(frame: DepthFrame) -> tuple[np.ndarray, np.ndarray]:
    """Normalised image coordinates (x/z along u, y/z along v) of the pixel columns and rows."""
    h, w = frame.shape
    K = frame.K
    return (np.arange(w) - K[0, 2]) / K[0, 0], (np.arange(h) - K[1, 2]) / K[1, 1]


def _points(frame: DepthFrame, rows: np.ndarray, cols: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Box-frame points of the given pixels."""
    z = frame.depth[rows, cols]
    cam = np.column_stack([a[cols] * z, b[rows] * z, z])
    return cam @ frame.T_box_camera[:3, :3].T + frame.T_box_camera[:3, 3]


def _beside_box(points: np.ndarray, box: Box, margin_m: float) -> np.ndarray:
    """Points whose xy lies outside the box footprint enlarged by ``margin_m``."""
    return (np.abs(points[:, 0]) > box.length_m / 2 + margin_m) | (np.abs(points[:, 1]) > box.width_m / 2 + margin_m)


def fit_table_plane(frame: DepthFrame, valid: np.ndarray, box: Box, config: PerceptionConfig) -> np.ndarray | None:
    """(a, b, c, d): the table as seen, fitted by RANSAC to subsampled points near z = 0 beside
    the box; None when too few points or the plane found is too tilted to be the table."""
    stride = max(1, int(np.sqrt(valid.size / config.plane_samples)))
    rows, cols = np.nonzero(valid[::stride, ::stride])
    rows, cols = rows * stride, cols * stride
    a, b = _camera_rays(frame)
    points = _points(frame, rows, cols, a, b)
    near = (np.abs(points[:, 2]) < config.plane_window_m) & _beside_box(points, box, config.wall_thickness_m + 0.02)
    if np.count_nonzero(near) < 50:
        return None
    found = ransac_plane(points[near], config.plane_threshold_m, 40)
    if found is None:
        return None
    plane, inliers = found
    plane *= np.sign(plane[2] or 1.0)
    tilt = np.degrees(np.arccos(np.clip(plane[2], -1, 1)))
    if tilt > config.plane_max_tilt_deg or np.count_nonzero(inliers) < 0.3 * np.count_nonzero(near):
        return None
    return plane


def extract(frame: DepthFrame, box: Box, config: PerceptionConfig) -> RawCloud:
    """The candidate object points of a frame (possibly none)."""
    depth = frame.depth
    valid = np.isfinite(depth) & (depth > 0)
    valid_fraction = float(np.count_nonzero(valid)) / valid.size
    empty = np.empty((0, 3))
    if valid_fraction < config.min_valid_fraction:
        return RawCloud(empty, np.empty(0), empty, valid_fraction, None)
    a, b = _camera_rays(frame)
    plane = fit_table_plane(frame, valid, box, config) if config.fit_table_plane else None
    normal, offset = (plane[:3], plane[3]) if plane is not None else (np.array([0.0, 0.0, 1.0]), 0.0)
    # height = n·(R q + t) + offset with q = depth·(a_u, b_v, 1): linear in depth, separable in u, v.
    m = frame.T_box_camera[:3, :3].T @ normal
    base = normal @ frame.T_box_camera[:3, 3] + offset
    low, high = config.table_clearance_m, box.height_m + config.max_height_above_box_m

    def in_slab(rows: np.ndarray, cols: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(heights of the given pixels, which of them lie between the table and the ceiling)."""
        with np.errstate(invalid="ignore"):
            height = depth[rows, cols] * (m[0] * a[cols] + m[1] * b[rows] + m[2]) + base
        return height, valid[rows, cols] & (height > low) & (height < high)

    rows, cols = _near_candidates(frame.shape, config.coarse_stride_px, in_slab)
    height, keep_px = in_slab(rows, cols)
    rows, cols, height = rows[keep_px], cols[keep_px], height[keep_px]
    if config.support_jump_m > 0:
        keep = np.zeros(frame.shape, dtype=bool)
        keep[rows, cols] = True
        solid = _supported(depth, keep, rows, cols, config.support_jump_m, config.min_support)
        rows, cols, height = rows[solid], cols[solid], height[solid]
    points = _points(frame, rows, cols, a, b)
    points[:, 2] = height
    off_walls = ~_on_walls(points, box, config)
    points, rows, cols = points[off_walls], rows[off_walls], cols[off_walls]
    if len(frame.tools):
        not_tool = ~on_tools(points, frame.tools, config.tool_margin_m)
    else:
        not_tool = ~above_object(points, config, box.height_m + config.lying_top_above_box_m)
    points, rows, cols = points[not_tool], rows[not_tool], cols[not_tool]
    h, w = frame.shape
    border = (rows < config.border_px) | (rows >= h - config.border_px) | (cols < config.border_px) | (cols >= w - config.border_px)
    inside_view = np.ones(len(points), dtype=bool)
    if config.workspace_half_m is not None:
        hx, hy = config.workspace_half_m
        inside_view = (np.abs(points[:, 0]) <= hx) & (np.abs(points[:, 1]) <= hy)
    footprint = depth[rows, cols] / frame.K[0, 0]
    edge = points[border | ~inside_view]
    keep_points = inside_view & ~border
    return RawCloud(points[keep_points], footprint[keep_points], edge, valid_fraction, plane)


def _near_candidates(shape: tuple[int, int], stride: int, in_slab) -> tuple[np.ndarray, np.ndarray]:
    """(rows, cols) of the pixels worth testing in full: every ``stride``-th pixel is tested
    first, and the pixels within a tile of a hit are returned (an object spanning more than
    1.5 strides always holds samples, so none of its pixels is lost; the table, most of the
    image, is tested at a 1/stride² share of its pixels)."""
    h, w = shape
    grid_rows, grid_cols = np.meshgrid(np.arange(0, h, stride), np.arange(0, w, stride), indexing="ij")
    hits = in_slab(grid_rows.ravel(), grid_cols.ravel())[1].reshape(grid_rows.shape)
    near = maximum_filter(hits, size=3, mode="constant")  # the tiles next to a hit (half the time of binary_dilation)
    # Rows of tiles, then each tile's columns: raster order without a full-resolution mask.
    rows, tile_cols = np.nonzero(np.repeat(near, stride, axis=0)[:h])
    cols = (tile_cols[:, None] * stride + np.arange(stride)).ravel()
    rows = np.repeat(rows, stride)
    inside = cols < w
    return rows[inside], cols[inside]


def _supported(depth: np.ndarray, keep: np.ndarray, rows: np.ndarray, cols: np.ndarray, jump_m: float, least: int) -> np.ndarray:
    """Candidates with at least ``least`` of their 4 neighbours also candidates within ``jump_m``
    in depth: drops flying pixels (mixed returns between an object's edge and the table) and
    lone noisy table pixels that rose above the clearance."""
    h, w = depth.shape
    flat_depth, flat_keep = depth.ravel(), keep.ravel()  # 1-D gathers: twice as fast as 2-D ones
    index = rows * w + cols
    d = flat_depth[index]
    support = np.zeros(len(rows), dtype=int)
    for offset, inside in ((1, cols < w - 1), (-1, cols > 0), (w, rows < h - 1), (-w, rows > 0)):
        neighbour = np.where(inside, index + offset, index)
        support += inside & flat_keep[neighbour] & (np.abs(flat_depth[neighbour] - d) <= jump_m)
    return support >= least


def _on_walls(points: np.ndarray, box: Box, config: PerceptionConfig) -> np.ndarray:
    """Points on the box walls or their rim: within the walls' slabs (± margin), below the rim."""
    t, margin = config.wall_thickness_m, config.wall_margin_m
    lx, ly = box.length_m / 2, box.width_m / 2
    x, y = np.abs(points[:, 0]), np.abs(points[:, 1])
    end_walls = (x > lx - margin) & (x < lx + t + margin) & (y < ly + t + margin)
    side_walls = (y > ly - margin) & (y < ly + t + margin) & (x < lx + t + margin)
    return (end_walls | side_walls) & (points[:, 2] < box.height_m + config.rim_clearance_m)
