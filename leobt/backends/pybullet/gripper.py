"""A parallel gripper pointing down, moved by a constraint to the world, grasping by constraints.

The gripper is a palm with two fingers on prismatic joints closing across the tool's y-axis;
its frame is the tool point [x, y, z, θ] (z up, yaw θ), centred between the jaws. A fixed
constraint to the world, moved every physics step to the trajectory's sample, drives it with a
force limit, so a closed gripper pressed onto the object stops on it (Fix presses by contact).
Its size follows the object: the jaws open to d_O plus a margin and reach 0.6·d_O/2 below the
tool point, so a gripper closing on a rod lying on the table stays clear of the table.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet as p

from leobt.backends.pybullet.scene import yaw_of
from leobt.backends.sim.jaws import JawSpace
from leobt.geometry.pose import Pose4

FINGER_THICKNESS_M = 0.008
PALM_HEIGHT_M = 0.03
COUPLING_M = 0.05
"""From the palm's top to the arm's flange (a tool changer and the gripper's housing)."""
GRIPPER_MASS_KG = 0.1
FINGER_MASS_KG = 0.005
DRIVE_FORCE_N = 20.0
FINGER_FORCE_N = 10.0
CLOSING_TIME_S = 0.25
RELEASE_RAMP_S = 0.3


@dataclass(frozen=True)
class GripperGeometry:
    """Sizes of the jaws for an object of width d_O (m)."""

    jaws: JawSpace
    finger_height_m: float

    @property
    def tool_length_m(self) -> float:
        """From the tool point between the jaws up to the arm's flange."""
        return self.jaws.reach_above_m + PALM_HEIGHT_M + COUPLING_M

    @classmethod
    def for_width(cls, width_m: float) -> GripperGeometry:
        radius = width_m / 2
        opening = width_m + max(0.02, 0.3 * width_m)
        below, above = 0.6 * radius, radius + 0.01
        return cls(JawSpace(length_m=max(0.03, 0.5 * width_m), opening_m=opening, reach_below_m=below,
                            reach_above_m=above), finger_height_m=below + above)


def tool_orientation(theta: float) -> list[float]:
    """The quaternion [x, y, z, w] of a yaw θ (the tool's z stays vertical)."""
    return [0.0, 0.0, math.sin(theta / 2), math.cos(theta / 2)]


class ConstraintHold:
    """A grasp as a fixed constraint between the palm and one rigid part of the object, made
    where the part is now (no snap), with a force limit that the release ramps down to 0."""

    def __init__(self, client: int, palm: int, body: int, link: int) -> None:
        self.client = client
        palm_position, palm_orientation = p.getBasePositionAndOrientation(palm, physicsClientId=client)
        if link == -1:
            position, orientation = p.getBasePositionAndOrientation(body, physicsClientId=client)
        else:
            state = p.getLinkState(body, link, physicsClientId=client)
            position, orientation = state[0], state[1]  # constraints attach to the centre of mass frame
        inverse = p.invertTransform(palm_position, palm_orientation)
        local_position, local_orientation = p.multiplyTransforms(*inverse, position, orientation)
        self.constraint = p.createConstraint(palm, -1, body, link, p.JOINT_FIXED, [0, 0, 0], local_position, [0, 0, 0],
                                             parentFrameOrientation=local_orientation, physicsClientId=client)
        p.changeConstraint(self.constraint, maxForce=DRIVE_FORCE_N, physicsClientId=client)

    def follow(self, pose: np.ndarray) -> None:
        """Nothing to do: the constraint moves with the palm."""

    def loosen(self, fraction_left: float) -> None:
        p.changeConstraint(self.constraint, maxForce=DRIVE_FORCE_N * fraction_left, physicsClientId=self.client)

    def remove(self) -> None:
        p.removeConstraint(self.constraint, physicsClientId=self.client)


class Gripper:
    """One gripper body in the world, with its drive constraint and its grasp constraint."""

    def __init__(self, client: int, geometry: GripperGeometry, home: Pose4, color) -> None:
        self.client, self.geometry = client, geometry
        jaws = geometry.jaws
        palm_half = [jaws.length_m / 2 + 0.005, jaws.opening_m / 2 + FINGER_THICKNESS_M + 0.005, PALM_HEIGHT_M / 2]
        palm_offset = [0.0, 0.0, jaws.reach_above_m + PALM_HEIGHT_M / 2]
        finger_half = [jaws.length_m / 2, FINGER_THICKNESS_M / 2, geometry.finger_height_m / 2]
        finger_z = -jaws.reach_below_m + geometry.finger_height_m / 2
        palm = p.createCollisionShape(p.GEOM_BOX, halfExtents=palm_half, collisionFramePosition=palm_offset, physicsClientId=client)
        palm_visual = p.createVisualShape(p.GEOM_BOX, halfExtents=palm_half, visualFramePosition=palm_offset,
                                          rgbaColor=color, physicsClientId=client)
        finger = p.createCollisionShape(p.GEOM_BOX, halfExtents=finger_half, physicsClientId=client)
        finger_visual = p.createVisualShape(p.GEOM_BOX, halfExtents=finger_half, rgbaColor=color, physicsClientId=client)
        self.open_offset = jaws.opening_m / 2 + FINGER_THICKNESS_M / 2
        self.body = p.createMultiBody(
            baseMass=GRIPPER_MASS_KG, baseCollisionShapeIndex=palm, baseVisualShapeIndex=palm_visual,
            basePosition=home.position.tolist(), baseOrientation=tool_orientation(home.theta),
            linkMasses=[FINGER_MASS_KG, FINGER_MASS_KG], linkCollisionShapeIndices=[finger, finger], linkVisualShapeIndices=[finger_visual] * 2,
            linkPositions=[[0.0, self.open_offset, finger_z], [0.0, -self.open_offset, finger_z]],
            linkOrientations=[[0, 0, 0, 1]] * 2, linkInertialFramePositions=[[0, 0, 0]] * 2,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * 2, linkParentIndices=[0, 0],
            linkJointTypes=[p.JOINT_PRISMATIC] * 2, linkJointAxis=[[0, -1, 0], [0, 1, 0]],
            physicsClientId=client,
        )
        for link in (-1, 0, 1):
            p.changeDynamics(self.body, link, lateralFriction=1.0, physicsClientId=client)
        self.drive = p.createConstraint(self.body, -1, -1, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0],
                                        home.position.tolist(), childFrameOrientation=tool_orientation(home.theta),
                                        physicsClientId=client)
        p.changeConstraint(self.drive, maxForce=DRIVE_FORCE_N, physicsClientId=client)
        self.closed = False
        self.grasp: ConstraintHold | None = None
        self.set_fingers(geometry.jaws.opening_m)

    def move_to(self, pose: np.ndarray) -> None:
        """Move the drive constraint's target to [x, y, z, θ]."""
        p.changeConstraint(self.drive, jointChildPivot=[float(pose[0]), float(pose[1]), float(pose[2])],
                           jointChildFrameOrientation=tool_orientation(float(pose[3])), maxForce=DRIVE_FORCE_N,
                           physicsClientId=self.client)

    def pose(self) -> Pose4:
        position, orientation = p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        return Pose4(position[0], position[1], position[2], yaw_of(orientation))

    def set_fingers(self, gap_m: float) -> None:
        """Drive both fingers so the jaws stand ``gap_m`` apart."""
        travel = max(0.0, (self.geometry.jaws.opening_m - gap_m) / 2)
        p.setJointMotorControlArray(self.body, [0, 1], p.POSITION_CONTROL, targetPositions=[travel, travel],
                                    forces=[FINGER_FORCE_N] * 2, physicsClientId=self.client)

    def loosen(self, fraction_left: float) -> None:
        """Lower the grasp's hold (the release ramp); at 0 the grasp is removed."""
        if self.grasp is None:
            return
        if fraction_left <= 0.0:
            self.grasp.remove()
            self.grasp = None
        else:
            self.grasp.loosen(fraction_left)

    def finger_gap(self) -> float:
        travel = [s[0] for s in p.getJointStates(self.body, [0, 1], physicsClientId=self.client)]
        return self.geometry.jaws.opening_m - sum(travel)

