"""Self-filtering: the grippers in view removed from where the arms' kinematics put them.

A robot knows where its grippers are when a frame is taken, so it need not guess them from the
depth image (a robot self-filter). From the top view a gripper hides everything under its palm,
and it and the arm behind it fill the column above its fingers' tips; a point is the gripper's
when its xy lies in the gripper's rectangle (at the tool's yaw, grown by a margin) and it is
higher than the fingers' tips less the margin. What is held between the jaws goes with it: the
object's skeleton bridges that gap as it bridges any occlusion.
"""

from __future__ import annotations

import numpy as np


def on_tools(points: np.ndarray, tools: np.ndarray, margin_m: float) -> np.ndarray:
    """(n,) True for the points (n, 3) within any gripper of ``tools`` (k, 7; see DepthFrame)."""
    points = np.asarray(points, dtype=float)
    hit = np.zeros(len(points), dtype=bool)
    for x, y, z, theta, half_length, half_width, reach_below in np.asarray(tools, dtype=float):
        c, s = np.cos(theta), np.sin(theta)
        dx, dy = points[:, 0] - x, points[:, 1] - y
        along, across = c * dx + s * dy, -s * dx + c * dy
        hit |= (
            (np.abs(along) <= half_length + margin_m)
            & (np.abs(across) <= half_width + margin_m)
            & (points[:, 2] >= z - reach_below - margin_m)
        )
    return hit
