"""The hybrid geometric model: the online P and P^O with the offline template P*.

Holds the split s, the correspondences p̂_i on P^O, the shape difference e, and P completed
with the template: the template points p*_1 … p*_s that no observed point of P lies near
(within d_O in the top view) stand in for the packed part the grippers occlude, as the
paper's reference point generator does.

The split point p*_s is where P ends on the template (paper, section Modeling): walking the
template from p*_1, the last point with a point of P within d_O/2 of it in the top view,
across unseen runs no longer than ``OCCLUSION_GAP_WIDTHS``·d_O (a gripper pressing or hovering
over the packed part hides ~30 mm of it). The catalogue length less the length seen outside
(``split_index``) is an upper bound on it, taken when it is smaller: it over-reads whenever
part of the tail is out of view (a stiff tail standing over the rim above the camera's view:
PEF-972 after its first cycle reads s = 68 that way, where P ends at p*_45).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from leobt.geometry.correspondence import correspondences, split_index
from leobt.geometry.shape_difference import ShapeDifference, shape_difference
from leobt.geometry.template import Template
from leobt.perception.pipeline import Perception

OCCLUSION_GAP_WIDTHS = 2.0  # the longest unseen run of the packed part, in object widths d_O


def packed_split(gap_m: np.ndarray, template: Template) -> int:
    """How many template points P covers from p*_1: up to the last one with P within d_O/2
    (``gap_m``: each point's top-view distance to P), across unseen runs of at most
    ``OCCLUSION_GAP_WIDTHS``·d_O of arc."""
    covered = np.nonzero(gap_m <= template.leo.width_m / 2)[0]
    if not len(covered):
        return 0
    steps = np.diff(template.arclength[covered])
    breaks = np.nonzero(steps > OCCLUSION_GAP_WIDTHS * template.leo.width_m)[0]
    first_run_end = covered[breaks[0]] if len(breaks) else covered[-1]
    start_gap = template.arclength[covered[0]]
    return int(first_run_end) + 1 if start_gap <= OCCLUSION_GAP_WIDTHS * template.leo.width_m else 0


@dataclass(frozen=True)
class HybridModel:
    """P (inside points), P^O (skeleton), P* (template) and what relates them."""

    inside_points: np.ndarray  # P (K, 3)
    skeleton: np.ndarray  # P^O (N, 3), last point the free end p^O_N
    template: Template  # P*
    s: int  # the split: p*_1 … p*_s are packed (P ends at p*_s)
    corresponding: np.ndarray  # p̂_i (M, 3), NaN for i ≤ s
    difference: ShapeDifference
    occluded: np.ndarray  # (s,) bool: p*_i with no point of P near it
    outside_count: int  # object points seen outside the box

    @classmethod
    def build(cls, perception: Perception, template: Template) -> HybridModel:
        """The model of one perception; the perception must be ``ok``."""
        if not perception.ok:
            raise ValueError(f"cannot build a hybrid model from a failed perception: {perception.reason}")
        skeleton = perception.skeleton
        gap = np.full(template.count, np.inf)
        if len(perception.inside_points):
            gap = cKDTree(perception.inside_points[:, :2]).query(template.points[:, :2])[0]
        # No skeleton outside: everything is packed (split_index would leave p*_M unpacked, e_out NaN).
        if len(skeleton) >= 2:
            s = min(packed_split(gap, template), split_index(template.length_to_end, perception.outside_length_m))
            corresponding = correspondences(template.length_to_end, skeleton)
        else:
            s = template.count
            corresponding = np.full(template.points.shape, np.nan)
        difference = shape_difference(perception.inside_points, template.points, s, corresponding)
        occluded = gap[:s] > template.leo.width_m
        return cls(
            inside_points=perception.inside_points,
            skeleton=skeleton,
            template=template,
            s=s,
            corresponding=corresponding,
            difference=difference,
            occluded=occluded,
            outside_count=len(perception.outside_points),
        )

    @property
    def completed_inside(self) -> np.ndarray:
        """P with its occluded part replaced by the template points p*_i (i ≤ s) it lacks."""
        return np.vstack([self.inside_points, self.template.points[: self.s][self.occluded]])

    @property
    def nothing_outside(self) -> bool:
        """The planner's stop condition: no object point remains outside the box."""
        return self.outside_count == 0
