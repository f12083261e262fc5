"""The parallel gripper: its sizes, and the force-limited drive that carries it.

The sizes follow the PyBullet gripper's (leobt.backends.pybullet.gripper), so both engines grasp
and press alike: the tool point (TCP) is centred between the fingers; the fingers open to d_O
plus max(20 mm, 0.3·d_O), reach 0.6·d_O/2 under the TCP (a gripper closing on a rod lying on
the table stays clear of the table), are max(30 mm, d_O/2) long along the tool's x-axis and
8 mm thick. They reach up to the palm max(d_O/2, h_B − d_O/2) + 10 mm over the TCP: long enough
that the palm (wider than the open jaws) stays 10 mm above the rim while the jaws hold the
object on the box's floor next to a wall, as a packing gripper's fingers must (with the
shorter d_O/2 + 10 mm the palm hit the wall at the first placement). They close to the object's width when it lies between them,
fully on nothing, in 0.25 s. What they close on they hold by a pinch: a hinge about the
closing axis with the pads' torsional friction (leobt.backends.mujoco.mjcf, docs/mujoco.md).

The drive: the gripper is a 0.4 kg body on joints x, y, z, θ (gravity compensated, like an arm
holding its tool), each driven towards the trajectory by a PD actuator with the trajectory's
velocity as feed-forward. Down, it is saturated at 60 N (PyBullet's drive, tuned on its own, is
20 N), so a closed gripper sent below the object's surface (Fix) presses on it with at most that
force and stops there, instead of cutting through it; θ at 5 N·m. Sideways the arm holds its
position, as a UR arm under position control does up to its safety system's default force limit
of 150 N: x and y are driven at 200 rad/s (16 kN/m; 2/3 of the 300 Hz step's stability bound).
With the vertical drive's 4 kN/m there, a bent PEF rod held at p^L pushed the gripper 10 mm
aside, and the jaws, once open, sprang back onto it (PEF-972's third cycle in 270x207x80).
The yaw θ is a UR wrist under position control too: its gearbox reflects the motor's inertia
as an armature on the joint, and it gives way at the wrist's rated 12 N·m. With the bare
gripper's inertia (5 N·m/rad) a PEF rod bent round the box end (E·I/R ≈ 1.5 N·m) turned the
jaws 14° off p^L's tangent, and the tail left them aimed at the wrong side of the spiral
(PEF-972's third cycle in 270x207x80: its tail went over a packed turn instead of along the
inner straight); now the same moment turns them by under 1°.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from leobt.backends.sim.jaws import JawSpace
from leobt.catalog import LEO, Box

FINGER_THICKNESS_M = 0.008
PALM_HEIGHT_M = 0.03
PALM_OVERHANG_M = 0.005
"""How far the palm reaches beyond the jaws along them (across, it ends with the fingers)."""
PALM_RIM_CLEARANCE_M = 0.01
"""How far the palm stays above the rim (or the object's top) while the jaws hold the object."""
CLOSED_GAP_M = 0.002
GRIPPER_MASS_KG = 0.4
GRIPPER_INERTIA_KGM2 = 5e-4
DRIVE_FORCE_N = 60.0
YAW_TORQUE_NM = 12.0
"""A UR3 wrist joint's rated torque."""
YAW_ARMATURE_KGM2 = 0.01
"""The wrist's reflected inertia about θ (a ~1e-6 kg·m² rotor through a ~100:1 gearbox), as
MuJoCo's joint armature."""
JAW_MASS_KG = 0.001
JAW_INERTIA_KGM2 = 1e-7
JAW_ARMATURE_KGM2 = 1e-6
"""The jaw body that carries a grasp's weld on its pinch hinge: light (the rod's segment is
~1 g), with a little armature so the hinge is not singular while it holds nothing."""
JAW_FRICTION_SOLIMP = (0.9999, 0.9999, 0.001)
"""The stiffest dry friction MuJoCo allows on the jaw's hinge: below the friction torque it
creeps at τ·R, R = (1 − 0.9999)/0.9999 over the held rod's inertia (the backend sets it)."""
DRIVE_FREQUENCY_RAD_S = 100.0
"""The drive's natural frequency: stiff enough to follow within ~0.1 mm, soft enough for the step."""
HORIZONTAL_FORCE_N = 150.0
"""Sideways the drive gives way only above a UR arm's default safety force limit."""
HORIZONTAL_FREQUENCY_RAD_S = 200.0
"""Sideways the drive is stiff (16 kN/m): ω·dt = 0.67 at the 300 Hz step (stable below 1)."""


@dataclass(frozen=True)
class GripperGeometry:
    """Finger sizes and openings (m) in the tool frame."""

    opening_m: float
    object_width_m: float
    finger_length_m: float
    reach_below_m: float
    reach_above_m: float
    finger_thickness_m: float = FINGER_THICKNESS_M
    closed_gap_m: float = CLOSED_GAP_M
    palm_height_m: float = PALM_HEIGHT_M

    @classmethod
    def for_object(cls, leo: LEO, box: Box) -> GripperGeometry:
        width = leo.width_m
        return cls(
            opening_m=width + max(0.02, 0.3 * width),
            object_width_m=width,
            finger_length_m=max(0.03, 0.5 * width),
            reach_below_m=0.6 * width / 2,
            reach_above_m=max(width / 2, box.height_m - width / 2) + PALM_RIM_CLEARANCE_M,
        )

    @property
    def held_gap_m(self) -> float:
        """The gap when the fingers close on the object: its width."""
        return self.object_width_m

    def jaw_space(self) -> JawSpace:
        """The space between the open fingers, for the "what is enclosed" test."""
        return JawSpace(
            length_m=self.finger_length_m,
            opening_m=self.opening_m,
            reach_below_m=self.reach_below_m,
            reach_above_m=self.reach_above_m,
        )


@dataclass(frozen=True)
class DriveGains:
    """PD gains of one drive axis: force = kp·(q* − q) + kv·(v* − v), clamped to ±limit."""

    kp: float
    kv: float
    limit: float

    @classmethod
    def critically_damped(cls, inertia: float, limit: float, frequency: float = DRIVE_FREQUENCY_RAD_S) -> DriveGains:
        kp = inertia * frequency**2
        return cls(kp=kp, kv=2 * math.sqrt(kp * inertia), limit=limit)


LINEAR_DRIVE = DriveGains.critically_damped(GRIPPER_MASS_KG, DRIVE_FORCE_N)
HORIZONTAL_DRIVE = DriveGains.critically_damped(GRIPPER_MASS_KG, HORIZONTAL_FORCE_N, HORIZONTAL_FREQUENCY_RAD_S)
YAW_DRIVE = DriveGains.critically_damped(GRIPPER_INERTIA_KGM2 + YAW_ARMATURE_KGM2, YAW_TORQUE_NM)
