"""A UR3 in PyBullet: a URDF written from leobt.backends.sim.ur3, its joints set by inverse kinematics.

The URDF is generated from the published DH parameters (one link per DH frame, a capsule of
the UR3's tube radius between consecutive joint origins, the published link masses) and
loaded with a fixed base. The arm is kinematic: every physics step its joints are set to the
IK solution, nearest the previous one, of the pose its gripper is commanded to, as a UR
controller tracks a servoL stream. The gripper is the same constraint-driven body as without
arms, so the object is handled alike in both arm models; the arm adds reach and collisions.
"""

from __future__ import annotations

import math
import tempfile
from pathlib import Path

import numpy as np
import pybullet as p

from leobt.backends.pybullet.options import PyBulletOptionError
from leobt.backends.sim import ur3
from leobt.backends.sim.guards import mm_text

FLIP_RAD = 0.5
"""A joint jump between two trajectory samples 50 ms apart larger than this is a flip, refused."""
SAMPLE_STEP_S = 0.05


def urdf_text(name: str = "ur3") -> str:
    """A URDF of the UR3 from its DH parameters: six revolute joints, capsules, published masses."""
    lines = [f'<robot name="{name}">', _link("base_link", 2.0, (0.0, 0.0, 0.05), 0.064)]
    for index in range(6):
        segment = (ur3.A[index], 0.0, ur3.D[index])
        lines.append(_link(f"link{index + 1}", float(ur3.LINK_MASSES_KG[index]), segment, float(ur3.LINK_RADII_M[index])))
        if index == 0:
            xyz, roll = (0.0, 0.0, 0.0), 0.0
        else:
            translation, roll = ur3.fixed_part(index - 1)
            xyz = tuple(float(v) for v in translation)
        parent = "base_link" if index == 0 else f"link{index}"
        lines.append(
            f'<joint name="joint{index + 1}" type="revolute"><parent link="{parent}"/><child link="link{index + 1}"/>'
            f'<origin xyz="{xyz[0]:.6f} {xyz[1]:.6f} {xyz[2]:.6f}" rpy="{roll:.9f} 0 0"/><axis xyz="0 0 1"/>'
            f'<limit lower="{-ur3.JOINT_LIMIT_RAD:.6f}" upper="{ur3.JOINT_LIMIT_RAD:.6f}" effort="56" velocity="3.14"/></joint>'
        )
    lines.append("</robot>")
    return "\n".join(lines)


def _link(name: str, mass: float, segment: tuple[float, float, float], radius: float) -> str:
    """A link with a capsule from its origin to ``segment`` (its next joint), mass at the middle."""
    length = math.sqrt(sum(v * v for v in segment))
    middle = " ".join(f"{v / 2:.6f}" for v in segment)
    pitch = math.atan2(segment[0], segment[2])
    geometry = f'<capsule radius="{radius:.4f}" length="{max(length, 1e-3):.6f}"/>'
    origin = f'<origin xyz="{middle}" rpy="0 {pitch:.9f} 0"/>'
    inertia = mass * (3 * radius**2 + length**2) / 12
    return (
        f'<link name="{name}"><inertial><origin xyz="{middle}"/><mass value="{mass}"/>'
        f'<inertia ixx="{inertia:.6g}" iyy="{inertia:.6g}" izz="{mass * radius**2 / 2:.6g}" ixy="0" ixz="0" iyz="0"/>'
        f"</inertial><visual>{origin}<geometry>{geometry}</geometry><material name=\"grey\"><color rgba=\"0.7 0.7 0.75 1\"/></material></visual>"
        f"<collision>{origin}<geometry>{geometry}</geometry></collision></link>"
    )


class UR3Arm:
    """One UR3 standing in the cell, following its gripper's commanded pose."""

    def __init__(self, client: int, mount: ur3.ArmMount, home: np.ndarray, label: str) -> None:
        self.client, self.mount, self.label = client, mount, label
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / "ur3.urdf"
            path.write_text(urdf_text(), encoding="utf-8")
            orientation = p.getQuaternionFromEuler([0.0, 0.0, mount.yaw_rad])
            self.body = p.loadURDF(str(path), mount.base_m, orientation, useFixedBase=True, physicsClientId=client)
        self.joints = list(range(6))
        p.setJointMotorControlArray(self.body, self.joints, p.VELOCITY_CONTROL, forces=[0.0] * 6, physicsClientId=client)
        self.q = self._elbow_up(home)
        self.set_joints(self.q)

    def _elbow_up(self, pose: np.ndarray) -> np.ndarray:
        solutions = ur3.inverse(self.mount.flange_target(pose))
        if solutions.size == 0:
            raise PyBulletOptionError(f"the {self.label} UR3 cannot reach its home pose {np.round(pose[:3] * 1e3)} mm")
        elbows = [ur3.forward(q)[1][2, 3] for q in solutions]  # frame 2 ends the upper arm
        return solutions[int(np.argmax(elbows))]

    def set_joints(self, q: np.ndarray) -> None:
        for joint, angle in zip(self.joints, q):
            p.resetJointState(self.body, joint, float(angle), 0.0, physicsClientId=self.client)

    def follow(self, pose: np.ndarray) -> bool:
        """Set the joints for a commanded tool pose; False (joints unchanged) when out of reach."""
        q = self.mount.solve(pose, self.q)
        if q is None:
            return False
        self.q = q
        self.set_joints(q)
        return True

    def refusal(self, trajectory, arm_name: str) -> str:
        """Why the arm cannot follow a trajectory (a pose out of reach, a wrist flip), or ''."""
        times = np.append(np.arange(0.0, trajectory.duration, SAMPLE_STEP_S), trajectory.duration)
        q = self.q
        for t in times:
            pose = np.asarray(trajectory.sample(float(t)).position)
            solution = self.mount.solve(pose, q)
            where = mm_text(pose[:3])
            if solution is None:
                return f"{where} (t = {t:.2f} s of the trajectory) is out of reach of the {arm_name} UR3"
            if np.abs(solution - q).max() > FLIP_RAD and t > 0:
                return f"the {arm_name} UR3 would flip its joints near {where} (t = {t:.2f} s of the trajectory)"
            q = solution
        return ""

    def collision(self, others: dict[int, str], table: int) -> str | None:
        """The first obstacle a link of the arm touches (its base and shoulder stand on the table)."""
        for body, what in others.items():
            for point in p.getClosestPoints(self.body, body, 0.0, physicsClientId=self.client):
                link = point[3]
                if body == table and link in (-1, 0):
                    continue
                return f"the {self.label} UR3's link {link + 1} collided with {what} at {mm_text(point[5])}"
        return None
