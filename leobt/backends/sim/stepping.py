"""How a simulator's physics steps fit in one control period (one tree tick)."""

from __future__ import annotations


class ControlStepping:
    """For engine options with a physics step ``dt`` and a control rate ``control_hz``."""

    dt: float
    control_hz: float

    @property
    def substeps(self) -> int:
        """Physics steps per control period (at least one)."""
        return max(1, round(1.0 / (self.control_hz * self.dt)))

    @property
    def control_period_s(self) -> float:
        """The control period: a whole number of physics steps."""
        return self.substeps * self.dt
