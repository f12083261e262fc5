"""Two UR3 arms in the MuJoCo cell, built from the shared kinematic description.

Each link is a capsule between consecutive Denavit-Hartenberg frame origins of
leobt.backends.sim.ur3 (radii from its outline table), on a mocap body: the links are placed by
the shared closed-form inverse kinematics so the flange carries the gripper along its
trajectory, and they push the rod aside like the real arm would, at no dynamics cost. A
coupling from the flange down to the gripper's palm makes the tool ``tool_length_m`` long.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

from leobt.arms import Arm
from leobt.backends.mujoco.gripper import GripperGeometry
from leobt.backends.sim import ur3
from leobt.geometry.pose import Pose4
from leobt.motion.trajectory import Trajectory
from leobt.scenario import Scenario

COUPLING_M = 0.05
"""Flange to palm: the Robotiq coupling and the gripper's base."""
REACHABILITY_SAMPLE_S = 0.05
NOMINAL_JOINTS = np.array([0.0, -math.pi / 2, math.pi / 2, -math.pi / 2, -math.pi / 2, 0.0])
"""Elbow up, wrist down: the configuration inverse kinematics starts nearest to."""


def link_body(arm: Arm, index: int) -> str:
    return f"{arm.value}_ur3_link_{index}"


def tool_length_m(gripper: GripperGeometry) -> float:
    """Flange to TCP: coupling, palm and the fingers above the TCP."""
    return COUPLING_M + gripper.palm_height_m + gripper.reach_above_m


def mounts(scenario: Scenario, gripper: GripperGeometry) -> dict[Arm, ur3.ArmMount]:
    """Each arm's mount, facing the box centre."""
    return {
        arm: ur3.mount_facing(scenario.arm_spec(arm).base_m, (0.0, 0.0), tool_length_m(gripper)) for arm in Arm
    }


def _link_lengths() -> np.ndarray:
    """Distances between consecutive DH frame origins, base to flange (constant per link)."""
    return np.hypot(ur3.D, ur3.A)


def add_arm_bodies(worldbody: ET.Element, scenario: Scenario, gripper: GripperGeometry, geom_attributes: dict[str, str]) -> None:
    """Six mocap link capsules per arm, each along its own x-axis from its frame origin."""
    for arm in Arm:
        for index, (length, radius) in enumerate(zip(_link_lengths(), ur3.LINK_RADII_M)):
            body = ET.SubElement(worldbody, "body", name=link_body(arm, index), mocap="true")
            ET.SubElement(
                body, "geom", name=f"{arm.value}_ur3_geom_{index}", type="capsule",
                fromto=f"0 0 0 {length:.6g} 0 0", size=f"{radius:.6g}", rgba="0.7 0.72 0.75 1", **geom_attributes,
            )


class UR3Arms:
    """Places the UR3 links of both arms for their tool poses, and says what they cannot reach."""

    def __init__(self, model: mujoco.MjModel, scenario: Scenario, gripper: GripperGeometry) -> None:
        self._mounts = mounts(scenario, gripper)
        self._mocap = {
            arm: [int(model.body(link_body(arm, i)).mocapid[0]) for i in range(6)] for arm in Arm
        }
        self.geoms = {arm: [int(model.geom(f"{arm.value}_ur3_geom_{i}").id) for i in range(6)] for arm in Arm}
        self.joints: dict[Arm, np.ndarray] = {}
        for arm in Arm:
            home = scenario.arm_spec(arm).home.as_array()
            q = self._mounts[arm].solve(home, NOMINAL_JOINTS)
            if q is None:
                raise ValueError(f"the {arm.value} UR3 cannot reach its home pose {Pose4.from_array(home)}")
            self.joints[arm] = q

    def unreachable(self, arm: Arm, trajectory: Trajectory) -> str:
        """Why the arm cannot follow the trajectory (a pose out of reach), or ''."""
        q = self.joints[arm]
        times = np.append(np.arange(0.0, trajectory.duration, REACHABILITY_SAMPLE_S), trajectory.duration)
        for t in times:
            pose = trajectory.sample(float(t)).position
            q = self._mounts[arm].solve(pose, q)
            if q is None:
                return f"the {arm.value} UR3 cannot reach {Pose4.from_array(pose)} (t = {t:.2f} s of the trajectory)"
        return ""

    def follow(self, data: mujoco.MjData, arm: Arm, pose: np.ndarray) -> None:
        """Solve for the pose nearest the present joints and move the link bodies there."""
        mount = self._mounts[arm]
        q = mount.solve(pose, self.joints[arm])
        if q is None:  # refused before the motion started; keep the last reachable configuration
            return
        self.joints[arm] = q
        frames = [mount.T_box_base, *(mount.T_box_base @ f for f in ur3.forward(q))]
        quaternion = np.zeros(4)
        for index in range(6):
            start, end = frames[index][:3, 3], frames[index + 1][:3, 3]
            data.mocap_pos[self._mocap[arm][index]] = start
            mujoco.mju_quatZ2Vec(quaternion, end - start)
            # quatZ2Vec turns z onto the link; the capsule lies along x, so turn x onto z first.
            data.mocap_quat[self._mocap[arm][index]] = _compose(quaternion, _X_TO_Z)


_X_TO_Z = np.array([math.cos(-math.pi / 4), 0.0, math.sin(-math.pi / 4), 0.0])
"""A rotation of −90° about y, taking the x-axis onto z."""


def _compose(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    result = np.zeros(4)
    mujoco.mju_mulQuat(result, first, second)
    return result
