"""A parallel gripper pointing down, moved by a constraint to the world, grasping by constraints.

The gripper is a palm with two fingers on prismatic joints closing across the tool's y-axis;
its frame is the tool point [x, y, z, θ] (z up, yaw θ), centred between the jaws. A fixed
constraint to the world, moved every physics step to the trajectory's sample, drives it with a
force limit, so a closed gripper pressed onto the object stops on it (Fix presses by contact);
a prismatic one to the same target, free along z, holds it sideways as firmly as a UR arm does.
Its size follows the object and the box: the jaws open to d_O plus a margin and reach 0.6·d_O/2
below the tool point, so a gripper closing on a rod lying on the table stays clear of the table,
and up to the palm max(d_O/2, h_B − d_O/2) + 10 mm above it, so the palm (wider than the open
jaws) stays 10 mm above the rim while the jaws hold the object on the box's floor next to a wall,
as a packing gripper's fingers must (the MuJoCo gripper's sizes, leobt.backends.mujoco.gripper).

What the jaws close on they hold by a pinch: two small pads on a line across the rod hold its
position, yaw and twist but let it turn about that line, the jaws' closing axis (the pads'
torsional friction, ~0.03 N·m, holds a short rod's weight but is far below a stiff rod's
bending moments over a rim). So the gripper carries a jaw link on a revolute joint about the
tool's y through the tool point, whose friction is a velocity motor (target 0, force = the
friction torque: Bullet's implicit dry friction), and the grasp fixes the held segment to the
jaw: a hinge about the closing axis that sticks below the friction torque.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import pybullet as p

from leobt.backends.pybullet.scene import yaw_of
from leobt.backends.sim.jaws import JawSpace
from leobt.geometry.pose import Pose4

FINGER_THICKNESS_M = 0.008
PALM_HEIGHT_M = 0.03
PALM_RIM_CLEARANCE_M = 0.01
"""How far the palm stays above the rim (or the object's top) while the jaws hold the object."""
COUPLING_M = 0.05
"""From the palm's top to the arm's flange (a tool changer and the gripper's housing)."""
GRIPPER_MASS_KG = 0.1
FINGER_MASS_KG = 0.005
PALM_OVERHANG_M = 0.005
"""How far the palm reaches beyond the jaws, along them and across the fingers."""
JAW_LINK = 2
JAW_MASS_KG = 0.005
JAW_INERTIA_KGM2 = 1e-5
"""The jaw link that carries a grasp on its pinch hinge: a finger's mass, and an inertia of the
order of a held segment's (scaled) one, so the solver's friction row is not ill-conditioned."""
DRIVE_FORCE_N = 20.0
SIDEWAYS_FORCE_N = 150.0
"""Sideways (x, y, and the tool's tilt and yaw) the arm holds its pose up to a UR arm's default
safety force limit, as the MuJoCo drive does; only up and down is the drive as soft as 20 N,
so that Fix presses by contact with at most that force."""
FINGER_FORCE_N = 10.0
CLOSING_TIME_S = 0.25
"""The fingers' full stroke, fully open to closed: their speed is capped to it."""
RELEASE_RAMP_S = 0.3
FINGER_CONTACT_M = 0.0005
"""Opening fingers stop when one comes this close to a wall, the table or the other gripper:
a force-limited gripper stops on what it meets instead of pushing through it."""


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
    def for_width(cls, width_m: float, box_height_m: float = 0.0) -> GripperGeometry:
        """The jaws for an object of width d_O packed into a box h_B high (0: no rim to clear)."""
        radius = width_m / 2
        opening = width_m + max(0.02, 0.3 * width_m)
        below, above = 0.6 * radius, max(radius, box_height_m - radius) + PALM_RIM_CLEARANCE_M
        return cls(JawSpace(length_m=max(0.03, 0.5 * width_m), opening_m=opening, reach_below_m=below,
                            reach_above_m=above), finger_height_m=below + above)


def tool_orientation(theta: float) -> list[float]:
    """The quaternion [x, y, z, w] of a yaw θ (the tool's z stays vertical)."""
    return [0.0, 0.0, math.sin(theta / 2), math.cos(theta / 2)]


class Hold(Protocol):
    """A grasp: kept up with the gripper each step, loosened by the release ramp, then removed."""

    def follow(self, pose: np.ndarray) -> None: ...

    def loosen(self, fraction_left: float) -> None: ...

    def remove(self) -> None: ...


class PinchHold:
    """A grasp as a fixed constraint between the gripper's jaw link (the pinch hinge) and one rigid
    part of the object, made where the part is now (no snap), with a force limit that the
    release ramps down to 0."""

    def __init__(self, client: int, gripper: int, body: int, link: int) -> None:
        self.client = client
        jaw = p.getLinkState(gripper, JAW_LINK, physicsClientId=client)
        if link == -1:
            position, orientation = p.getBasePositionAndOrientation(body, physicsClientId=client)
        else:
            state = p.getLinkState(body, link, physicsClientId=client)
            position, orientation = state[0], state[1]  # constraints attach to the centre of mass frame
        inverse = p.invertTransform(jaw[0], jaw[1])
        local_position, local_orientation = p.multiplyTransforms(*inverse, position, orientation)
        self.constraint = p.createConstraint(gripper, JAW_LINK, body, link, p.JOINT_FIXED, [0, 0, 0], local_position,
                                             [0, 0, 0], parentFrameOrientation=local_orientation, physicsClientId=client)
        p.changeConstraint(self.constraint, maxForce=DRIVE_FORCE_N, physicsClientId=client)

    def follow(self, pose: np.ndarray) -> None:
        """Nothing to do: the constraint moves with the jaw."""

    def loosen(self, fraction_left: float) -> None:
        p.changeConstraint(self.constraint, maxForce=DRIVE_FORCE_N * fraction_left, physicsClientId=self.client)

    def remove(self) -> None:
        p.removeConstraint(self.constraint, physicsClientId=self.client)


class Gripper:
    """One gripper body in the world, with its drive constraint and its grasp constraint."""

    def __init__(self, client: int, geometry: GripperGeometry, home: Pose4, color, grasp_friction_torque_nm: float) -> None:
        self.client, self.geometry = client, geometry
        jaws = geometry.jaws
        palm_half = [jaws.length_m / 2 + PALM_OVERHANG_M, jaws.opening_m / 2 + FINGER_THICKNESS_M + PALM_OVERHANG_M, PALM_HEIGHT_M / 2]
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
            linkMasses=[FINGER_MASS_KG, FINGER_MASS_KG, JAW_MASS_KG], linkCollisionShapeIndices=[finger, finger, -1],
            linkVisualShapeIndices=[finger_visual, finger_visual, -1],
            linkPositions=[[0.0, self.open_offset, finger_z], [0.0, -self.open_offset, finger_z], [0.0, 0.0, 0.0]],
            linkOrientations=[[0, 0, 0, 1]] * 3, linkInertialFramePositions=[[0, 0, 0]] * 3,
            linkInertialFrameOrientations=[[0, 0, 0, 1]] * 3, linkParentIndices=[0, 0, 0],
            linkJointTypes=[p.JOINT_PRISMATIC, p.JOINT_PRISMATIC, p.JOINT_REVOLUTE],
            linkJointAxis=[[0, -1, 0], [0, 1, 0], [0, 1, 0]],
            physicsClientId=client,
        )
        for link in (-1, 0, 1):
            p.changeDynamics(self.body, link, lateralFriction=1.0, physicsClientId=client)
        p.changeDynamics(self.body, JAW_LINK, localInertiaDiagonal=[JAW_INERTIA_KGM2] * 3, jointDamping=0.0,
                         physicsClientId=client)
        p.setJointMotorControl2(self.body, JAW_LINK, p.VELOCITY_CONTROL, targetVelocity=0.0,
                                force=grasp_friction_torque_nm, physicsClientId=client)
        self.drive = p.createConstraint(self.body, -1, -1, -1, p.JOINT_FIXED, [0, 0, 0], [0, 0, 0],
                                        home.position.tolist(), childFrameOrientation=tool_orientation(home.theta),
                                        physicsClientId=client)
        p.changeConstraint(self.drive, maxForce=DRIVE_FORCE_N, physicsClientId=client)
        self.sideways = p.createConstraint(self.body, -1, -1, -1, p.JOINT_PRISMATIC, [0, 0, 1], [0, 0, 0],
                                           home.position.tolist(), childFrameOrientation=tool_orientation(home.theta),
                                           physicsClientId=client)  # free along z: the drive alone moves it there
        p.changeConstraint(self.sideways, maxForce=SIDEWAYS_FORCE_N, physicsClientId=client)
        self.closed = False
        self.grasp: Hold | None = None
        self.set_fingers(geometry.jaws.opening_m)

    def move_to(self, pose: np.ndarray) -> None:
        """Move the drive's and the sideways hold's targets to [x, y, z, θ]."""
        pivot, orientation = [float(pose[0]), float(pose[1]), float(pose[2])], tool_orientation(float(pose[3]))
        p.changeConstraint(self.drive, jointChildPivot=pivot, jointChildFrameOrientation=orientation,
                           maxForce=DRIVE_FORCE_N, physicsClientId=self.client)
        p.changeConstraint(self.sideways, jointChildPivot=pivot, jointChildFrameOrientation=orientation,
                           maxForce=SIDEWAYS_FORCE_N, physicsClientId=self.client)

    def pose(self) -> Pose4:
        position, orientation = p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        return Pose4(position[0], position[1], position[2], yaw_of(orientation))

    @property
    def finger_speed_m_s(self) -> float:
        """Each finger's top speed: the full stroke (half the opening) in CLOSING_TIME_S."""
        return self.geometry.jaws.opening_m / 2 / CLOSING_TIME_S

    def set_fingers(self, gap_m: float) -> None:
        """Drive both fingers, at most at their top speed, so the jaws stand ``gap_m`` apart."""
        travel = max(0.0, (self.geometry.jaws.opening_m - gap_m) / 2)
        for finger in (0, 1):
            p.setJointMotorControl2(self.body, finger, p.POSITION_CONTROL, targetPosition=travel, force=FINGER_FORCE_N,
                                    maxVelocity=self.finger_speed_m_s, physicsClientId=self.client)

    def finger_blocked(self, obstacles: list[int], dt: float) -> bool:
        """Whether a finger is within FINGER_CONTACT_M (plus a step's travel) of an obstacle body."""
        reach = FINGER_CONTACT_M + self.finger_speed_m_s * dt
        return any(
            p.getClosestPoints(self.body, obstacle, reach, linkIndexA=finger, physicsClientId=self.client)
            for finger in (0, 1)
            for obstacle in obstacles
        )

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

