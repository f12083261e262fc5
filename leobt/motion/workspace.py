"""The configured workspace: an axis-aligned box of allowed tool positions in {F_B}.

A target or a planned motion outside it is refused before anything moves, with the pose, the
axis and the bound in the message.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from leobt.motion.errors import MotionError
from leobt.motion.limits import AXES


@dataclass(frozen=True)
class Workspace:
    """Allowed positions ``lower`` ≤ [x, y, z] ≤ ``upper`` (m, box frame) and optionally
    ``theta_range`` = (θ_min, θ_max) in rad (θ as planned, i.e. unwrapped)."""

    lower: tuple[float, float, float]
    upper: tuple[float, float, float]
    theta_range: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        lower = tuple(float(v) for v in self.lower)
        upper = tuple(float(v) for v in self.upper)
        if len(lower) != 3 or len(upper) != 3:
            raise MotionError("a workspace needs 3 lower and 3 upper bounds [x, y, z]")
        for axis, lo, hi in zip(AXES, lower, upper):
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise MotionError(f"workspace axis {axis}: lower bound {lo!r} must be below upper bound {hi!r}")
        if self.theta_range is not None:
            lo, hi = (float(v) for v in self.theta_range)
            if not lo < hi:
                raise MotionError(f"workspace θ range: lower bound {lo!r} must be below upper bound {hi!r}")
            object.__setattr__(self, "theta_range", (lo, hi))
        object.__setattr__(self, "lower", lower)
        object.__setattr__(self, "upper", upper)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Lower and upper bounds as (4,) arrays; θ is unbounded without a θ range."""
        t_lo, t_hi = self.theta_range if self.theta_range is not None else (-math.inf, math.inf)
        return np.array([*self.lower, t_lo]), np.array([*self.upper, t_hi])

    def check(self, pose_array: np.ndarray, what: str = "pose") -> None:
        """Raise MotionError if any pose of a (4,) or (N, 4) array leaves the workspace."""
        poses = np.atleast_2d(np.asarray(pose_array, dtype=float))
        lower, upper = self.bounds
        low = poses < lower - 1e-12
        high = poses > upper + 1e-12
        if not (low.any() or high.any()):
            return
        row, axis = np.argwhere(low | high)[0]
        side, bound = ("below", lower[axis]) if low[row, axis] else ("above", upper[axis])
        label = f"{what} {row}" if len(poses) > 1 else what
        raise MotionError(
            f"{label} {_format_pose(poses[row])} is outside the workspace: axis {AXES[axis]} = "
            f"{_format_value(axis, poses[row, axis])} is {side} the bound {_format_value(axis, bound)}"
        )


def _format_value(axis: int, value: float) -> str:
    return f"{math.degrees(value):.1f}°" if axis == 3 else f"{value * 1e3:.1f} mm"


def _format_pose(pose: np.ndarray) -> str:
    return f"[{pose[0] * 1e3:.1f}, {pose[1] * 1e3:.1f}, {pose[2] * 1e3:.1f}] mm, θ {math.degrees(pose[3]):.1f}°"
