"""The template frames {F} and the object body frames {F_O} (paper, section Modeling).

Both have their z-axis pointing vertically down to the table. {F} at p*_i has its x-axis
towards p*_{i+1}; {F_O} at p^O_i has its y-axis orthogonal to the plane of k and the tangent
î (from p^O_i to p^O_{i+1}), which need not be horizontal, and x = y × z. Frames are returned as
rotation matrices whose columns are the axes in the box frame.
"""

from __future__ import annotations

import numpy as np

DOWN = np.array([0.0, 0.0, -1.0])


def _frames(points: np.ndarray) -> np.ndarray:
    """(N−1, 3, 3) frames with z down and x the horizontal part of the tangent p_{i+1} − p_i."""
    points = np.asarray(points, dtype=float)
    if len(points) < 2:
        raise ValueError("frames need at least two points")
    tangent = np.diff(points, axis=0)
    y_axis = np.cross(DOWN, tangent)
    norm = np.linalg.norm(y_axis, axis=1, keepdims=True)
    if np.any(norm < 1e-12):
        raise ValueError("a tangent is vertical or zero: consecutive points must differ horizontally")
    y_axis /= norm
    z_axis = np.broadcast_to(DOWN, y_axis.shape)
    x_axis = np.cross(y_axis, z_axis)
    return np.stack([x_axis, y_axis, z_axis], axis=2)


def template_frames(template_points: np.ndarray) -> np.ndarray:
    """{F} at p*_i, i = 1 … M−1 (the template is planar, so x points exactly to p*_{i+1})."""
    return _frames(template_points)


def object_frames(skeleton: np.ndarray) -> np.ndarray:
    """{F_O} = {i, j, k} at p^O_i, i = 1 … N−1; i is the tangent î projected on the table."""
    return _frames(skeleton)


def frame_yaw(frame: np.ndarray) -> float:
    """The heading of a frame's x-axis about the vertical, from i_B towards j_B."""
    return float(np.arctan2(frame[1, 0], frame[0, 0]))
