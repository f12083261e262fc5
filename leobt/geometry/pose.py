"""4-DOF end-effector poses x = [x, y, z, θ] in the box frame {F_B}, tool pointing down.

θ is the tool's rotation about the vertical, measured from i_B towards j_B; leobt aligns the
tool's x-axis with the object's tangent, so a parallel gripper's jaws close across the object.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Pose4:
    """An end-effector pose [x, y, z, θ]: metres and radians, box frame."""

    x: float
    y: float
    z: float
    theta: float

    @classmethod
    def from_array(cls, values: np.ndarray | list[float]) -> Pose4:
        x, y, z, theta = (float(v) for v in values)
        return cls(x, y, z, theta)

    def as_array(self) -> np.ndarray:
        return np.array([self.x, self.y, self.z, self.theta])

    @property
    def position(self) -> np.ndarray:
        return np.array([self.x, self.y, self.z])

    def with_z(self, z: float) -> Pose4:
        return Pose4(self.x, self.y, z, self.theta)

    def __str__(self) -> str:
        return (
            f"[{self.x * 1e3:.1f}, {self.y * 1e3:.1f}, {self.z * 1e3:.1f}] mm, "
            f"θ {math.degrees(self.theta):.1f}°"
        )


def wrap_angle(theta: float) -> float:
    """θ wrapped into (−π, π]."""
    return math.atan2(math.sin(theta), math.cos(theta))


def gripper_yaw(tangent_xy: np.ndarray) -> float:
    """θ for a tangent direction; a parallel gripper is symmetric, so θ and θ+π grip alike and
    the one in (−π/2, π/2] is returned (never the long way round)."""
    theta = math.atan2(float(tangent_xy[1]), float(tangent_xy[0]))
    if theta > math.pi / 2:
        theta -= math.pi
    elif theta <= -math.pi / 2:
        theta += math.pi
    return theta
