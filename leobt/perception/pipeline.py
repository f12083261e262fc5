"""``perceive``: a top-view depth frame to P, P^O, l_O and d_O (paper, section Online 3D Vision).

1. ``cloud.extract``: box-frame points, heights from the table, table/floor, walls, arms cut;
2. ``filtering``: voxel downsampling, the weighted filter, the object among connected pieces;
3. the split: P are the points whose xy lies inside the box's inner walls, the rest outside;
4. the ordered skeleton P^O of the outside part, by the polar-ray method when it fits the
   cloud (or when forced) and by the geodesic graph otherwise, a short end sticking out as a
   straight stub (``stub``); ordered from where the object leaves the box (or, with nothing
   packed, from the end nearer to the box) to its free end.

Failure is data: the result says ``ok = False`` and why, never raises on a bad frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import cKDTree

from leobt.catalog import Box
from leobt.geometry.correspondence import cumulative_length
from leobt.perception.cells import Cells
from leobt.perception.cloud import extract
from leobt.perception.config import PerceptionConfig
from leobt.perception.filtering import object_mask, voxel_downsample, weighted_smooth
from leobt.perception.frame import DepthFrame
from leobt.perception.graph import centre_line_sections
from leobt.perception.polar import crossing_unfit, polar_fit, ray_sections
from leobt.perception.skeleton import Skeleton, from_sections
from leobt.perception.stub import outside_distance, stub_sections

_NONE = np.empty((0, 3))


@dataclass(frozen=True)
class Perception:
    """What one frame shows of the object, in the box frame (m).

    ``skeleton`` is P^O (N, 3) at centre-line height (top surface − d_O/2), its last point the
    object's free end p^O_N; ``inside_points`` is P. ``length_m`` is l_O of the whole visible
    object (the outside skeleton plus, for the packed part, its seen area over d_O).
    """

    ok: bool
    reason: str
    inside_points: np.ndarray = field(default_factory=lambda: _NONE)
    outside_points: np.ndarray = field(default_factory=lambda: _NONE)
    skeleton: np.ndarray = field(default_factory=lambda: _NONE)
    length_m: float = float("nan")
    width_m: float = float("nan")
    method: str = ""
    inner_boundary: np.ndarray = field(default_factory=lambda: _NONE)
    outer_boundary: np.ndarray = field(default_factory=lambda: _NONE)
    polar_unfit: str = ""  # why the polar method does not describe this cloud ('' if it does)
    table_plane: np.ndarray | None = None
    valid_fraction: float = 0.0

    @property
    def outside_length_m(self) -> float:
        """Arc length of P^O: the part of the object still to pack."""
        return float(cumulative_length(self.skeleton)[-1]) if len(self.skeleton) >= 2 else 0.0

    @property
    def nothing_outside(self) -> bool:
        return len(self.outside_points) == 0


def _skeleton(
    down: np.ndarray, raw: np.ndarray, raw_voxel: np.ndarray, footprint: np.ndarray, camera_xy: np.ndarray,
    box: Box, config: PerceptionConfig, object_points: np.ndarray,
) -> tuple[Skeleton | None, str]:
    """(Skeleton or None, why polar does not fit) for the outside part (``object_points``: the whole object's, downsampled)."""
    unfit = ""
    if config.method == "auto" and (stub := stub_sections(down, box, config, object_points)) is not None:
        raw_section = np.where(raw_voxel >= 0, stub[raw_voxel], -1)
        skeleton = from_sections(down, stub, raw, raw_section, footprint, False, "stub", camera_xy, config.sampling_correction, config.skeleton_smoothing)
        if skeleton is not None:
            return skeleton, "a short stub"
    if config.method in ("auto", "polar"):
        down_section, raw_section, empty_rays = ray_sections(down, raw, config.polar_step_deg)
        unfit = polar_fit(down, down_section, empty_rays, config) or crossing_unfit(down, down_section, config)
        if config.method == "polar" or not unfit:
            skeleton = from_sections(down, down_section, raw, raw_section, footprint, True, "polar", camera_xy, config.sampling_correction, config.skeleton_smoothing)
            if skeleton is not None or config.method == "polar":
                return skeleton, unfit
    down_section = centre_line_sections(down, config)
    raw_section = np.where(raw_voxel >= 0, down_section[raw_voxel], -1)
    skeleton = from_sections(down, down_section, raw, raw_section, footprint, False, "graph", camera_xy, config.sampling_correction, config.skeleton_smoothing)
    return skeleton, unfit


def perceive(frame: DepthFrame, box: Box, config: PerceptionConfig = PerceptionConfig()) -> Perception:
    """The hybrid model's online part from one frame; ``ok`` False with a reason on failure."""
    raw = extract(frame, box, config)
    if raw.valid_fraction < config.min_valid_fraction:
        return Perception(False, f"no valid depth ({raw.valid_fraction:.0%} of the pixels have a return)", valid_fraction=raw.valid_fraction)
    common = {"table_plane": raw.table_plane, "valid_fraction": raw.valid_fraction}
    if len(raw.points) < config.min_cluster_points:
        return Perception(False, "no object in view", **common)
    down, voxel = voxel_downsample(raw.points, config.voxel_m)
    mask = object_mask(down[:, :2], config.cluster_radius_m, config.min_cluster_points, config.max_gap_m)
    if not mask.any():
        return Perception(False, "no object in view", **common)
    renumber = np.cumsum(mask) - 1
    keep_raw = mask[voxel]
    points, footprint, voxel = raw.points[keep_raw], raw.footprint_m[keep_raw], renumber[voxel[keep_raw]]
    down = weighted_smooth(down[mask], config.smooth_radius_m, config.smooth_sigma_m)

    lx, ly = box.length_m / 2, box.width_m / 2
    down_inside = (np.abs(down[:, 0]) < lx) & (np.abs(down[:, 1]) < ly)
    inside = (np.abs(points[:, 0]) < lx) & (np.abs(points[:, 1]) < ly)
    split = {"inside_points": points[inside], "outside_points": points[~inside], **common}
    if len(raw.edge) and np.isfinite(cKDTree(down).query(raw.edge, distance_upper_bound=config.cluster_radius_m)[0]).any():
        where = "the workspace limit" if config.workspace_half_m is not None else "the image border"
        return Perception(False, f"object cut by {where}", **split)

    inside_area = _inside_area(down[down_inside], config.voxel_m)
    if np.count_nonzero(~down_inside) < config.min_cluster_points:
        top = float(np.percentile(down[down_inside, 2], 95))  # lying on the floor: d_O is its top
        return Perception(True, "", length_m=inside_area / top, width_m=top, **split)

    out = ~down_inside
    remap = np.where(out, np.cumsum(out) - 1, -1)  # raw points outside whose voxel is inside: −1
    skeleton, unfit = _skeleton(down[out], points[~inside], remap[voxel[~inside]], footprint[~inside], frame.camera_position[:2], box, config, down)
    # A stub is straight, and so is any outside part shorter than a stub's reach: the end of a
    # rod lying along a wall's rim, a sliver over it wider than it sticks out, gives the graph
    # a few sections only (PUF-700 in 300x220x80 on MuJoCo: 30 mm along the +x rim, 12 mm out).
    short = skeleton is not None and (skeleton.method == "stub" or skeleton.length_m < config.stub_max_m)
    minimum = 3 if short else config.min_sections + 2
    if skeleton is None or len(skeleton.points) < minimum:
        return Perception(False, "too few object points outside the box to form a skeleton", polar_unfit=unfit, **split)
    first, last = skeleton.points[0, :2], skeleton.points[-1, :2]
    if outside_distance(np.array([last]), box)[0] < outside_distance(np.array([first]), box)[0]:
        skeleton = skeleton.reversed()
    width = skeleton.width_m
    if not width > 0:  # a sliver along an occlusion's edge: no sections across it
        return Perception(False, "the object's part outside the box is too thin to measure its width", polar_unfit=unfit, **split)
    centre_line = skeleton.points.copy()
    centre_line[:, 2] -= width / 2
    length = float(cumulative_length(centre_line)[-1]) + inside_area / width
    return Perception(
        True, "", skeleton=centre_line, length_m=length, width_m=width, method=skeleton.method,
        inner_boundary=skeleton.inner, outer_boundary=skeleton.outer, polar_unfit=unfit, **split,
    )


def _inside_area(down_inside: np.ndarray, voxel_m: float) -> float:
    """The top-view area (m²) of the packed part, from the occupied cells of the voxel grid."""
    if len(down_inside) == 0:
        return 0.0
    return len(Cells.of(down_inside[:, :2], voxel_m)) * voxel_m**2
