"""The UR3's kinematics from its published Denavit-Hartenberg parameters (numpy only).

Universal Robots publish the UR3's standard DH parameters (d1 = 0.1519, a2 = −0.24365,
a3 = −0.21325, d4 = 0.11235, d5 = 0.08535, d6 = 0.0819 m; α = π/2, 0, 0, π/2, −π/2, 0) and its
link masses. Each engine builds its arm model from these; inverse kinematics is the closed-form
solution of the 6R arm with a spherical-offset wrist (up to 8 solutions), the one nearest the
current joints is taken so the arm follows a Cartesian trajectory without flipping.

Frames: the base frame has z up with joint 1 about it. The tool points down (flange z = −k_B)
and its x-axis is at yaw θ in the box frame, so a 4-DOF pose [x, y, z, θ] is a full pose.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

D = np.array([0.1519, 0.0, 0.0, 0.11235, 0.08535, 0.0819])
A = np.array([0.0, -0.24365, -0.21325, 0.0, 0.0, 0.0])
ALPHA = np.array([math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0])
LINK_MASSES_KG = np.array([2.0, 3.42, 1.26, 0.8, 0.8, 0.35])
LINK_RADII_M = np.array([0.045, 0.045, 0.038, 0.032, 0.032, 0.032])
"""Radii of the simple collision capsules, from the UR3's published outline drawing (tube diameters)."""
JOINT_LIMIT_RAD = 2 * math.pi
REACH_M = 0.5


def dh_transform(index: int, q: float) -> np.ndarray:
    """A_i = Rz(q)·Tz(d_i)·Tx(a_i)·Rx(α_i)."""
    c, s = math.cos(q), math.sin(q)
    ca, sa = math.cos(ALPHA[index]), math.sin(ALPHA[index])
    return np.array(
        [
            [c, -s * ca, s * sa, A[index] * c],
            [s, c * ca, -c * sa, A[index] * s],
            [0.0, sa, ca, D[index]],
            [0.0, 0.0, 0.0, 1.0],
        ]
    )


def fixed_part(index: int) -> tuple[np.ndarray, np.ndarray]:
    """The constant part Tz(d_i)·Tx(a_i)·Rx(α_i) of A_i as (translation, roll about x)."""
    return np.array([A[index], 0.0, D[index]]), float(ALPHA[index])


def forward(q: np.ndarray) -> list[np.ndarray]:
    """The frames 1..6 (flange last) in the base frame for joint angles q (6,)."""
    frames, transform = [], np.eye(4)
    for index in range(6):
        transform = transform @ dh_transform(index, float(q[index]))
        frames.append(transform)
    return frames


def inverse(target: np.ndarray) -> np.ndarray:
    """(k, 6) joint solutions, k <= 8, placing the flange at ``target`` (4x4, base frame)."""
    d4, d6 = D[3], D[5]
    a2, a3 = A[1], A[2]
    wrist = target @ np.array([0.0, 0.0, -d6, 1.0])
    radius = math.hypot(wrist[0], wrist[1])
    if radius < abs(d4):
        return np.empty((0, 6))
    solutions = []
    base_angle = math.atan2(wrist[1], wrist[0]) + math.pi / 2
    offset = math.acos(d4 / radius)
    for q1 in (base_angle + offset, base_angle - offset):
        s1, c1 = math.sin(q1), math.cos(q1)
        cos5 = (target[0, 3] * s1 - target[1, 3] * c1 - d4) / d6
        if abs(cos5) > 1.0 + 1e-12:
            continue
        for q5 in (math.acos(min(1.0, cos5)), -math.acos(min(1.0, cos5))):
            s5 = math.sin(q5)
            if abs(s5) < 1e-9:
                q6 = 0.0  # wrist singularity: joints 4 and 6 align; any split works
            else:
                q6 = math.atan2(
                    (-target[0, 1] * s1 + target[1, 1] * c1) / s5, (target[0, 0] * s1 - target[1, 0] * c1) / s5
                )
            t14 = np.linalg.inv(dh_transform(0, q1)) @ target @ np.linalg.inv(dh_transform(4, q5) @ dh_transform(5, q6))
            p13 = t14 @ np.array([0.0, -d4, 0.0, 1.0])
            distance = math.hypot(p13[0], p13[1])
            cos3 = (distance**2 - a2**2 - a3**2) / (2 * a2 * a3)
            if abs(cos3) > 1.0:
                continue
            for q3 in (math.acos(cos3), -math.acos(cos3)):
                q2 = -math.atan2(p13[1], -p13[0]) + math.asin(a3 * math.sin(q3) / distance)
                t34 = np.linalg.inv(dh_transform(1, q2) @ dh_transform(2, q3)) @ t14
                q4 = math.atan2(t34[1, 0], t34[0, 0])
                solutions.append([q1, q2, q3, q4, q5, q6])
    result = np.array(solutions).reshape(-1, 6)
    return (result + math.pi) % (2 * math.pi) - math.pi


def nearest_solution(target: np.ndarray, current: np.ndarray) -> np.ndarray | None:
    """The IK solution closest to ``current`` (each joint unwrapped towards it), or None."""
    solutions = inverse(target)
    if solutions.size == 0:
        return None
    unwrapped = current + (solutions - current + math.pi) % (2 * math.pi) - math.pi
    return unwrapped[int(np.argmin(np.abs(unwrapped - current).max(axis=1)))]


@dataclass(frozen=True)
class ArmMount:
    """Where a UR3 stands in the box frame (base position, yaw) and its tool offset below the flange."""

    base_m: tuple[float, float, float]
    yaw_rad: float
    tool_length_m: float

    @property
    def T_box_base(self) -> np.ndarray:
        c, s = math.cos(self.yaw_rad), math.sin(self.yaw_rad)
        transform = np.eye(4)
        transform[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
        transform[:3, 3] = self.base_m
        return transform

    def flange_target(self, pose: np.ndarray) -> np.ndarray:
        """The flange pose (4x4, base frame) that puts the tool point at a box-frame [x, y, z, θ]."""
        x, y, z, theta = (float(v) for v in pose)
        c, s = math.cos(theta), math.sin(theta)
        flange = np.eye(4)
        flange[:3, :3] = np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])
        flange[:3, 3] = [x, y, z + self.tool_length_m]
        return np.linalg.inv(self.T_box_base) @ flange

    def solve(self, pose: np.ndarray, current: np.ndarray) -> np.ndarray | None:
        """Joint angles for a box-frame tool pose nearest ``current``, or None when out of reach."""
        return nearest_solution(self.flange_target(pose), current)

    def tool_pose(self, q: np.ndarray) -> np.ndarray:
        """The box-frame tool pose [x, y, z, θ] of joint angles q (forward kinematics)."""
        flange = self.T_box_base @ forward(q)[-1]
        point = flange @ np.array([0.0, 0.0, self.tool_length_m, 1.0])
        return np.array([point[0], point[1], point[2], math.atan2(flange[1, 0], flange[0, 0])])


def mount_facing(base_m: tuple[float, float, float], towards_xy: tuple[float, float], tool_length_m: float) -> ArmMount:
    """An arm whose base x-axis points away from ``towards_xy`` (UR arms reach along their −x)."""
    yaw = math.atan2(base_m[1] - towards_xy[1], base_m[0] - towards_xy[0])
    return ArmMount(base_m, yaw, tool_length_m)
