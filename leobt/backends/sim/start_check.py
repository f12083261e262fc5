"""Whether a trajectory starts where a simulated arm is, as both engines check before running it."""

from __future__ import annotations

import math

import numpy as np

START_TOLERANCE_M = 0.005
START_TOLERANCE_RAD = 0.05
"""How far a trajectory's start may be from the arm's pose (a plan made from a stale pose)."""


def start_offset(start: np.ndarray, poses: np.ndarray) -> tuple[float, float]:
    """(distance in m, turn in rad) of a start [x, y, z, θ] from the arm's poses (k, 4), the
    measured and the commanded one: x-y, z and θ each from the nearer of them, since a press
    stops on the object above its setpoint and the held rod pushes the gripper aside."""
    start, poses = np.asarray(start, dtype=float), np.atleast_2d(np.asarray(poses, dtype=float))
    horizontal = float(np.min(np.linalg.norm(start[:2] - poses[:, :2], axis=1)))
    vertical = float(np.min(np.abs(start[2] - poses[:, 2])))
    turn = float(np.min(np.abs(np.remainder(start[3] - poses[:, 3] + math.pi, 2 * math.pi) - math.pi)))
    return math.hypot(horizontal, vertical), turn
