"""The end-effector primitives A = {Hover, Approach, Fix, Leave, Reset} (paper, Action Primitives).

Each plans a jerk-limited trajectory from the commanded x, y, θ at the measured height
(``planning_start``, leobt.motion.follow) and starts it; the node is RUNNING until the
backend reports it complete. The commanded poses u:

- Hover: Δh above a reference, following the object's curve P^O (grasp) or the template P*
  (place, fix) rather than a straight line at constant height: u = [x*, y*, z* + Δh, θ*].
  Carrying the object to p^L, θ turns with the template's heading (the held tangent follows
  the template round the box's ends, up to a half turn), not the jaws' shorter way;
  It joins the curve at the point nearest to the arm (the paper's rule), but carrying the object
  to p^L only among p*_s … p^L (past the packed part), and towards p^F beyond p^F (seen from
  p^L), so the assistant never follows the template over the active arm standing at p^L;
- Approach: to z* of a reference (the object's centre line), at the current x, y, θ
  (optionally deeper where the object is in the air, so the jaws enclose it);
- Fix: to the object's surface z* + Δf, pressing it: u = [x, y, z* + Δf, θ];
- Leave: back to the initial height: u = [x, y, z(t0), θ] (optionally only from below the rim);
- Reset: back to the initial pose x(t0): up first, across, then down.

Empty jaws are symmetric under a half turn: Hover without the object turns them modulo π,
towards the arm's home turn (leobt.motion.angles.empty_jaw_yaw), and Reset returns them to it,
so the wrist does not keep the turns the carries wound.

A plan that cannot be made (a target outside the workspace, too close to the object) is a
FAILURE whose feedback is the MotionError's message; nothing moves.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

import numpy as np
from py_trees.common import Access

from leobt.backends.base import Backend
from leobt.arms import Arm
from leobt.catalog import Box
from leobt.behaviors.base import InputError
from leobt.behaviors.command import ROLE_KEYS, ArmCommand
from leobt.geometry.pose import Pose4
from leobt.motion.angles import empty_jaw_yaw, nearest_equivalent, spread_turn
from leobt.motion.follow import hover_follow, reset_waypoints, vertical_move
from leobt.motion.planning import through_waypoints
from leobt.motion.trajectory import Trajectory

TARGETS = {"grasp": "grasping", "place": "placing", "fix": "fixing", "press": "pressing"}
"""A primitive's target name → the ReferencePoints field holding its pose x*."""


GRIPPER_CLEARANCE_M = 0.02
"""Room kept between the two grippers' bodies, horizontally."""
FINGERTIP_CLEARANCE_M = 0.03
"""How far above the other gripper's top this arm's tool point passes: its fingertips reach up
to 0.6·d_O/2 below it (29 mm for the 98 mm pillow)."""


class EndEffectorMotion(ArmCommand):
    """A motion primitive: subclasses plan the trajectory from ``planning_start`` (a simulated
    drive pushed 20 mm aside by an opening finger left the change's Fix that far off the rod
    when planned from the measured pose: PEF-972 after cycle 3 on MuJoCo)."""

    KEYS: ClassVar[Mapping[str, Access]] = {**ROLE_KEYS, "/refs": Access.READ}
    PRIMITIVE: ClassVar[str] = ""

    def plan(self, arm: Arm, current: Pose4) -> Trajectory:
        raise NotImplementedError

    def reference(self, target: str) -> Pose4:
        """x* of a reference point (grasp p^G, place p^L, fix p^F, a last press) from the planned /refs."""
        refs = self.read("/refs")
        pose = getattr(refs, TARGETS[target], None)
        if not isinstance(pose, Pose4):
            raise InputError(f"blackboard key {self.remapped['/refs']} holds no {TARGETS[target]} pose")
        return pose

    def other_gripper(self, arm: Arm) -> np.ndarray:
        """The other arm's gripper as an obstacle for this one's path: x, y, the distance
        within which the two bodies would meet, and the least tool height that passes over it."""
        radius, height = self.backend.gripper_size_m
        other = self.backend.pose(arm.other)
        return np.array([[other.x, other.y, 2 * radius + GRIPPER_CLEARANCE_M, other.z + height + FINGERTIP_CLEARANCE_M]])

    def jaw_yaw(self, arm: Arm, current: Pose4, theta: float) -> float:
        """The goal θ: empty jaws turn modulo π towards the arm's home turn
        (``empty_jaw_yaw``); jaws holding the object keep θ, the object is not symmetric."""
        if self.backend.holding(arm):
            return theta
        return empty_jaw_yaw(current.theta, theta, self.backend.home_pose(arm).theta)

    def start(self, arm: Arm) -> str:
        trajectory = self.plan(arm, planning_start(self.backend, arm))
        self.backend.start_motion(arm, trajectory)
        goal = Pose4.from_array(trajectory.sample(trajectory.duration).position)
        return f"{arm.value}: {self.PRIMITIVE} to {goal}, {trajectory.duration:.2f} s"


class Hover(EndEffectorMotion):
    """a1 Hover: Δh above p^G along the skeleton P^O, or above p^L / p^F along the template;
    with ``route: over``, up to the initial height z(t0) (the paper's obstacle-free region
    above the box, where Leave goes), across, and down to Δh above the reference: the
    assistant's way to p^F, since the object the active arm has just carried no longer lies
    where it was seen, and its tail, held up, crosses the template (PEF-972's cycle 3 on
    MuJoCo: the follow at Δh above the template ran into it and stopped 42 mm short of p^F).
    Either way the path goes over the other arm's gripper where it passes it (the carry to p^L
    crossed the assistant's press: 12 of 50 bench runs ended with the grippers touching)."""

    PRIMITIVE = "hover"
    KEYS: ClassVar[Mapping[str, Access]] = {
        **EndEffectorMotion.KEYS,
        "/model": Access.READ,
    }

    def __init__(
        self, *, name: str, arm: str, target: str, delta_h_m: float, route: str = "follow",
        remap: Mapping[str, str] | None = None,
    ) -> None:
        super().__init__(name=name, arm=arm, remap=remap)
        self.target = target
        self.delta_h_m = delta_h_m
        self.route = route

    def curve(self, current: Pose4) -> tuple[np.ndarray, int, int | None]:
        """The curve to follow, the index of the reference point on it, and the entry index
        (None: the curve point nearest to the arm, the paper's rule)."""
        refs, model = self.read("/refs"), self.read("/model")
        if self.target == "grasp":
            return (*skeleton_with_point(model.skeleton, refs.grasping.position), None)
        index = refs.k if self.target == "place" else refs.f
        curve = np.array(model.template.points, dtype=float)
        curve[index] = self.reference(self.target).position  # the pose x* (p^L may be inset from a wall)
        if self.target == "place":
            return curve, index, placing_entry(curve, min(model.s, refs.k), refs.k, current.position)
        return curve, index, fixing_entry(curve, refs.k, refs.f, current.position)

    def plan(self, arm: Arm, current: Pose4) -> Trajectory:
        if self.route == "over" or self.target == "press":  # a press point lies on no curve
            reference = self.reference(self.target)
            goal = [reference.x, reference.y, reference.z + self.delta_h_m, self.jaw_yaw(arm, current, reference.theta)]
            path = reset_waypoints(current.as_array(), np.array(goal), self.backend.box,
                                   travel_height_m=self.backend.home_pose(arm).z, obstacles=self.other_gripper(arm))
            return through_waypoints(path, self.backend.motion_limits)
        curve, index, entry = self.curve(current)
        yaw: float | np.ndarray = self.jaw_yaw(arm, current, self.reference(self.target).theta)
        if self.target == "place" and self.backend.holding(arm):
            yaw = self.read("/refs").carried_yaws(self.read("/model").template, current.theta)
        return hover_follow(
            current.as_array(), curve, index, self.delta_h_m, self.backend.box, yaw, self.backend.motion_limits,
            entry_index=entry, obstacles=self.other_gripper(arm),
        )


class Approach(EndEffectorMotion):
    """a2 Approach: descend to z* (the height of the object's centre line at the reference);
    with ``depth_m``, that much further where there is room: an object in the air (a stiff
    tail over the rim) is seen from above only, and z* of a sloped rod reads up to ~17 mm
    high, which leaves its centre line below the jaws. Never lower than a centre line lying
    on the floor (d_O/2) or, near or beyond a wall, on the rim (h_B + d_O/2)."""

    PRIMITIVE = "approach"

    def __init__(self, *, name: str, arm: str, target: str, depth_m: float = 0.0, remap: Mapping[str, str] | None = None) -> None:
        super().__init__(name=name, arm=arm, remap=remap)
        self.target = target
        self.depth_m = depth_m

    def plan(self, arm: Arm, current: Pose4) -> Trajectory:
        reference = self.reference(self.target)
        z = reference.z
        if self.depth_m > 0:
            z = min(z, max(z - self.depth_m, lowest_centre_line(reference, self.backend.box, self.width_m())))
        return vertical_move(current.as_array(), z, self.backend.motion_limits)

    def width_m(self) -> float:
        assert self.context is not None, "setup() gives the node its context"
        return self.context.scenario.leo.width_m


class Fix(EndEffectorMotion):
    """a3 Fix: descend to the object's surface z* + Δf, pressing it to keep it in the box."""

    PRIMITIVE = "fix"

    def __init__(
        self, *, name: str, arm: str, target: str, delta_f_m: float, remap: Mapping[str, str] | None = None
    ) -> None:
        super().__init__(name=name, arm=arm, remap=remap)
        self.target = target
        self.delta_f_m = delta_f_m

    def plan(self, arm: Arm, current: Pose4) -> Trajectory:
        z = self.reference(self.target).z + self.delta_f_m
        return vertical_move(current.as_array(), z, self.backend.motion_limits)


class Leave(EndEffectorMotion):
    """a4 Leave: up to the initial height z(t0) at the current x, y, θ; with ``rise:
    below_rim`` only from below the box's rim: a grasp on a tail already in the air above the
    rim stays where it is, since lifting a stiff rod propped on the rim levers its packed part
    out of the box."""

    PRIMITIVE = "leave"
    KEYS: ClassVar[Mapping[str, Access]] = ROLE_KEYS

    def __init__(self, *, name: str, arm: str, rise: str = "always", remap: Mapping[str, str] | None = None) -> None:
        super().__init__(name=name, arm=arm, remap=remap)
        self.rise = rise

    def plan(self, arm: Arm, current: Pose4) -> Trajectory:
        z = self.backend.home_pose(arm).z
        if self.rise == "below_rim" and current.z > self.backend.box.height_m:
            z = current.z
        return vertical_move(current.as_array(), z, self.backend.motion_limits)


class Reset(EndEffectorMotion):
    """a5 Reset: return to the initial pose x(t0), out of the top-view camera's way (over the
    other arm's gripper if it crosses it), and with empty jaws to its home turn too: the
    wrist unwinds what the carries wound (about half a turn each) while it crosses."""

    PRIMITIVE = "reset"
    KEYS: ClassVar[Mapping[str, Access]] = ROLE_KEYS

    def plan(self, arm: Arm, current: Pose4) -> Trajectory:
        home = self.backend.home_pose(arm).as_array()
        if self.backend.holding(arm):  # keep the held object's turn
            home[3] = nearest_equivalent(current.theta, home[3])
        path = spread_turn(reset_waypoints(current.as_array(), home, self.backend.box, obstacles=self.other_gripper(arm)))
        return through_waypoints(path, self.backend.motion_limits)


def planning_start(backend: Backend, arm: Arm) -> Pose4:
    """Where a primitive's trajectory starts: the commanded x, y, θ (a position-controlled arm
    does not give way sideways; a simulated drive pushed aside by the held rod would otherwise
    carry the offset into the next motion) at the measured height (a press stops on the object
    above its setpoint, and the next motion starts from there)."""
    commanded, measured = backend.commanded_pose(arm), backend.pose(arm)
    return Pose4(commanded.x, commanded.y, measured.z, commanded.theta)


def lowest_centre_line(reference: Pose4, box: Box, width_m: float) -> float:
    """The lowest the object's centre line can be at a reference's x, y: lying on the floor,
    or on the rim when the point is within d_O of a wall's inner face or beyond it."""
    inner = np.array([box.length_m / 2, box.width_m / 2]) - width_m
    on_floor = bool(np.all(np.abs(reference.position[:2]) < inner))
    return width_m / 2 + (0.0 if on_floor else box.height_m)


def placing_entry(template: np.ndarray, s: int, k: int, position: np.ndarray) -> int:
    """Where the Hover carrying the object to p^L joins the template: the point nearest to the
    arm among p*_s … p^L, past the packed part. The nearest of all (the paper's rule) can lie on
    the packed loop: PEF-972's end, grasped outside the −x wall, was carried round the whole
    outer loop from p*_45 to p*_145, winding the rod up until its first end flew out."""
    candidates = np.arange(s, k + 1)
    horizontal = np.linalg.norm(template[candidates, :2] - np.asarray(position)[:2], axis=1)
    return int(candidates[int(np.argmin(horizontal))])


def fixing_entry(template: np.ndarray, k: int, f: int, position: np.ndarray) -> int:
    """Where the assistant's Hover to p^F joins the template: the point nearest to the arm
    among those beyond p^F from p^L, so the follow never passes over the active arm at p^L."""
    beyond = np.arange(0, f + 1) if f < k else np.arange(f, len(template))
    horizontal = np.linalg.norm(template[beyond, :2] - np.asarray(position)[:2], axis=1)
    return int(beyond[int(np.argmin(horizontal))])


def skeleton_with_point(skeleton: np.ndarray, point: np.ndarray) -> tuple[np.ndarray, int]:
    """P^O with p^G inserted in arc-length order, and its index: Hover ends exactly above p^G."""
    skeleton = np.asarray(skeleton, dtype=float)
    if len(skeleton) < 2:
        raise InputError("the skeleton P^O has fewer than two points: nothing to hover along")
    nearest = int(np.argmin(np.linalg.norm(skeleton - point, axis=1)))
    direction = skeleton[min(nearest + 1, len(skeleton) - 1)] - skeleton[max(nearest - 1, 0)]
    after = float(np.dot(point - skeleton[nearest], direction)) > 0
    index = nearest + 1 if after else nearest
    return np.insert(skeleton, index, point, axis=0), index
