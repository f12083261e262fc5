"""The foam's stress relaxation in bending: a standard linear solid at every rod joint.

A foam held bent does not keep pushing back with E·I/R: its polymer creeps, and part of the
bending moment relaxes while the bend is held (the paper's E is measured at once, by a droop).
Each joint's spring is split into an equilibrium branch, a fraction 1 − f of its stiffness k
resting straight, and a Maxwell branch, f·k, resting at a shape m that creeps towards the
joint's present bend θ with time constant τ (dm/dt = (θ − m)/τ). Their sum is one spring of
stiffness k resting at f·m, which is how the engines apply it. Held bent for long, the moment
falls to (1 − f)·k·θ; let go, the rod springs back by the unrelaxed part at once and recovers
the rest over ~τ. Bends are rotation vectors (one per joint, in the joint's frame).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from leobt.catalog import Material


@dataclass(frozen=True)
class StressRelaxation:
    """f, the fraction of the bending stiffness that relaxes, and τ (s), how fast it does."""

    fraction: float
    time_s: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.fraction) and 0.0 <= self.fraction < 1.0):
            raise ValueError(f"the relaxing fraction must be in [0, 1), got {self.fraction!r}")
        if not (math.isfinite(self.time_s) and self.time_s > 0.0):
            raise ValueError(f"the relaxation time must be positive, got {self.time_s!r}")

    @classmethod
    def of_material(cls, material: Material) -> StressRelaxation:
        """The material's relaxation (leobt.catalog.Material: f = 0 for a linear-elastic one)."""
        return cls(material.relaxing_fraction, material.relaxation_time_s)

    @property
    def active(self) -> bool:
        return self.fraction > 0.0

    def relaxed_moment_ratio(self, held_s: float) -> float:
        """M(t)/M(0) of a bend held fixed for ``held_s``: 1 − f·(1 − exp(−t/τ))."""
        return 1.0 - self.fraction * (1.0 - math.exp(-held_s / self.time_s))


class RelaxingRests:
    """The Maxwell branches' rest bends m of a chain's joints, advanced as the bends change."""

    def __init__(self, relaxation: StressRelaxation, joints: int, dimensions: int) -> None:
        self.relaxation = relaxation
        self.rests = np.zeros((joints, dimensions))

    def advance(self, bends: np.ndarray, dt: float) -> np.ndarray:
        """Creep the rests towards ``bends`` (joints, dimensions) over ``dt`` (exactly, for bends
        held over the step); return the springs' rest bends f·m."""
        weight = 1.0 - math.exp(-dt / self.relaxation.time_s)
        self.rests += (np.asarray(bends, dtype=float) - self.rests) * weight
        return self.relaxation.fraction * self.rests
