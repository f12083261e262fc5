"""Per-axis kinematic limits for the 4-DOF pose [x, y, z, θ].

Every trajectory in leobt is jerk-limited: the limits below are what ruckig plans with and
what the tests check at every sample. The defaults are UR3-like Cartesian limits, modest
enough for a foam rod held in a parallel gripper.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from leobt.motion.errors import MotionError

AXES = ("x", "y", "z", "θ")
"""Axis names in pose order, used in error messages."""

Tuple4 = tuple[float, float, float, float]


@dataclass(frozen=True)
class MotionLimits:
    """Velocity, acceleration and jerk limits per axis [x, y, z, θ].

    Units: m/s, m/s², m/s³ for x, y, z; rad/s, rad/s², rad/s³ for θ. All must be positive
    and finite; a bad value raises MotionError naming the quantity and the axis.
    """

    velocity: Tuple4 = (0.25, 0.25, 0.25, 1.5)
    acceleration: Tuple4 = (1.0, 1.0, 1.0, 3.0)
    jerk: Tuple4 = (5.0, 5.0, 5.0, 15.0)

    def __post_init__(self) -> None:
        for name in ("velocity", "acceleration", "jerk"):
            values = getattr(self, name)
            if len(values) != 4:
                raise MotionError(f"{name} limits need 4 values [x, y, z, θ], got {len(values)}")
            cleaned = tuple(float(v) for v in values)
            for axis, value in zip(AXES, cleaned):
                if not (math.isfinite(value) and value > 0):
                    raise MotionError(f"{name} limit for axis {axis} must be positive and finite, got {value!r}")
            object.__setattr__(self, name, cleaned)

    @property
    def max_velocity(self) -> np.ndarray:
        return np.array(self.velocity)

    @property
    def max_acceleration(self) -> np.ndarray:
        return np.array(self.acceleration)

    @property
    def max_jerk(self) -> np.ndarray:
        return np.array(self.jerk)

    def scaled(self, factor: float) -> MotionLimits:
        """The limits of the same motion run ``factor`` times as fast.

        Velocity scales by factor, acceleration by factor², jerk by factor³: a path planned
        with the scaled limits has the same shape and lasts 1/factor as long (a speed slider).
        """
        if not (math.isfinite(factor) and factor > 0):
            raise MotionError(f"limit scale factor must be positive and finite, got {factor!r}")
        return MotionLimits(
            velocity=tuple(v * factor for v in self.velocity),
            acceleration=tuple(a * factor**2 for a in self.acceleration),
            jerk=tuple(j * factor**3 for j in self.jerk),
        )
