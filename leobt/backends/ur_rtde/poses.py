"""Poses both ways between leobt's box frame and a UR controller's base frame.

leobt speaks Pose4 ``[x, y, z, θ]`` in the box frame {F_B} with the tool pointing down; the
tool frame then has its z-axis along −k_B and its x-axis at θ from i_B. ur_rtde speaks TCP
poses ``[x, y, z, rx, ry, rz]`` (metres, rotation vector) in each arm's base frame. The
calibration gives ``T_box_base``, the arm's base frame in the box frame (4 x 4).

A tool pointing down is a half turn, where a rotation vector has two equal spellings (r and
−r); ``continuous_rotvec`` picks the one nearer to the previous command so a printed or logged
command stream does not flip sign between consecutive targets.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

from leobt.geometry.pose import Pose4

TOOL_DOWN = np.diag([1.0, -1.0, -1.0])
"""The tool frame at θ = 0 in the box frame: x along i_B, z pointing down."""


def yaw_matrix(theta: float) -> np.ndarray:
    """Rotation by θ about the vertical (3 x 3)."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def base_transform(position_m: np.ndarray, yaw_rad: float) -> np.ndarray:
    """T_box_base of an arm standing upright at ``position_m``, its base x-axis at ``yaw_rad``."""
    transform = np.eye(4)
    transform[:3, :3] = yaw_matrix(yaw_rad)
    transform[:3, 3] = position_m
    return transform


def tool_transform(pose: Pose4) -> np.ndarray:
    """T_box_tool of a Pose4: the tool pointing down, its x-axis at θ."""
    transform = np.eye(4)
    transform[:3, :3] = yaw_matrix(pose.theta) @ TOOL_DOWN
    transform[:3, 3] = pose.position
    return transform


def continuous_rotvec(rotvec: np.ndarray, reference: np.ndarray | None) -> np.ndarray:
    """The spelling of the same rotation (r or r·(1 − 2π/|r|)) nearest to ``reference``."""
    rotvec = np.asarray(rotvec, dtype=float)
    angle = float(np.linalg.norm(rotvec))
    if reference is None or angle < 1e-9:
        return rotvec
    other = rotvec * (1.0 - 2.0 * math.pi / angle)
    if np.linalg.norm(other - reference) < np.linalg.norm(rotvec - reference):
        return other
    return rotvec


def pose4_to_tcp(pose: Pose4, T_box_base: np.ndarray, reference: np.ndarray | None = None) -> np.ndarray:
    """The ur_rtde TCP pose [x, y, z, rx, ry, rz] (base frame) of a box-frame Pose4.

    ``reference`` is the previous command's rotation vector, for a continuous spelling.
    """
    T_base_tool = np.linalg.inv(T_box_base) @ tool_transform(pose)
    rotvec = Rotation.from_matrix(T_base_tool[:3, :3]).as_rotvec()
    return np.concatenate([T_base_tool[:3, 3], continuous_rotvec(rotvec, reference)])


def tcp_to_box(tcp: np.ndarray, T_box_base: np.ndarray) -> np.ndarray:
    """T_box_tool (4 x 4) of a ur_rtde TCP pose read in the arm's base frame."""
    tcp = np.asarray(tcp, dtype=float)
    T_base_tool = np.eye(4)
    T_base_tool[:3, :3] = Rotation.from_rotvec(tcp[3:6]).as_matrix()
    T_base_tool[:3, 3] = tcp[:3]
    return T_box_base @ T_base_tool


def tcp_to_pose4(tcp: np.ndarray, T_box_base: np.ndarray) -> Pose4:
    """The box-frame Pose4 of a ur_rtde TCP pose: θ is the heading of the tool's x-axis."""
    T_box_tool = tcp_to_box(tcp, T_box_base)
    x, y, z = T_box_tool[:3, 3]
    theta = math.atan2(T_box_tool[1, 0], T_box_tool[0, 0])
    return Pose4(float(x), float(y), float(z), theta)


def tool_tilt(tcp: np.ndarray, T_box_base: np.ndarray) -> float:
    """The angle (rad) between the tool's z-axis and straight down: 0 for a Pose4."""
    z_axis = tcp_to_box(tcp, T_box_base)[:3, 2]
    return float(np.arccos(np.clip(-z_axis[2], -1.0, 1.0)))
