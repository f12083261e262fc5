"""One real arm: its RTDE interfaces, its gripper, and the command it is carrying out.

A motion is checked whole (see ``safety``) and then either streamed, one servoL per control
period through the trajectory's samples, or sent as one blended moveL through its waypoints.
It succeeds once the received TCP pose is within the tolerances of the goal after the
trajectory's time, and fails when the arm has not arrived ``settle_timeout_s`` later.
Streaming advances by one sample per control period whatever the tree's tick took, so a slow
tick slows the motion down instead of making the next target jump. The measured θ is kept as
wound (the TCP's rotation vector gives it modulo a turn), so the planner turns the wrist back
and the safety check bounds its turns from the first pose read, taken as the home turn.

A motion that goes straight down (Approach, Fix) ends where the arm stands once the TCP force has
changed by ``safety.max_press_force_n`` since the motion started: the tool has met the object
(or the floor). A UR follows its targets stiffly, and a press's target lies 6 mm below the
object's centre line; the simulated drives stop on the object at their force limit, and so
does the real arm now. Measured as a change, the bound does not depend on the sensor's
offset or the payload's weight, nor on the sign convention of the reading.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from leobt.arms import Arm
from leobt.backends.base import CommandState, CommandStatus
from leobt.backends.ur_rtde.calibration import ArmConfig, CellConfig
from leobt.backends.ur_rtde.grippers import Gripper, GripperError
from leobt.backends.ur_rtde.interfaces import RobotInterfaces
from leobt.backends.ur_rtde.poses import pose4_to_tcp, tcp_to_pose4, tool_tilt
from leobt.backends.ur_rtde.safety import SafetyViolation, check_samples, check_start, check_waypoints, check_wrist_turn
from leobt.geometry.pose import Pose4, wrap_angle
from leobt.motion import Trajectory
from leobt.motion.angles import nearest_equivalent

PATH_TIME_FACTOR = 2.0
"""A moveL path may take this many times the trajectory's duration (its own speed profile)
before the settle timeout starts."""


class ConnectionLost(Exception):
    """A controller or gripper stopped answering; the backend turns it into a fault."""


@dataclass
class _Motion:
    """A motion in progress: the UR targets to send and the goal to arrive at."""

    targets: np.ndarray  # (n, 6) TCP poses, base frame
    goal: Pose4
    waypoints: np.ndarray  # (m, 6) TCP poses for a moveL path
    speed_m_s: float
    deadline_s: float  # trajectory time allowed before the settle timeout
    descends: bool  # straight down (Approach, Fix): the motion ends on contact
    start_force: np.ndarray  # the TCP force (N, box frame) when it started
    sent: int = 0
    steps: int = 0


@dataclass
class _GripperCommand:
    close: bool
    started_s: float


class ArmDriver:
    """Drives one arm's controller and gripper; ``read`` then ``cycle`` once per control period."""

    def __init__(self, config: ArmConfig, cell: CellConfig, interfaces: RobotInterfaces, gripper: Gripper) -> None:
        self.config = config
        self.arm: Arm = config.arm
        self.interfaces = interfaces
        self.gripper = gripper
        self._cell = cell
        self._period_s = 1.0 / cell.motion.frequency_hz
        self.status = CommandStatus(CommandState.IDLE)
        self.closed = False
        self.holding = False
        self.measured_tcp = np.zeros(6)
        self.measured_force = np.zeros(3)
        self.measured = config.home
        self._wound_theta: float | None = None
        self._motion: _Motion | None = None
        self._gripper_command: _GripperCommand | None = None

    @property
    def label(self) -> str:
        return f"{self.arm.value} arm ({self.config.host})"

    def read(self) -> str | None:
        """Read the measured pose; the reason to stop everything if the arm stopped or went away."""
        control, receive = self.interfaces.control, self.interfaces.receive
        try:
            if not (control.isConnected() and receive.isConnected()):
                return f"lost the connection to the {self.label}"
            if receive.isEmergencyStopped():
                return f"emergency stop on the {self.label}"
            if receive.isProtectiveStopped():
                return f"protective stop on the {self.label}"
            tcp = np.array(receive.getActualTCPPose(), dtype=float)
            force = np.array(receive.getActualTCPForce()[:3], dtype=float)
        except RuntimeError as error:
            return f"lost the connection to the {self.label}: {error}"
        self.measured_tcp = tcp
        self.measured_force = self.config.T_box_base[:3, :3] @ force  # the reading is in the base frame
        pose = tcp_to_pose4(tcp, self.config.T_box_base)
        # θ as wound: a control period turns the tool far less than a half turn; the first
        # read is taken at the home turn
        previous = self.config.home.theta if self._wound_theta is None else self._wound_theta
        wound = nearest_equivalent(previous, pose.theta)
        self._wound_theta = wound
        self.measured = Pose4(pose.x, pose.y, pose.z, wound)
        return None

    def check_tool_down(self) -> str | None:
        """Why the arm cannot start (its tool is not pointing down), or None."""
        tilt = tool_tilt(self.measured_tcp, self.config.T_box_base)
        if tilt > self._cell.safety.max_tilt_rad:
            return (
                f"the {self.label}'s tool is tilted {math.degrees(tilt):.1f}° from straight down "
                f"(at most {math.degrees(self._cell.safety.max_tilt_rad):.1f}°): jog it to point down, "
                f"or check the base pose in the calibration"
            )
        return None

    def start_motion(self, trajectory: Trajectory) -> None:
        """Check the whole motion and queue it; a refusal is the FAILED status, nothing is sent."""
        safety = self._cell.safety
        samples = trajectory.samples(self._cell.motion.frequency_hz)
        try:
            check_start(samples.position[0], self.measured, safety)
            check_samples(samples, safety)
            check_wrist_turn(samples.position[:, 3], self.config.home.theta, safety)
            if self._cell.motion.mode == "path":
                check_waypoints(trajectory.waypoints, safety)
        except SafetyViolation as error:
            self.status = CommandStatus(CommandState.FAILED, f"{self.arm.value} arm: refused before sending: {error}")
            return
        self._motion = _Motion(
            targets=self._tcp_poses(samples.position),
            goal=Pose4.from_array(trajectory.goal),
            waypoints=self._tcp_poses(trajectory.waypoints),
            speed_m_s=max(float(np.linalg.norm(samples.velocity[:, :3], axis=1).max()), 1e-3),
            deadline_s=trajectory.duration * (PATH_TIME_FACTOR if self._cell.motion.mode == "path" else 1.0),
            descends=self._straight_down(samples.position[0], trajectory.goal),
            start_force=self.measured_force.copy(),
        )
        self._gripper_command = None
        self.status = CommandStatus(CommandState.RUNNING)

    def _tcp_poses(self, poses: np.ndarray) -> np.ndarray:
        """Box-frame poses (n, 4) as TCP poses (n, 6) with a continuous rotation vector."""
        out, reference = [], self.measured_tcp[3:]
        for pose in np.atleast_2d(poses):
            tcp = pose4_to_tcp(Pose4.from_array(pose), self.config.T_box_base, reference)
            reference = tcp[3:]
            out.append(tcp)
        return np.array(out)

    def start_gripper(self, close: bool, now: float) -> None:
        """Send the gripper its command (a lost gripper raises ConnectionLost)."""
        self._motion = None
        try:
            self.gripper.start(close, now)
        except GripperError as error:
            raise ConnectionLost(str(error)) from None
        self._gripper_command = _GripperCommand(close, now)
        self.status = CommandStatus(CommandState.RUNNING)

    def cycle(self, now: float) -> None:
        """Send this period's command, or notice that the running one is done."""
        if self.status.state is not CommandState.RUNNING:
            return
        try:
            if self._motion is not None:
                self._cycle_motion(self._motion)
            elif self._gripper_command is not None:
                self._cycle_gripper(self._gripper_command, now)
        except (RuntimeError, GripperError) as error:
            raise ConnectionLost(f"lost the {self.label}: {error}") from None

    def _cycle_motion(self, motion: _Motion) -> None:
        control, mode = self.interfaces.control, self._cell.motion
        safety = self._cell.safety
        if mode.mode == "servo" and motion.sent < len(motion.targets):
            accepted = control.servoL(
                list(motion.targets[motion.sent]), safety.max_speed_m_s, safety.max_acceleration_m_s2,
                self._period_s, mode.lookahead_s, mode.gain,
            )
            motion.sent += 1
            if not accepted:
                raise ConnectionLost(f"the {self.label} refused servoL: is the control script running?")
        elif mode.mode == "path" and motion.sent == 0:
            path = [[*pose, motion.speed_m_s, safety.max_acceleration_m_s2, blend]
                    for pose, blend in zip(motion.waypoints, self._blends(motion.waypoints))]
            motion.sent = len(path)
            if not control.moveL(path, True):
                raise ConnectionLost(f"the {self.label} refused the moveL path: is the control script running?")
        motion.steps += 1
        if motion.descends and self._stopped_on_contact(motion):
            return
        elapsed = motion.steps * self._period_s
        if elapsed < motion.deadline_s or (mode.mode == "servo" and motion.sent < len(motion.targets)):
            return
        if self._arrived(motion.goal) and not (mode.mode == "path" and control.getAsyncOperationProgressEx().isAsyncOperationRunning()):
            self._stop_motion()
            self.status = CommandStatus(CommandState.SUCCEEDED)
        elif elapsed > motion.deadline_s + mode.settle_timeout_s:
            gap = float(np.linalg.norm(self.measured.position - motion.goal.position))
            self._stop_motion()
            self.status = CommandStatus(
                CommandState.FAILED,
                f"the {self.label} did not reach {motion.goal} within {mode.settle_timeout_s:.1f} s "
                f"of the trajectory's end: it stopped {gap * 1e3:.1f} mm away",
            )

    def _straight_down(self, start: np.ndarray, goal: np.ndarray) -> bool:
        """Whether a motion goes straight down (Approach, Fix): its goal below its start, at the
        same x, y. A Hover that ends lower is not stopped on contact: it would report arriving
        where it did not (the controller's protective stop guards it)."""
        tolerance = self._cell.motion.position_tolerance_m
        return bool(goal[2] < start[2] - tolerance and np.linalg.norm(goal[:2] - start[:2]) <= tolerance)

    def _stopped_on_contact(self, motion: _Motion) -> bool:
        """Stop a descending motion where the arm stands once the TCP force has changed by the
        press bound since it started (its status SUCCEEDED, saying so); whether it stopped."""
        contact = float(np.linalg.norm(self.measured_force - motion.start_force))
        bound = self._cell.safety.max_press_force_n
        if contact < bound:
            return False
        self._stop_motion()
        self.status = CommandStatus(
            CommandState.SUCCEEDED,
            f"stopped on contact at z = {self.measured.z * 1e3:.1f} mm, "
            f"{motion.goal.z * 1e3:.1f} mm the target ({contact:.1f} N, max_press_force_n {bound:.0f} N)",
        )
        return True

    def _blends(self, waypoints: np.ndarray) -> list[float]:
        """Blend radii: the configured one, at most 40 % of the shorter neighbouring segment, 0 at the ends."""
        lengths = np.linalg.norm(np.diff(waypoints[:, :3], axis=0), axis=1)
        blends = [0.0] * len(waypoints)
        for k in range(1, len(waypoints) - 1):
            blends[k] = min(self._cell.motion.blend_m, 0.4 * float(min(lengths[k - 1], lengths[k])))
        return blends

    def _arrived(self, goal: Pose4) -> bool:
        mode = self._cell.motion
        gap = float(np.linalg.norm(self.measured.position - goal.position))
        turn = abs(wrap_angle(self.measured.theta - goal.theta))
        return gap <= mode.position_tolerance_m and turn <= mode.angle_tolerance_rad

    def _cycle_gripper(self, command: _GripperCommand, now: float) -> None:
        result = self.gripper.poll(now)
        if result is not None:
            self.closed, self.holding = command.close, result.holding
            self._gripper_command = None
            if result.failure:
                self.status = CommandStatus(CommandState.FAILED, f"the {self.arm.value} gripper: {result.failure}")
            else:
                self.status = CommandStatus(CommandState.SUCCEEDED)
        elif now - command.started_s > self.config.gripper.timeout_s:
            self.gripper.stop()
            self._gripper_command = None
            action = "closing" if command.close else "opening"
            self.status = CommandStatus(
                CommandState.FAILED,
                f"the {self.arm.value} gripper did not finish {action} within {self.config.gripper.timeout_s:.1f} s",
            )

    def finish_where_stopped(self) -> None:
        """End a fully streamed motion as done where the arm stands: in a dry run the twin,
        whose simulated drive stops on the object it presses, says when a motion is over (a
        real UR, stiff, would press on to its target)."""
        motion = self._motion
        if motion is None or (self._cell.motion.mode == "servo" and motion.sent < len(motion.targets)):
            return
        self._stop_motion()
        self.status = CommandStatus(CommandState.SUCCEEDED)

    def _stop_motion(self) -> None:
        """servoStop or stopL, decelerating at the configured rate."""
        deceleration = self._cell.safety.stop_deceleration_m_s2
        if self._cell.motion.mode == "servo":
            self.interfaces.control.servoStop(deceleration)
        else:
            self.interfaces.control.stopL(deceleration)
        self._motion = None

    def halt(self, reason: str) -> None:
        """Stop the running command (the arm decelerates, the jaws stop); its status FAILED."""
        if self.status.state is not CommandState.RUNNING:
            return
        try:
            if self._motion is not None:
                self._stop_motion()
            if self._gripper_command is not None:
                self.gripper.stop()
                self._gripper_command = None
        except (RuntimeError, GripperError) as error:
            raise ConnectionLost(f"lost the {self.label} while stopping it: {error}") from None
        self.status = CommandStatus(CommandState.FAILED, reason)

    def stop_everything(self, reason: str) -> list[str]:
        """Stop the arm whatever it is doing, as far as it still answers; what could not be sent."""
        problems = []
        try:
            if self.interfaces.control.isConnected():
                self._stop_motion()
        except RuntimeError as error:
            problems.append(f"{self.label}: {error}")
        if self._gripper_command is not None:
            try:
                self.gripper.stop()
            except GripperError as error:
                problems.append(str(error))
        self._motion = self._gripper_command = None
        if self.status.state is CommandState.RUNNING:
            self.status = CommandStatus(CommandState.FAILED, reason)
        return problems
