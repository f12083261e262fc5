"""The hybrid geometric model: the online P and P^O with the offline template P*.

Holds the split s (template points farther from p*_M than the length of object still
outside, ``split_index``), the correspondences p̂_i on P^O, the shape difference e, and P
completed with the template: the template points p*_1 … p*_s that no observed point of P lies
near (within d_O in the top view) stand in for the packed part the grippers occlude, as the
paper's reference point generator does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from leobt.geometry.correspondence import correspondences, split_index
from leobt.geometry.shape_difference import ShapeDifference, shape_difference
from leobt.geometry.template import Template
from leobt.perception.pipeline import Perception


@dataclass(frozen=True)
class HybridModel:
    """P (inside points), P^O (skeleton), P* (template) and what relates them."""

    inside_points: np.ndarray  # P (K, 3)
    skeleton: np.ndarray  # P^O (N, 3), last point the free end p^O_N
    template: Template  # P*
    s: int  # the split: p*_1 … p*_s are packed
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
        # No skeleton outside: everything is packed (split_index would leave p*_M unpacked, e_out NaN).
        s = split_index(template.length_to_end, perception.outside_length_m) if len(skeleton) >= 2 else template.count
        if len(skeleton) >= 2:
            corresponding = correspondences(template.length_to_end, skeleton)
        else:
            corresponding = np.full(template.points.shape, np.nan)
        difference = shape_difference(perception.inside_points, template.points, s, corresponding)
        packed = template.points[:s]
        occluded = np.ones(s, dtype=bool)
        if s and len(perception.inside_points):
            gap = cKDTree(perception.inside_points[:, :2]).query(packed[:, :2])[0]
            occluded = gap > template.leo.width_m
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
