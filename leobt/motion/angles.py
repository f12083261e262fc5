"""θ unwrapping: the tool turns the short way, never the long way round.

Ruckig plans θ as a plain number, so a goal of −170° from 170° would turn 340°. Each target θ
is replaced by the equivalent angle nearest to the previous one (170° → 190°: a 20° turn).
"""

from __future__ import annotations

import math

import numpy as np


def nearest_equivalent(reference: float, theta: float) -> float:
    """The angle θ + 2πk closest to ``reference``."""
    return reference + math.remainder(theta - reference, 2 * math.pi)


def unwrap_waypoints(waypoints: np.ndarray) -> np.ndarray:
    """A copy of (N, 4) poses whose θ column turns at most π between consecutive poses."""
    out = np.array(waypoints, dtype=float)
    for k in range(1, len(out)):
        out[k, 3] = nearest_equivalent(out[k - 1, 3], out[k, 3])
    return out
