"""What both engines' cantilever measurements share: the clamp height and the result."""

from __future__ import annotations

from dataclasses import dataclass

CLAMP_HEIGHT_M = 1.0  # high enough above the table that the drooping tip never touches it


@dataclass(frozen=True)
class CantileverResult:
    """The tip's droop below the clamp (m), the simulated time to rest and the real-time factor."""

    droop_m: float
    settle_s: float
    real_time_factor: float
