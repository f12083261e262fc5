"""The parameters of the perception pipeline, in one plain dataclass (SI units)."""

from __future__ import annotations

from dataclasses import dataclass

from leobt.catalog import WALL_THICKNESS_M
from leobt.errors import SpecError, did_you_mean

METHODS = ("auto", "polar", "graph")


@dataclass(frozen=True)
class PerceptionConfig:
    """Every threshold of ``perceive``; the defaults suit a top-view camera about a metre up.

    Heights are above the table (the box bottom, z = 0 of the box frame).
    """

    method: str = "auto"  # "auto" picks the skeleton method that fits; "polar" or "graph" forces one
    min_valid_fraction: float = 0.05  # below this share of pixels with a return: "no valid depth"
    # Table: a plane fitted to the points near z = 0 beside the box corrects a slightly wrong pose.
    fit_table_plane: bool = True
    plane_window_m: float = 0.015  # candidates for the fit lie this close to z = 0
    plane_threshold_m: float = 0.003  # RANSAC inlier distance
    plane_samples: int = 2000  # candidates are subsampled to about this many pixels
    plane_max_tilt_deg: float = 8.0  # a fitted plane tilted more than this is not the table
    # A candidate pixel needs min_support of its 4 neighbours to be candidates within this depth.
    support_jump_m: float = 0.008  # 0 keeps every pixel
    min_support: int = 2
    # Candidates are sought on every n-th pixel first, then in full near the hits: objects must
    # span more than 1.5 n pixels (a 30 mm rod 1.1 m below an L515: 12 px); 1 tests every pixel.
    coarse_stride_px: int = 4
    table_clearance_m: float = 0.006  # points lower than this are the table or the box floor
    # The ceiling: what is higher than h_B + this is cut (the arms above their grippers). A stiff
    # rod propped on the rim rises outside as a lever (PEF-972 in 270x207x80: its tail to
    # h_B + 0.47 m, 0.6 m beyond the rim), so the ceiling is high. The default camera (1.6 m up,
    # 70° wide) still sees 0.64 m either side of its axis at h_B + 0.6 m.
    max_height_above_box_m: float = 0.6
    # Grippers in a frame that carries the arms' tool poses (DepthFrame.tools) are removed with
    # this margin around them (perception/tools.py); frames without them use the climb rule below.
    tool_margin_m: float = 0.01
    # An object lying on the rim has its top below h_B + this; d_O (the object's top, which sets
    # the ceiling over the object) is estimated from the cells below it only, so neither a tail
    # in the air nor a palm over the box raises it.
    lying_top_above_box_m: float = 0.06
    # Above the object (grippers pressing or holding it): higher than d_O (2 d_O inside the box)
    # plus a margin, unless reached from the object's top-view cells by a climb (see ceiling.py).
    ceiling_cell_m: float = 0.008
    ceiling_margin_m: float = 0.005  # the margin is this plus ceiling_margin_ratio · d_O
    ceiling_margin_ratio: float = 0.1
    climb_slope_deg: float = 60.0  # the object rises no steeper than this onto the rim or a pass
    # Box walls: removed from the known box pose, wall thickness plus a margin.
    wall_thickness_m: float = WALL_THICKNESS_M
    wall_margin_m: float = 0.006
    rim_clearance_m: float = 0.008  # over a wall, points lower than h_B + this are the rim
    workspace_half_m: tuple[float, float] | None = None  # |x|, |y| limits of the view (None: all)
    border_px: int = 2  # object points this close to the image edge mean "cut by the border"
    # The paper's first step: a weighted (Gaussian) filter over neighbours, and voxel downsampling.
    voxel_m: float = 0.004
    smooth_radius_m: float = 0.008
    smooth_sigma_m: float = 0.004
    # Objects: connected pieces of the downsampled cloud, joined across gaps (occlusions).
    cluster_radius_m: float = 0.011
    min_cluster_points: int = 25
    max_gap_m: float = 0.2  # a pressing gripper, removed with its margin across the rod, hides ~0.13 m of it
    # Skeletons.
    polar_step_deg: float = 2.0  # the paper's fixed angular interval between rays
    polar_max_crossing_ratio: float = 3.0  # a ray crossing more than this many widths: not polar
    polar_min_crossing_deg: float = 60.0  # rays must cross the skeleton at least this steeply
    polar_max_radial_gap_m: float = 0.02  # a gap this wide along one ray: the ray meets it twice
    skeleton_smoothing: int = 2  # passes of a [1, 2, 1]/4 filter along the ordered skeleton
    graph_cell_m: float = 0.008  # top-view cells the geodesic graph is built on
    graph_step_m: float = 0.012  # arc length between skeleton points of the graph method
    graph_refinements: int = 1  # re-slicings across the centre line found so far
    min_sections: int = 4  # fewer skeleton sections than this is no skeleton
    stub_max_m: float = 0.08  # an outside part reaching no farther from its root is a straight stub
    sampling_correction: bool = True  # push the skeleton's ends out by half a pixel footprint (see docs)

    def __post_init__(self) -> None:
        if self.method not in METHODS:
            raise SpecError(
                f"perception method {self.method!r} is not one of {', '.join(METHODS)}"
                f"{did_you_mean(self.method, METHODS)}"
            )
