"""The cell as MJCF, generated from the engine-neutral Scenario (nothing hand-written per cell).

What the model holds, all in the box frame (table top z = 0):

- the table as a thick slab and the box's four walls, from the shared wall slabs;
- the rod as an explicit chain: a free first segment, then one body per segment on a ball joint
  with stiffness k = E·I/ℓ and damping τ·k (MuJoCo 4 removed the composite cable). A ball
  joint has one stiffness, so the rod twists with k too: a round rod's G·J/ℓ is k/(1 + ν),
  3/4 of k for a foam's ν ≈ 1/3 (the paper gives no ν). The chain is
  written straight, so the springs' rest shape is straight (a relaxing material's rests then
  creep with its bends: leobt.backends.sim.relaxation); the backend then sets the joints to
  the scenario's start shape. A round rod's segments are drawn as capsules (their end caps end
  exactly at the object's ends, so the rod is not a radius longer there) and collide as boxes
  of side d_O, in a group the camera does not render: the foam's flattened contacts (the
  ``rod_contact`` option, ``round`` for the capsules; with ``finger_contact: round`` the
  fingers meet the capsules instead of the boxes). A square section is a box. Every body
  has an explicit ``<inertial>`` (ρ·A·ℓ), as capsule caps would otherwise add mass. Segments
  closer than their width along the chain do not collide with each other;
- with ``arm_model: ur3``, the UR3 links as mocap capsules (leobt.backends.mujoco.ur3);
- each gripper as a body on x, y, z and yaw joints with force-limited PD drives (see
  leobt.backends.mujoco.gripper; its frame is the tool's: x along the jaws, jaws across y, TCP at
  the origin), a palm and two finger geoms, and a light jaw body on a hinge about the jaws'
  closing axis (the tool's y through the TCP) with the pads' torsional friction as the hinge's
  ``frictionloss``, and an inactive weld from the jaw to every segment, switched on for the
  segments the jaws close on: a pinch grasp, which holds the rod's position, yaw and twist
  but lets it turn in the jaws about the closing axis under a moment above that friction
  (docs/mujoco.md, "The grasp");
- the top-view camera with the scenario's intrinsics (OpenCV frame rotated to MuJoCo's, which
  looks along −z with y up) and an offscreen buffer of the image's size.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np

from leobt.arms import Arm
from leobt.backends.mujoco import ur3
from leobt.backends.mujoco.gripper import (
    GRIPPER_INERTIA_KGM2,
    GRIPPER_MASS_KG,
    JAW_ARMATURE_KGM2,
    JAW_FRICTION_SOLIMP,
    JAW_INERTIA_KGM2,
    JAW_MASS_KG,
    HORIZONTAL_DRIVE,
    LINEAR_DRIVE,
    PALM_OVERHANG_M,
    YAW_ARMATURE_KGM2,
    YAW_DRIVE,
    GripperGeometry,
)
from leobt.backends.mujoco.options import MuJoCoOptions
from leobt.backends.sim.guards import box_walls
from leobt.backends.sim.rod import GRAVITY_M_S2, RodDiscretization
from leobt.catalog import Shape
from leobt.scenario import CameraSpec, Scenario

CAMERA_NAME = "top"
PIXEL_PITCH = 1e-5
"""An arbitrary sensor pixel size (m) for MuJoCo's physical camera intrinsics; only ratios matter."""

OBSTACLE_TYPE, OBSTACLE_AFFINITY = 1, 2
ROD_TYPE, ROD_AFFINITY = 2, 3
FINGER_TYPE, FINGER_AFFINITY = 4, 8
ROUND_TYPE, ROUND_AFFINITY = 8, 4
"""Contact bits: the rod touches obstacles and itself, and obstacles never touch each other.
The fingers are obstacles, unless ``finger_contact: round`` gives a rod colliding as boxes
capsules that only the fingers touch (a finger beside a packed turn slides off its round top,
where it stands on a box's flat one)."""


OBSTACLE_GEOMS = ("table", "-x_wall", "+x_wall", "-y_wall", "+y_wall")
"""The static geoms, the walls in the order of leobt.backends.sim.guards.box_walls."""


def rod_body(k: int) -> str:
    return f"rod_{k}"


def gripper_body(arm: Arm) -> str:
    return f"{arm.value}_gripper"


DRIVE_AXES = ("x", "y", "z", "yaw")
"""The gripper's joints, in the order of a pose [x, y, z, θ]."""


def drive_joint(arm: Arm, axis: str) -> str:
    return f"{arm.value}_drive_{axis}"


def finger_geom(arm: Arm, side: int) -> str:
    return f"{arm.value}_finger_{'-y' if side < 0 else '+y'}"


def jaw_body(arm: Arm) -> str:
    return f"{arm.value}_jaw"


def jaw_joint(arm: Arm) -> str:
    return f"{arm.value}_jaw_pitch"


def grasp_weld(arm: Arm, k: int) -> str:
    return f"{arm.value}_grasp_{k}"


def _f(*values: float) -> str:
    return " ".join(f"{v:.9g}" for v in values)


def _sub(parent: ET.Element, tag: str, **attributes: str) -> ET.Element:
    return ET.SubElement(parent, tag, {k.rstrip("_"): v for k, v in attributes.items()})


def camera_attributes(camera: CameraSpec) -> dict[str, str]:
    """MJCF camera position, axes and intrinsics equivalent to the scenario's K and T_box_camera."""
    T = camera.T_box_camera
    rotation = T[:3, :3] @ np.diag([1.0, -1.0, -1.0])
    K = camera.K
    width, height = camera.width, camera.height
    # MuJoCo's image centre is OpenCV's ((w − 1)/2, (h − 1)/2). Its principal offset is measured
    # from there and moves the image content the other way (checked by rendering known points).
    return {
        "name": CAMERA_NAME,
        "pos": _f(*T[:3, 3]),
        "xyaxes": _f(*rotation[:, 0], *rotation[:, 1]),
        "resolution": f"{width} {height}",
        "sensorsize": _f(width * PIXEL_PITCH, height * PIXEL_PITCH),
        "focal": _f(K[0, 0] * PIXEL_PITCH, K[1, 1] * PIXEL_PITCH),
        "principal": _f(((width - 1) / 2 - K[0, 2]) * PIXEL_PITCH, ((height - 1) / 2 - K[1, 2]) * PIXEL_PITCH),
    }


ROD_RGBA = "0.9 0.55 0.2 1"
HIDDEN_GROUP = "3"
"""Geoms in group 3 collide but are not drawn: MuJoCo renders groups 0-2 unless told otherwise."""


def _rod_geom(body: ET.Element, rod: RodDiscretization, k: int, contact: dict[str, str], options: MuJoCoOptions) -> None:
    """Segment k's geoms: ``rod_geom_k``, what it collides with; and, when a round rod collides
    as a box, ``rod_round_k``, its capsule, which the camera sees (and, with ``finger_contact:
    round``, the only part of it the fingers touch)."""
    length, radius = rod.segment_length_m, rod.radius_m
    both = {"contype": str(ROD_TYPE | ROUND_TYPE), "conaffinity": str(ROD_AFFINITY | ROUND_AFFINITY),
            "rgba": ROD_RGBA, **contact}
    if rod.leo.section.shape is Shape.SQUARE:
        _sub(body, "geom", name=f"rod_geom_{k}", type_="box", size=_f(length / 2, radius, radius),
             pos=_f(length / 2, 0, 0), **both)
    elif options.rod_contact == "box":
        _sub(body, "geom", name=f"rod_geom_{k}", type_="box", size=_f(length / 2, radius, radius),
             pos=_f(length / 2, 0, 0), group=HIDDEN_GROUP, contype=str(ROD_TYPE), conaffinity=str(ROD_AFFINITY),
             rgba=ROD_RGBA, **contact)
        fingers = options.finger_contact == "round"  # a round rod colliding as boxes: fingers_touch_capsules
        _round_segment(body, rod, k, name=f"rod_round_{k}", contype=str(ROUND_TYPE if fingers else 0),
                       conaffinity=str(ROUND_AFFINITY if fingers else 0), rgba=ROD_RGBA, **contact)
    else:
        _round_segment(body, rod, k, name=f"rod_geom_{k}", **both)


def _friction(sliding: float) -> str:
    """A geom's friction attribute: the sliding μ, with the torsional and rolling terms every
    contact shares."""
    return _f(sliding, 0.005, 0.0001)


def fingers_touch_capsules(rod: RodDiscretization, options: MuJoCoOptions) -> bool:
    """Whether the fingers meet a round rod's capsules while all else meets its boxes."""
    return rod.leo.section.shape is not Shape.SQUARE and options.rod_contact == "box" and options.finger_contact == "round"


def _round_segment(body: ET.Element, rod: RodDiscretization, k: int, **attributes: str) -> None:
    """A capsule along segment k whose caps never reach past the object's ends, as the guards
    and the PyBullet chain model them (``RodDiscretization.capsule_axis``)."""
    near, far = rod.capsule_axis(k)
    if far - near > 1e-6:
        _sub(body, "geom", type_="capsule", fromto=_f(near, 0, 0, far, 0, 0), size=_f(rod.radius_m), **attributes)
    else:  # a segment shorter than the radius next to an end: a ball there
        _sub(body, "geom", type_="sphere", pos=_f(near, 0, 0), size=_f(rod.radius_m), **attributes)


def self_contact_reach(rod: RodDiscretization) -> int:
    """Segments this many apart or fewer along the chain never collide: their caps overlap."""
    return 1 + math.ceil(2 * rod.radius_m / rod.segment_length_m)


def add_rod_chain(
    worldbody: ET.Element,
    rod: RodDiscretization,
    options: MuJoCoOptions,
    contact: dict[str, str],
    clamped_at: tuple[float, float, float] | None = None,
) -> None:
    """The rod as nested segment bodies; ``clamped_at`` fixes segment 0 there (a cantilever's clamp)."""
    inertia = rod.physical_inertia()
    stiffness = rod.joint_stiffnesses(clamped_first=clamped_at is not None)
    parent = worldbody
    for k in range(rod.segments):
        position = clamped_at if k == 0 and clamped_at is not None else (rod.segment_length_m if k else 0.0, 0, 0)
        body = _sub(parent, "body", name=rod_body(k), pos=_f(*position))
        if k == 0 and clamped_at is None:
            _sub(body, "freejoint", name="rod_free")
        elif k > 0:  # a clamped segment 0 has no joint: it is part of the world
            spring = stiffness[k - 1]
            _sub(body, "joint", name=f"rod_joint_{k}", type_="ball", stiffness=_f(spring),
                 damping=_f(options.damping_time_s * spring))
        _sub(body, "inertial", pos=_f(rod.segment_length_m / 2, 0, 0), mass=_f(rod.segment_mass_kg),
             diaginertia=_f(*inertia.diagonal))
        _rod_geom(body, rod, k, contact, options)
        parent = body


def _gripper(
    worldbody: ET.Element,
    arm: Arm,
    geometry: GripperGeometry,
    contact: dict[str, str],
    coupling_m: float,
    options: MuJoCoOptions,
    round_fingers: bool,
) -> None:
    body = _sub(worldbody, "body", name=gripper_body(arm), gravcomp="1")
    for axis in DRIVE_AXES:
        direction = {"x": "1 0 0", "y": "0 1 0"}.get(axis, "0 0 1")
        armature = {"armature": _f(YAW_ARMATURE_KGM2)} if axis == "yaw" else {}
        _sub(body, "joint", name=drive_joint(arm, axis), type_="hinge" if axis == "yaw" else "slide", axis=direction,
             limited="false", **armature)
    _sub(body, "inertial", pos="0 0 0", mass=_f(GRIPPER_MASS_KG), diaginertia=_f(*[GRIPPER_INERTIA_KGM2] * 3))
    jaw = _sub(body, "body", name=jaw_body(arm), gravcomp="1")
    _sub(jaw, "joint", name=jaw_joint(arm), type_="hinge", axis="0 1 0", limited="false",
         frictionloss=_f(options.grasp_friction_torque_nm), armature=_f(JAW_ARMATURE_KGM2),
         solimpfriction=_f(*JAW_FRICTION_SOLIMP))
    _sub(jaw, "inertial", pos="0 0 0", mass=_f(JAW_MASS_KG), diaginertia=_f(*[JAW_INERTIA_KGM2] * 3))
    half_height = (geometry.reach_above_m + geometry.reach_below_m) / 2
    centre_z = (geometry.reach_above_m - geometry.reach_below_m) / 2
    colour = "0.2 0.3 0.8 1" if arm is Arm.LEFT else "0.8 0.2 0.2 1"
    finger_type, finger_affinity = (FINGER_TYPE, FINGER_AFFINITY) if round_fingers else (OBSTACLE_TYPE, OBSTACLE_AFFINITY)
    # priority 1: a finger's contacts take its own friction, not the larger of the two geoms'
    finger_surface = {**contact, "friction": _friction(options.finger_friction), "priority": "1"}
    for side in (-1, 1):
        y = side * (geometry.opening_m + geometry.finger_thickness_m) / 2
        _sub(body, "geom", name=finger_geom(arm, side), type_="box",
             size=_f(geometry.finger_length_m / 2, geometry.finger_thickness_m / 2, half_height),
             pos=_f(0, y, centre_z), contype=str(finger_type), conaffinity=str(finger_affinity), rgba=colour,
             **finger_surface)
    palm_half_width = geometry.opening_m / 2 + geometry.finger_thickness_m
    _sub(body, "geom", name=f"{arm.value}_palm", type_="box",
         size=_f(geometry.finger_length_m / 2 + PALM_OVERHANG_M, palm_half_width, geometry.palm_height_m / 2),
         pos=_f(0, 0, geometry.reach_above_m + geometry.palm_height_m / 2),
         contype=str(OBSTACLE_TYPE), conaffinity=str(OBSTACLE_AFFINITY), rgba=colour, **contact)
    if coupling_m > 0:
        top = geometry.reach_above_m + geometry.palm_height_m
        _sub(body, "geom", name=f"{arm.value}_coupling", type_="cylinder", fromto=_f(0, 0, top, 0, 0, top + coupling_m),
             size=_f(0.035), contype=str(OBSTACLE_TYPE), conaffinity=str(OBSTACLE_AFFINITY), rgba="0.2 0.2 0.2 1",
             **contact)


def scene_xml(scenario: Scenario, options: MuJoCoOptions, rod: RodDiscretization, gripper: GripperGeometry) -> str:
    """The MJCF text of the whole cell."""
    root = ET.Element("mujoco", model=f"leobt {scenario.leo.name} in {scenario.box.name}")
    _sub(root, "compiler", angle="radian", autolimits="true")
    option = _sub(root, "option", timestep=_f(options.dt), integrator=options.integrator,
                  gravity=_f(0, 0, -GRAVITY_M_S2), iterations=str(options.solver_iterations))
    round_fingers = fingers_touch_capsules(rod, options)
    # The fingers close by moving their geoms (geom_pos); a body's bounding-volume tree is built
    # for them open, so the midphase would miss closed fingers on a rod body of two colliding geoms.
    _sub(option, "flag", warmstart="enable", **({"midphase": "disable"} if round_fingers else {}))
    _sub(root, "statistic", extent="1", center="0 0 0.5")
    visual = _sub(root, "visual")
    _sub(visual, "global", offwidth=str(scenario.camera.width), offheight=str(scenario.camera.height))
    _sub(visual, "map", znear="0.02", zfar="5")
    _sub(visual, "quality", shadowsize="0")
    contact = {
        "solref": _f(*options.contact_solref),
        "solimp": _f(*options.contact_solimp),
        "friction": _friction(options.friction),
        "condim": "3",
    }
    obstacle = {"contype": str(OBSTACLE_TYPE), "conaffinity": str(OBSTACLE_AFFINITY), **contact}
    world = _sub(root, "worldbody")
    _sub(world, "light", name="sun", pos="0 0 3", dir="0 0 -1", directional="true", diffuse="0.8 0.8 0.8")
    table = scenario.table
    _sub(world, "geom", name="table", type_="box",
         size=_f(table.size_xy_m[0] / 2, table.size_xy_m[1] / 2, table.thickness_m / 2),
         pos=_f(*table.center_xy_m, -table.thickness_m / 2), euler=_f(0, 0, table.yaw_rad),
         rgba="0.75 0.75 0.7 1", **obstacle)
    for name, wall in zip(OBSTACLE_GEOMS[1:], box_walls(scenario.box, scenario.wall_thickness_m)):
        _sub(world, "geom", name=name, type_="box", size=_f(*((wall.upper - wall.lower) / 2)),
             pos=_f(*((wall.upper + wall.lower) / 2)), rgba="0.6 0.45 0.3 1", **obstacle)
    _sub(world, "camera", **camera_attributes(scenario.camera))
    add_rod_chain(world, rod, options, contact)
    for arm in Arm:
        _gripper(world, arm, gripper, contact, ur3.COUPLING_M if scenario.arm_model == "ur3" else 0.0, options,
                 round_fingers)
    if scenario.arm_model == "ur3":
        ur3.add_arm_bodies(world, scenario, gripper, obstacle)
    actuators = _sub(root, "actuator")
    for arm in Arm:
        for axis in DRIVE_AXES:
            gains = {"yaw": YAW_DRIVE, "x": HORIZONTAL_DRIVE, "y": HORIZONTAL_DRIVE}.get(axis, LINEAR_DRIVE)
            _sub(actuators, "general", name=drive_joint(arm, axis), joint=drive_joint(arm, axis),
                 gainprm=_f(gains.kp), biastype="affine", biasprm=_f(0, -gains.kp, -gains.kv), forcerange=_f(-gains.limit, gains.limit))
    exclusions = _sub(root, "contact")
    reach = self_contact_reach(rod)
    for i in range(rod.segments):
        for j in range(i + 2, min(rod.segments, i + reach + 1)):
            _sub(exclusions, "exclude", body1=rod_body(i), body2=rod_body(j))
    equality = _sub(root, "equality")
    for arm in Arm:
        for k in range(rod.segments):
            _sub(equality, "weld", name=grasp_weld(arm, k), body1=jaw_body(arm), body2=rod_body(k),
                 active="false", solref=_f(*options.weld_solref))
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")
