"""What a parallel gripper encloses: the test that decides whether closing grasps the object.

The gripper points down at the tool pose [x, y, z, θ]; its jaws close across the tool's y-axis
(the tool's x-axis lies along the object's tangent, see leobt.geometry.pose). The space between
the open jaws is a box in the tool frame: |x| ≤ length/2 along the jaws, |y| ≤ opening/2 between
them, and from ``reach_below`` under the tool point to ``reach_above`` over it. A segment is
enclosed when a point of its centre line lies in that box.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from leobt.geometry.pose import Pose4


@dataclass(frozen=True)
class JawSpace:
    """The space between a parallel gripper's open jaws, in the tool frame (m)."""

    length_m: float
    opening_m: float
    reach_below_m: float
    reach_above_m: float

    def to_tool(self, tool: Pose4, points: np.ndarray) -> np.ndarray:
        """Points (N, 3) of the box frame in the tool frame (x along the jaws, z up)."""
        c, s = math.cos(tool.theta), math.sin(tool.theta)
        relative = np.asarray(points, dtype=float) - tool.position
        return np.column_stack(
            [c * relative[:, 0] + s * relative[:, 1], -s * relative[:, 0] + c * relative[:, 1], relative[:, 2]]
        )

    def top_view(self, tool: Pose4, finger_thickness_m: float, palm_overhang_m: float) -> np.ndarray:
        """The gripper as a frame's ``tools`` row (DepthFrame): the tool pose, half the palm's
        length and width (the jaws' plus the fingers and the palm's overhang), reach below."""
        return np.array([
            *tool.as_array(),
            self.length_m / 2 + palm_overhang_m,
            self.opening_m / 2 + finger_thickness_m + palm_overhang_m,
            self.reach_below_m,
        ])

    def body_radius(self, finger_thickness_m: float, palm_overhang_m: float) -> float:
        """How far the gripper's palm reaches horizontally from the tool point (its corner)."""
        row = self.top_view(Pose4(0.0, 0.0, 0.0, 0.0), finger_thickness_m, palm_overhang_m)
        return float(math.hypot(row[4], row[5]))

    def contains(self, tool: Pose4, points: np.ndarray) -> np.ndarray:
        """(N,) True for the points between the jaws."""
        local = self.to_tool(tool, points)
        return (
            (np.abs(local[:, 0]) <= self.length_m / 2)
            & (np.abs(local[:, 1]) <= self.opening_m / 2)
            & (local[:, 2] >= -self.reach_below_m)
            & (local[:, 2] <= self.reach_above_m)
        )


def enclosed_segments(jaws: JawSpace, tool: Pose4, nodes: np.ndarray, samples_per_segment: int = 5) -> np.ndarray:
    """Indices of the segments whose centre line passes between the jaws, nearest the tool first.

    ``nodes`` are the (n+1, 3) segment end points; each segment is sampled at
    ``samples_per_segment`` points so a jaw shorter than a segment still finds it.
    """
    nodes = np.asarray(nodes, dtype=float)
    fractions = (np.arange(samples_per_segment) + 0.5) / samples_per_segment
    samples = nodes[:-1, None, :] + fractions[None, :, None] * (nodes[1:] - nodes[:-1])[:, None, :]
    inside = jaws.contains(tool, samples.reshape(-1, 3)).reshape(len(nodes) - 1, samples_per_segment)
    found = np.flatnonzero(inside.any(axis=1))
    centres = (nodes[found] + nodes[found + 1]) / 2
    return found[np.argsort(np.linalg.norm(centres - tool.position, axis=1), kind="stable")]
