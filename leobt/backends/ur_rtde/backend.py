"""The ur_rtde backend: the same trees on two real Universal Robots arms, or in a dry run.

Real: one RTDE control, receive and IO interface per arm (``connect``), the grippers of the
calibration, a RealSense. Each :meth:`URRTDEBackend.step` waits for the controller's period
(initPeriod/waitPeriod), reads both arms, and sends each arm this period's command. A
protective or emergency stop, a lost connection, or Ctrl-C stops every arm (servoStop or
stopL, decelerating) and sets the fault, so every command then fails with its reason.

Dry run (``dry_run=True``): no robot is contacted; the command stream is printed, one line
per command, and played on a twin backend built from the same scenario (by default the
simulator a run takes, ``DEFAULT_SIMULATOR``), or, given recorded ``frames``, on kinematic arms
with the camera playing the frames back.
"""

from __future__ import annotations

import signal
import sys
import threading
import time
from dataclasses import replace
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from leobt.arms import Arm
from leobt.backends.base import Capability, CommandState, CommandStatus, Fault
from leobt.backends.registry import DEFAULT_SIMULATOR, BackendError, create_backend
from leobt.backends.ur_rtde.arm_driver import ArmDriver, ConnectionLost
from leobt.backends.ur_rtde.calibration import CellConfig, cell_from_scenario, load_calibration
from leobt.backends.ur_rtde.cameras import FrameRecorder, RealSenseCamera, RecordedFramesCamera
from leobt.backends.ur_rtde.dry_run import CommandPrinter, DryRunGripper, dry_run_interfaces
from leobt.backends.ur_rtde.grippers import DigitalOutputGripper, Gripper, GripperError, RobotiqGripper
from leobt.backends.ur_rtde.interfaces import Connect, RobotInterfaces, connect_ur_rtde
from leobt.geometry.pose import Pose4
from leobt.motion import Trajectory
from leobt.perception.frame import DepthFrame
from leobt.scenario import ArmSpec, Scenario


class URRTDEBackend:
    """Two UR arms (CB3 at 125 Hz or e-Series at 500 Hz), their grippers and a top-view camera."""

    name = "ur_rtde"
    capabilities = frozenset({Capability.MOTION, Capability.GRIPPER, Capability.CAMERA})

    def __init__(
        self,
        scenario: Scenario,
        *,
        calibration: str | Path | None = None,
        dry_run: bool = False,
        frames: str | Path | None = None,
        twin: str = DEFAULT_SIMULATOR,
        twin_options: dict[str, Any] | None = None,
        echo: TextIO | None = None,
        record_frames: str | Path | None = None,
        connect: Connect = connect_ur_rtde,
        camera: Any = None,
        gui: bool = False,
    ) -> None:
        if gui and not dry_run:
            raise BackendError("--gui opens the twin's window in a dry run; a real cell has no simulator window")
        if frames is not None and not dry_run:
            raise BackendError("recorded frames (--frames) drive a dry run only: add --dry-run")
        if calibration is None and not dry_run:
            raise BackendError(
                "the ur_rtde backend needs the cell's calibration (--calibration FILE, see docs/real-robot.md); "
                "--dry-run works without one"
            )
        self.cell: CellConfig = load_calibration(calibration) if calibration is not None else cell_from_scenario(scenario)
        self.box = scenario.box
        self.dry_run = dry_run
        self.control_period_s = 1.0 / self.cell.motion.frequency_hz
        self.motion_limits = self.cell.safety.motion_limits()
        grippers = [arm.gripper for arm in self.cell.arms.values()]
        self.gripper_size_m = (max(g.radius_m for g in grippers), max(g.height_m for g in grippers))
        self._fault: Fault | None = None
        self._closed = False
        self._clock_s = 0.0
        self._started = time.monotonic()
        self._period_start: Any = None
        self._twin = None
        self._twin_name = twin
        self._arms: dict[Arm, ArmDriver] = {}
        self._camera: Any = None
        self._recorder = FrameRecorder(record_frames) if record_frames is not None else None
        self._previous_sigint: Any = None
        try:
            if dry_run:
                self._start_dry_run(scenario, frames, twin, {"gui": gui, **(twin_options or {})}, echo or sys.stdout)
            else:
                self._start_real(connect, camera)
            self._check_arms_ready()
        except BaseException:
            self.close()
            raise
        self._install_sigint()

    # -- starting -------------------------------------------------------------------------

    def _start_dry_run(self, scenario: Scenario, frames: Any, twin: str, twin_options: dict, echo: TextIO) -> None:
        self.printer = CommandPrinter(echo, self.time)
        if frames is not None:
            self._camera = RecordedFramesCamera(frames)
        else:
            arms = tuple(ArmSpec(c.arm, tuple(c.T_box_base[:3, 3]), c.home) for c in self.cell.arms.values())
            self._twin = create_backend(twin, replace(scenario, arms=arms), **twin_options)
        for arm, config in self.cell.arms.items():
            interfaces = dry_run_interfaces(config, self.printer, self._twin)
            gripper = DryRunGripper(config.gripper, arm, self.printer, self._twin)
            self._arms[arm] = ArmDriver(config, self.cell, interfaces, gripper)

    def _start_real(self, connect: Connect, camera: Any) -> None:
        for arm, config in self.cell.arms.items():
            interfaces = connect(config, self.cell.motion.frequency_hz)
            try:
                gripper = self._gripper(config.gripper.kind, arm, interfaces)
            except GripperError as error:
                _disconnect(interfaces)
                raise BackendError(str(error)) from None
            self._arms[arm] = ArmDriver(config, self.cell, interfaces, gripper)
        self._camera = camera if camera is not None else RealSenseCamera(self.cell.camera, self.time)

    def _gripper(self, kind: str, arm: Arm, interfaces: RobotInterfaces) -> Gripper:
        config = self.cell.arms[arm].gripper
        if kind == "digital_output":
            return DigitalOutputGripper(config, interfaces.io, arm.value)
        return RobotiqGripper(config, arm.value)

    def _check_arms_ready(self) -> None:
        for driver in self._arms.values():
            reason = driver.read() or driver.check_tool_down()
            if reason:
                raise BackendError(f"cannot start: {reason}")

    def _install_sigint(self) -> None:
        """Ctrl-C stops every arm and fails the tree; a second Ctrl-C interrupts as usual."""
        if threading.current_thread() is threading.main_thread():
            self._previous_sigint = signal.signal(signal.SIGINT, self._on_sigint)

    def _on_sigint(self, signum: int, frame: Any) -> None:
        self._restore_sigint()
        self._stop_all("interrupted by Ctrl-C")

    def _restore_sigint(self) -> None:
        if self._previous_sigint is not None:
            signal.signal(signal.SIGINT, self._previous_sigint)
            self._previous_sigint = None

    # -- the Backend protocol -------------------------------------------------------------

    def start_motion(self, arm: Arm, trajectory: Trajectory) -> None:
        """Check the trajectory against the safety limits and start streaming it next period."""
        if self._fault is not None:
            return
        driver = self._arms[arm]
        driver.start_motion(trajectory)
        if self._twin is not None and driver.status.state is CommandState.RUNNING:
            self._twin.start_motion(arm, trajectory)

    def start_gripper(self, arm: Arm, close: bool) -> None:
        if self._fault is not None:
            return
        try:
            self._arms[arm].start_gripper(close, self.time())
        except ConnectionLost as error:
            self._stop_all(str(error))

    def command_status(self, arm: Arm) -> CommandStatus:
        if self._fault is not None:
            return CommandStatus(CommandState.FAILED, str(self._fault))
        return self._arms[arm].status

    def halt(self, arm: Arm) -> None:
        """servoStop / stopL on this arm, decelerating at the configured rate."""
        try:
            self._arms[arm].halt("halted")
        except ConnectionLost as error:
            self._stop_all(str(error))
        if self._twin is not None:
            self._twin.halt(arm)

    def pose(self, arm: Arm) -> Pose4:
        return self._arms[arm].measured

    def commanded_pose(self, arm: Arm) -> Pose4:
        """The measured pose: a UR arm under position control is where it was sent (within
        its tracking error, which the start check of every motion bounds)."""
        return self._arms[arm].measured

    def home_pose(self, arm: Arm) -> Pose4:
        return self.cell.arms[arm].home

    def base_xy(self, arm: Arm) -> np.ndarray:
        return self.cell.arms[arm].T_box_base[:2, 3].copy()

    def gripper_closed(self, arm: Arm) -> bool:
        return self._arms[arm].closed

    def holding(self, arm: Arm) -> bool:
        if self._twin is not None:
            return self._twin.holding(arm)
        return self._arms[arm].holding

    def capture(self) -> DepthFrame:
        frame = self._twin.capture() if self._camera is None else self._camera.capture()
        if self._camera is not None and not isinstance(self._camera, RecordedFramesCamera):
            frame = self._with_grippers(frame)
        if isinstance(self._camera, RecordedFramesCamera) and self._camera.exhausted:
            self._stop_all(f"the recorded frames are exhausted: all {len(self._camera.paths)} of {self._camera.folder} were played")
        if self._recorder is not None:
            self._recorder.save(frame)
        return frame

    def _with_grippers(self, frame: DepthFrame) -> DepthFrame:
        """A live frame with both grippers where the arms measure them (perception's robot
        self-filter, perception/tools.py): a square of the gripper's radius about the TCP, its
        fingertips at the TCP. A recorded frame keeps what it was saved with: the arms are
        elsewhere when it is played."""
        if len(frame.tools):
            return frame
        rows = [[*self.pose(arm).as_array(), config.gripper.radius_m, config.gripper.radius_m, 0.0]
                for arm, config in self.cell.arms.items()]
        return replace(frame, tools=np.array(rows))

    def time(self) -> float:
        return self._clock_s if self.dry_run else time.monotonic() - self._started

    def step(self) -> None:
        """Wait for the control period, read both arms, send each its command for this period."""
        self._wait_period()
        if self._fault is None:
            self._control_cycle()
        self._clock_s += self.control_period_s
        if self._twin is not None:
            while self._twin.time() < self._clock_s - 1e-9:
                self._twin.step()

    def _wait_period(self) -> None:
        """initPeriod/waitPeriod on the first arm's controller: both arms share the rate."""
        driver = next(iter(self._arms.values()))
        try:
            if self._period_start is not None:
                driver.interfaces.control.waitPeriod(self._period_start)
            self._period_start = driver.interfaces.control.initPeriod()
        except RuntimeError as error:
            self._stop_all(f"lost the connection to the {driver.label} while waiting for the control period: {error}")

    def _control_cycle(self) -> None:
        for driver in self._arms.values():
            reason = driver.read()
            if reason:
                self._stop_all(reason)
                return
        if self._twin is not None and self._twin.fault() is not None:
            self._stop_all(f"the twin ({self._twin_name}) faulted: {self._twin.fault().message}")
            return
        now = self.time()
        for arm, driver in self._arms.items():
            try:
                driver.cycle(now)
            except ConnectionLost as error:
                self._stop_all(str(error))
                return
            if self._twin is not None and driver.status.state is CommandState.RUNNING:
                twin_status = self._twin.command_status(arm)
                if twin_status.state is CommandState.FAILED:
                    driver.halt(f"the twin ({self._twin_name}) failed the command: {twin_status.reason}")
                elif twin_status.state is CommandState.SUCCEEDED:
                    driver.finish_where_stopped()

    def _stop_all(self, reason: str) -> None:
        """Stop every arm (servoStop / stopL, grippers too) and set the fault; once only."""
        if self._fault is not None:
            return
        problems: list[str] = []
        for arm, driver in self._arms.items():
            problems += driver.stop_everything(f"stopped: {reason}")
            if self._twin is not None:
                self._twin.halt(arm)
        message = f"every arm stopped: {reason}"
        if problems:
            message += f" (could not reach: {'; '.join(problems)})"
        self._fault = Fault(message, self.time())

    def fault(self) -> Fault | None:
        return self._fault

    def close(self) -> None:
        """Stop the arms, end the control scripts, close every connection; idempotent."""
        if self._closed:
            return
        self._closed = True
        self._restore_sigint()
        for driver in self._arms.values():
            driver.stop_everything("closed")
            _quietly(driver.interfaces.control.stopScript)
            _disconnect(driver.interfaces)
            _quietly(driver.gripper.disconnect)
        if self._camera is not None:
            _quietly(self._camera.close)
        if self._twin is not None:
            self._twin.close()


def _disconnect(interfaces: RobotInterfaces) -> None:
    for interface in (interfaces.control, interfaces.receive, interfaces.io):
        _quietly(interface.disconnect)


def _quietly(call: Any) -> None:
    """Call a closing method of a connection that may already be gone."""
    try:
        call()
    except (RuntimeError, OSError, GripperError):
        pass
