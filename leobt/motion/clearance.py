"""Clearance of a motion from the object's centre line and from the box walls.

The walls are the box outline in {F_B}: the inner faces at x = ±l_B/2 and y = ±w_B/2, each
``wall_thickness_m`` thick outwards, from the floor z = 0 to the rim z = h_B. Distances are
from the tool point (the pose's position) to the skeleton polyline and to the wall solids.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from leobt.catalog import WALL_THICKNESS_M, Box
from leobt.motion.errors import MotionError
from leobt.motion.polyline import distance_to_polyline
from leobt.motion.trajectory import Trajectory

CHECK_RATE_HZ = 250.0
"""Rate at which a trajectory is sampled for a clearance check."""


def wall_solids(box: Box, wall_thickness_m: float = WALL_THICKNESS_M) -> tuple[np.ndarray, np.ndarray]:
    """The four walls as axis-aligned boxes: lower corners (4, 3) and upper corners (4, 3)."""
    slabs = box.wall_slabs(wall_thickness_m)
    return np.array([lower for _, lower, _ in slabs]), np.array([upper for _, _, upper in slabs])


def distance_to_walls(points: np.ndarray, box: Box, wall_thickness_m: float = WALL_THICKNESS_M) -> np.ndarray:
    """For (n, 3) points, the distance to the nearest wall solid (0 inside a wall)."""
    lower, upper = wall_solids(box, wall_thickness_m)
    points = np.atleast_2d(points)[:, None, :]
    gap = np.maximum(np.maximum(lower[None] - points, points - upper[None]), 0.0)
    return np.linalg.norm(gap, axis=2).min(axis=1)


@dataclass(frozen=True)
class ClearanceReport:
    """The closest approach of a motion: to the object's centre line and to the walls (m),
    with the index of the sample where each happens."""

    object_m: float
    object_sample: int
    wall_m: float
    wall_sample: int

    def require(self, object_m: float, wall_m: float) -> None:
        """Raise MotionError if the motion comes closer than ``object_m`` to the object or
        ``wall_m`` to a wall."""
        if self.object_m < object_m:
            raise MotionError(
                f"the motion comes {self.object_m * 1e3:.1f} mm from the object's centre line "
                f"(sample {self.object_sample}), closer than the {object_m * 1e3:.1f} mm required"
            )
        if self.wall_m < wall_m:
            raise MotionError(
                f"the motion comes {self.wall_m * 1e3:.1f} mm from a box wall (sample {self.wall_sample}), "
                f"closer than the {wall_m * 1e3:.1f} mm required"
            )


def check_clearance(
    motion: Trajectory | np.ndarray,
    curve: np.ndarray,
    box: Box,
    wall_thickness_m: float = WALL_THICKNESS_M,
) -> ClearanceReport:
    """The clearance of a trajectory (sampled at 250 Hz) or of (n, ≥3) positions from the
    curve (K, 3) — the object's skeleton or the template — and from the box walls."""
    if isinstance(motion, Trajectory):
        points = motion.samples(CHECK_RATE_HZ).position[:, :3]
    else:
        points = np.atleast_2d(np.asarray(motion, dtype=float))[:, :3]
    to_object = distance_to_polyline(points, np.asarray(curve, dtype=float))
    to_walls = distance_to_walls(points, box, wall_thickness_m)
    i, k = int(np.argmin(to_object)), int(np.argmin(to_walls))
    return ClearanceReport(float(to_object[i]), i, float(to_walls[k]), k)
