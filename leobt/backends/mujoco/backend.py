"""The MuJoCo backend: the packing cell of a Scenario simulated headless, in lockstep with the tree.

Same semantics as the PyBullet backend, on another engine:

- Each arm's tool is a gripper body pulled along its trajectory, sampled at every physics step,
  by force-limited drives (leobt.backends.mujoco.gripper); with ``arm_model: ur3`` the UR3
  links follow it through the shared closed-form inverse kinematics.
- Close: the fingers move together; when they reach the object's width with part of the object
  between them, the enclosed segments are welded to the gripper's jaw, which turns about the
  jaws' closing axis against the pads' torsional friction (a pinch grasp). Closing on nothing
  closes the fingers fully (holding() false). Open: the welds go, the fingers part until fully
  open or until a finger touches a wall, the table or the other gripper (a force-limited
  gripper stops there; the release succeeds if the fingers parted wider than the object).
- Fix is a motion like any other: the closed fingers press on the rod through contacts.
- Guards every control period (NaN, exploding speeds, the object through the table or a wall,
  MuJoCo's own instability warning, a gripper driven into the table or a wall) set a fault that
  ends every command with its message.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import mujoco
import numpy as np

from leobt.arms import Arm
from leobt.backends.base import Capability, CommandState, CommandStatus, Fault
from leobt.backends.mujoco.camera import DepthCamera, check_offscreen_rendering
from leobt.backends.mujoco.chain import Chain
from leobt.backends.mujoco.gripper import FINGER_THICKNESS_M, HORIZONTAL_DRIVE, LINEAR_DRIVE, PALM_OVERHANG_M, YAW_DRIVE, GripperGeometry
from leobt.backends.mujoco.mjcf import (
    DRIVE_AXES,
    OBSTACLE_GEOMS,
    drive_joint,
    finger_geom,
    grasp_weld,
    gripper_body,
    jaw_joint,
    scene_xml,
)
from leobt.backends.mujoco.options import MuJoCoOptions, options_from_mapping
from leobt.backends.mujoco.ur3 import COUPLING_M, UR3Arms
from leobt.backends.registry import BackendError
from leobt.backends.sim import guards
from leobt.backends.sim.guards import GRIPPER_PENETRATION_M
from leobt.backends.sim.jaws import enclosed_segments
from leobt.backends.sim.rod import RodDiscretization
from leobt.backends.sim.relaxation import RelaxingRests, StressRelaxation
from leobt.backends.sim.start_check import START_TOLERANCE_M, START_TOLERANCE_RAD, start_offset
from leobt.geometry.pose import Pose4
from leobt.motion.limits import MotionLimits
from leobt.motion.trajectory import Trajectory
from leobt.perception.frame import DepthFrame
from leobt.scenario import Scenario, with_seed

_INSTABILITY_WARNINGS = {
    mujoco.mjtWarning.mjWARN_BADQPOS: "position",
    mujoco.mjtWarning.mjWARN_BADQVEL: "velocity",
    mujoco.mjtWarning.mjWARN_BADQACC: "acceleration",
}
"""MuJoCo's own checks: on these it resets the state to the model's reference, so they must end the run."""
FINGER_CONTACT_M = 0.0005
"""Opening fingers stop when one comes this close to a wall, the table or the other gripper:
a force-limited gripper stops on what it meets instead of pushing through it."""
RELEASE_MARGIN_M = 0.004
"""Fingers stopped while opening have released the object if they parted this much wider than it."""
STARTUP_SETTLE_S = 0.5
"""The rod is let settle on the table this long before the clock starts (its start is not at rest)."""


@dataclass
class _ArmState:
    """What the backend keeps per arm between steps."""

    pose: np.ndarray
    gap_m: float
    velocity: np.ndarray = field(default_factory=lambda: np.zeros(4))
    status: CommandStatus = CommandStatus(CommandState.IDLE)
    trajectory: Trajectory | None = None
    trajectory_start_s: float = 0.0
    motion_command: bool = False
    gap_target_m: float | None = None
    closing: bool = False
    closed: bool = False
    closing_from_m: float = 0.0  # the gap the fingers closed from: only what lay between them is held
    held: list[int] = field(default_factory=list)


class MuJoCoBackend:
    """The cell on MuJoCo 4: ``MuJoCoBackend(scenario, gui=False, seed=None, **mujoco_options)``."""

    name = "mujoco"
    capabilities = frozenset(Capability)

    def __init__(self, scenario: Scenario, *, gui: bool = False, seed: int | None = None, **options: object) -> None:
        if seed is not None:
            scenario = with_seed(scenario, seed)
        if scenario.object_model != "rod":
            raise BackendError(
                f"the mujoco backend simulates the object as a rod only, not {scenario.object_model!r}; "
                f"use model: rod or the pybullet backend"
            )
        self.scenario = scenario
        self.options: MuJoCoOptions = options_from_mapping(scenario.engine.get("mujoco"), **options)
        self.box = scenario.box
        self.control_period_s = self.options.control_period_s
        self.motion_limits = MotionLimits()
        self.rod = RodDiscretization(scenario.leo, segments=self.options.segments, inertia_scale=1.0)
        self.gripper = GripperGeometry.for_object(scenario.leo, scenario.box)
        coupling = COUPLING_M if scenario.arm_model == "ur3" else 0.0
        self.gripper_size_m = (self.gripper.jaw_space().body_radius(FINGER_THICKNESS_M, PALM_OVERHANG_M),
                               self.gripper.reach_above_m + self.gripper.palm_height_m + coupling)
        self.mjcf = scene_xml(scenario, self.options, self.rod, self.gripper)
        self.model = mujoco.MjModel.from_xml_string(self.mjcf)
        self.data = mujoco.MjData(self.model)
        self._chain = Chain(self.model, self.rod.segments, self.rod.segment_length_m)
        relaxation = StressRelaxation.of_material(scenario.leo.material)
        self._relaxing = RelaxingRests(relaxation, self.rod.segments - 1, 3) if relaxation.active else None
        self._chain.place(self.model, self.data, self.rod.nodes_from_centreline(scenario.start_centreline(200)))
        self._drive_qpos = {
            arm: np.array([self.model.joint(drive_joint(arm, axis)).qposadr[0] for axis in DRIVE_AXES]) for arm in Arm
        }
        self._drive_actuators = {
            arm: np.array([self.model.actuator(drive_joint(arm, axis)).id for axis in DRIVE_AXES]) for arm in Arm
        }
        self._feed_forward_s = np.array([HORIZONTAL_DRIVE.kv / HORIZONTAL_DRIVE.kp] * 2 + [LINEAR_DRIVE.kv / LINEAR_DRIVE.kp, YAW_DRIVE.kv / YAW_DRIVE.kp])
        self._fingers = {
            arm: [int(self.model.geom(finger_geom(arm, side)).id) for side in (-1, 1)] for arm in Arm
        }
        self._gripper_geoms = {
            arm: [int(g) for g in np.flatnonzero(self.model.geom_bodyid == self.model.body(gripper_body(arm)).id)]
            for arm in Arm
        }
        self._obstacles = {int(self.model.geom(name).id): name.replace("_", " ") for name in OBSTACLE_GEOMS}
        self._stiffen_jaw_friction()
        self._welds = {arm: [int(self.model.equality(grasp_weld(arm, k)).id) for k in range(self.rod.segments)] for arm in Arm}
        self._walls = guards.box_walls(scenario.box, scenario.wall_thickness_m)
        self._guard_limits = guards.GuardLimits()
        self._arms = {
            arm: _ArmState(pose=scenario.arm_spec(arm).home.as_array(), gap_m=self.gripper.opening_m) for arm in Arm
        }
        self._ur3 = self._make_ur3() if scenario.arm_model == "ur3" else None
        if self._ur3 is not None:
            for arm in Arm:
                self._gripper_geoms[arm] += self._ur3.geoms[arm][2:]  # the base and shoulder stand on the table
        for arm in Arm:
            self.data.qpos[self._drive_qpos[arm]] = self._arms[arm].pose
            self._place_tool(arm)
        mujoco.mj_forward(self.model, self.data)
        self._fault: Fault | None = None
        check_offscreen_rendering()
        self._camera = DepthCamera(
            self.model, scenario.camera, np.random.default_rng(scenario.seed), rgb=self.options.rgb
        )
        self._viewer = self._open_viewer() if gui else None
        self._settle()
        self._physics_steps = 0
        self._closed = False

    # ----- the Backend protocol -----

    def start_motion(self, arm: Arm, trajectory: Trajectory) -> None:
        """Start following a trajectory; a refusal is a FAILED status with the reason."""
        state = self._arms[arm]
        state.motion_command = True
        reason = self._refusal(arm, trajectory)
        if reason:
            state.status = CommandStatus(CommandState.FAILED, reason)
            return
        state.trajectory = trajectory
        state.trajectory_start_s = self.time()
        state.status = CommandStatus(CommandState.RUNNING)

    def start_gripper(self, arm: Arm, close: bool) -> None:
        """Start closing (grasping what lies between the fingers) or opening (releasing)."""
        state = self._arms[arm]
        state.motion_command = False
        if self._fault is not None:
            state.status = CommandStatus(CommandState.FAILED, str(self._fault))
            return
        if close and state.closed:
            # Fingers already shut stay as they are, holding what they held: a closed press
            # sent to close again must not take hold of the rod it pushes on.
            state.status = CommandStatus(CommandState.SUCCEEDED)
            return
        state.status = CommandStatus(CommandState.RUNNING)
        state.closing = close
        if close:
            state.closing_from_m = state.gap_m
            target = self.gripper.held_gap_m if self._enclosed(arm).size else self.gripper.closed_gap_m
            if state.gap_m <= target + 1e-12:
                state.gap_target_m = None
                self._finish_closing(arm)
            else:
                state.gap_target_m = target
        else:
            self._release(arm)
            state.closed = False
            state.gap_target_m = self.gripper.opening_m

    def command_status(self, arm: Arm) -> CommandStatus:
        """The state of the arm's last command."""
        return self._arms[arm].status

    def halt(self, arm: Arm) -> None:
        """Stop the running command: a motion decelerates within the limits, the fingers stop."""
        state = self._arms[arm]
        if state.status.state is not CommandState.RUNNING:
            return
        if state.motion_command and state.trajectory is not None:
            elapsed = self.time() - state.trajectory_start_s
            state.trajectory = state.trajectory.stopping(elapsed, self.motion_limits)
            state.trajectory_start_s = self.time()
        elif not state.motion_command:
            state.gap_target_m = None
        state.status = CommandStatus(CommandState.FAILED, f"{arm.value} arm halted at t = {self.time():.3f} s")

    def pose(self, arm: Arm) -> Pose4:
        """The measured tool pose: where the drive got the gripper (on the object when pressing)."""
        return Pose4.from_array(self.data.qpos[self._drive_qpos[arm]])

    def commanded_pose(self, arm: Arm) -> Pose4:
        """The drive's setpoint (the pose its PD actuators pull the gripper towards)."""
        return Pose4.from_array(self._arms[arm].pose)

    def home_pose(self, arm: Arm) -> Pose4:
        return self.scenario.arm_spec(arm).home

    def base_xy(self, arm: Arm) -> np.ndarray:
        return np.array(self.scenario.arm_spec(arm).base_m[:2])

    def gripper_closed(self, arm: Arm) -> bool:
        return self._arms[arm].closed

    def holding(self, arm: Arm) -> bool:
        return bool(self._arms[arm].held)

    def capture(self) -> DepthFrame:
        """A top-view depth frame, rendered offscreen with the L515 noise model, with the
        grippers' poses at that instant (the robot's self-filter, perception/tools.py)."""
        tools = [self.gripper.jaw_space().top_view(self.pose(arm), FINGER_THICKNESS_M, PALM_OVERHANG_M) for arm in Arm]
        return self._camera.capture(self.data, self.time(), np.array(tools))

    def time(self) -> float:
        """Simulated seconds since the start (after the rod settled)."""
        return self._physics_steps * self.options.dt

    def step(self) -> None:
        """One control period: ``substeps`` physics steps with the tools on their trajectories."""
        if self._closed:
            raise RuntimeError("the MuJoCo backend is closed")
        if self._fault is not None:  # the clock runs on, the cell stands still
            self._physics_steps += self.options.substeps
            return
        for _ in range(self.options.substeps):
            for arm in Arm:
                self._advance_arm(arm, self.options.dt)
            self._chain.apply_drag(self.model, self.data, self.options.linear_damping)
            mujoco.mj_step(self.model, self.data)
            self._physics_steps += 1
        if self._relaxing is not None:
            rests = self._relaxing.advance(self._chain.bends(self.data), self.control_period_s)
            self._chain.set_spring_rests(self.model, rests)
        message = self._guard()
        if message:
            self._set_fault(message)
        if self._viewer is not None:
            self._viewer.sync()

    def fault(self) -> Fault | None:
        return self._fault

    def close(self) -> None:
        """Free the renderer and the viewer; idempotent."""
        self._camera.close()
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None
        self._closed = True

    # ----- GroundTruth -----

    def true_centreline(self) -> np.ndarray:
        """(n+1, 3) segment end points of the rod, box frame, from its first end."""
        return self._chain.nodes(self.data)

    # ----- inside -----

    def _refusal(self, arm: Arm, trajectory: Trajectory) -> str:
        """Why a trajectory cannot start on this arm, or ''."""
        if self._fault is not None:
            return str(self._fault)
        start = trajectory.sample(0.0).position
        offset, turn = start_offset(start, np.array([self.pose(arm).as_array(), self._arms[arm].pose]))
        if offset > START_TOLERANCE_M or turn > START_TOLERANCE_RAD:
            return (
                f"the {arm.value} arm's trajectory starts at {Pose4.from_array(start)}, "
                f"{offset * 1e3:.1f} mm and {math.degrees(turn):.1f}° from the arm at {self.pose(arm)}"
            )
        if trajectory.limits is not None:
            for name in ("velocity", "acceleration", "jerk"):
                planned, allowed = getattr(trajectory.limits, name), getattr(self.motion_limits, name)
                if any(p > a * (1 + 1e-9) for p, a in zip(planned, allowed)):
                    return f"the {arm.value} arm's trajectory was planned with {name} limits {planned} above the arm's {allowed}"
        lowest = float(trajectory.position_bounds()[0][2]) - self.gripper.reach_below_m
        if lowest < -GRIPPER_PENETRATION_M:
            return (
                f"the {arm.value} arm's trajectory would put the fingertips {-lowest * 1e3:.1f} mm "
                f"below the table top"
            )
        if self._ur3 is not None:
            return self._ur3.unreachable(arm, trajectory)
        return ""

    def _advance_arm(self, arm: Arm, dt: float) -> None:
        """Move the tool along its trajectory and the fingers towards their target, one step."""
        state = self._arms[arm]
        if state.trajectory is not None:
            elapsed = (self._physics_steps + 1) * dt - state.trajectory_start_s
            sample = state.trajectory.sample(elapsed)
            state.pose, state.velocity = sample.position, sample.velocity
            self._place_tool(arm)
            if elapsed >= state.trajectory.duration - 1e-9:
                state.trajectory = None
                state.velocity = np.zeros(4)
                self._place_tool(arm)
                if state.motion_command and state.status.state is CommandState.RUNNING:
                    state.status = CommandStatus(CommandState.SUCCEEDED)
        if state.gap_target_m is not None:
            if not state.closing and self._finger_blocked(arm):
                self._stop_opening(arm)
                return
            speed = (self.gripper.opening_m - self.gripper.closed_gap_m) / self.options.gripper_stroke_s
            change = state.gap_target_m - state.gap_m
            state.gap_m += math.copysign(min(abs(change), speed * dt), change)
            self._place_fingers(arm)
            if abs(state.gap_target_m - state.gap_m) < 1e-12:
                state.gap_target_m = None
                if state.closing:
                    self._finish_closing(arm)
                elif state.status.state is CommandState.RUNNING and not state.motion_command:
                    state.status = CommandStatus(CommandState.SUCCEEDED)

    def _finger_blocked(self, arm: Arm) -> bool:
        """Whether a finger touches a wall, the table or the other gripper: opening stops there."""
        from_to = np.zeros(6)
        obstacles = list(self._obstacles) + self._gripper_geoms[arm.other]
        return any(
            mujoco.mj_geomDistance(self.model, self.data, finger, obstacle, 0.01, from_to) < FINGER_CONTACT_M
            for finger in self._fingers[arm]
            for obstacle in obstacles
        )

    def _stop_opening(self, arm: Arm) -> None:
        """The fingers stopped on an obstacle: released if they parted wider than the object."""
        state = self._arms[arm]
        state.gap_target_m = None
        if state.status.state is not CommandState.RUNNING or state.motion_command:
            return
        if state.gap_m >= self.gripper.held_gap_m + RELEASE_MARGIN_M:
            state.status = CommandStatus(CommandState.SUCCEEDED)
        else:
            state.status = CommandStatus(
                CommandState.FAILED,
                f"the {arm.value} gripper's fingers stopped on an obstacle at a {state.gap_m * 1e3:.1f} mm gap, "
                f"not wider than the object ({self.gripper.held_gap_m * 1e3:.1f} mm)",
            )

    def _finish_closing(self, arm: Arm) -> None:
        """The fingers reached their target: weld what they enclose, or report closing on nothing."""
        state = self._arms[arm]
        state.closed = True
        mujoco.mj_kinematics(self.model, self.data)
        enclosed = self._enclosed(arm, state.closing_from_m)
        # Closing on nothing succeeds (the assistant presses with a closed gripper); holding()
        # says whether the jaws caught the object, and a grasp (Close with hold) checks it.
        state.held = []
        if enclosed.size and state.gap_m <= self.gripper.held_gap_m + 1e-9:
            for k in enclosed:
                self._weld(arm, int(k))
            state.held = [int(k) for k in enclosed]
        if state.status.state is CommandState.RUNNING and not state.motion_command:
            state.status = CommandStatus(CommandState.SUCCEEDED)

    def _enclosed(self, arm: Arm, opening_m: float | None = None) -> np.ndarray:
        """Segments whose centre line lies between the arm's fingers (at ``opening_m`` or as they are)."""
        jaws = replace(self.gripper.jaw_space(), opening_m=opening_m or self._arms[arm].gap_m)
        return enclosed_segments(jaws, self.pose(arm), self._chain.nodes(self.data))

    def _weld(self, arm: Arm, k: int) -> None:
        """Switch on the weld of segment k to the gripper's jaw, at their present relative pose."""
        weld = self._welds[arm][k]
        gripper = self.model.eq_obj1id[weld]
        segment = self.model.eq_obj2id[weld]
        rotation = self.data.xmat[gripper].reshape(3, 3)
        relative = np.zeros(4)
        mujoco.mju_mat2Quat(relative, (rotation.T @ self.data.xmat[segment].reshape(3, 3)).flatten())
        self.model.eq_data[weld, 0:3] = 0.0
        self.model.eq_data[weld, 3:6] = rotation.T @ (self.data.xpos[segment] - self.data.xpos[gripper])
        self.model.eq_data[weld, 6:10] = relative
        self.data.eq_active[weld] = 1

    def _stiffen_jaw_friction(self) -> None:
        """Scale the jaw hinges' dry friction by the held rod's inertia, not the bare jaw's.

        MuJoCo softens a dof's friction by that dof's inverse inertia, computed once at compile
        time, here for the few-gram jaw alone (~7e4 /kg·m²): the grip would then slip at
        any moment. A grasp turns the whole rod about the jaw axis, at most m·L²/3 about an end.
        """
        rod_inertia = self.rod.segment_mass_kg * self.rod.segments * self.scenario.leo.length_m**2 / 3
        for arm in Arm:
            self.model.dof_invweight0[self.model.joint(jaw_joint(arm)).dofadr[0]] = 1.0 / rod_inertia

    def _release(self, arm: Arm) -> None:
        for k in self._arms[arm].held:
            self.data.eq_active[self._welds[arm][k]] = 0
        self._arms[arm].held = []

    def _place_tool(self, arm: Arm) -> None:
        """Aim the drives at the commanded pose, with the velocity as feed-forward."""
        state = self._arms[arm]
        self.data.ctrl[self._drive_actuators[arm]] = state.pose + self._feed_forward_s * state.velocity
        if self._ur3 is not None:
            self._ur3.follow(self.data, arm, self._arms[arm].pose)

    def _place_fingers(self, arm: Arm) -> None:
        offset = (self._arms[arm].gap_m + self.gripper.finger_thickness_m) / 2
        negative, positive = self._fingers[arm]
        self.model.geom_pos[negative, 1] = -offset
        self.model.geom_pos[positive, 1] = offset

    def _settle(self) -> None:
        for _ in range(int(round(STARTUP_SETTLE_S / self.options.dt))):
            self._chain.apply_drag(self.model, self.data, self.options.linear_damping)
            mujoco.mj_step(self.model, self.data)

    def _guard(self) -> str | None:
        """The first guard that trips, as a message, or None."""
        for kind, what in _INSTABILITY_WARNINGS.items():
            warning = self.data.warning[int(kind)]
            if warning.number > 0:
                return (
                    f"MuJoCo found the simulation unstable (NaN, infinite or huge {what} at degree of freedom "
                    f"{warning.lastinfo}) and reset it"
                )
        nodes = self._chain.nodes(self.data)
        linear, angular = self._chain.velocities(self.model, self.data)
        radius = self.rod.radius_m
        return (
            guards.check_finite(nodes, linear, angular)
            or guards.check_table(nodes, radius, self.scenario.table, self._guard_limits)
            or guards.check_walls(nodes, radius, self._walls, self._guard_limits)
            or guards.check_speed(linear, self._guard_limits, angular)
            or self._gripper_collision()
        )

    def _gripper_collision(self) -> str | None:
        """A message when a gripper is driven into the table, a box wall or the other gripper."""
        reach = self.box.height_m + self.gripper.reach_below_m + GRIPPER_PENETRATION_M
        from_to = np.zeros(6)
        for arm in Arm:
            obstacles = {g: f"{arm.other.value} gripper" for g in self._gripper_geoms[arm.other]} if arm is Arm.LEFT else {}
            if self._arms[arm].pose[2] <= reach:
                obstacles.update(self._obstacles)
            for geom in self._gripper_geoms[arm]:
                for obstacle, name in obstacles.items():
                    distance = mujoco.mj_geomDistance(self.model, self.data, geom, obstacle, 0.01, from_to)
                    if distance < -GRIPPER_PENETRATION_M:
                        return (
                            f"the {arm.value} gripper's {self.model.geom(geom).name.split('_', 1)[1].replace('_', ' ')} went {-distance * 1e3:.1f} mm "
                            f"into the {name} at {Pose4.from_array(self._arms[arm].pose)}"
                        )
        return None

    def _set_fault(self, message: str) -> None:
        self._fault = Fault(message, self.time())
        for state in self._arms.values():
            if state.status.state is CommandState.RUNNING:
                state.status = CommandStatus(CommandState.FAILED, str(self._fault))
            state.trajectory = None
            state.gap_target_m = None

    def _make_ur3(self) -> UR3Arms:
        try:
            return UR3Arms(self.model, self.scenario, self.gripper)
        except ValueError as error:
            raise BackendError(f"mujoco: {error}; move the arm's base or its home pose") from None

    def _open_viewer(self) -> object:
        try:
            import mujoco.viewer

            return mujoco.viewer.launch_passive(self.model, self.data)
        except Exception as error:  # the viewer needs a display and GLFW
            raise BackendError(f"the mujoco viewer cannot open ({error}); run without --gui") from None
