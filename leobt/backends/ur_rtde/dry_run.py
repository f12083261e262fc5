"""The dry run: the commands the real arms would be sent, printed, and played on a twin.

Nothing here opens a socket. ``PrintingControl`` stands where RTDEControlInterface stands and
writes one line per command (``t=1.234 left servoL [x y z rx ry rz] ...``); the arms'
measured poses come either from a twin backend (any registered simulator, driven with the
same trajectories, whose camera closes the loop) or, with recorded frames, from the last
target sent (``KinematicReceive``: arms that arrive exactly, no object physics).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TextIO

import numpy as np

from leobt.arms import Arm
from leobt.backends.base import Backend, CommandState
from leobt.backends.ur_rtde.calibration import ArmConfig, GripperConfig
from leobt.backends.ur_rtde.grippers import GripperResult, gripper_commands
from leobt.backends.ur_rtde.interfaces import RobotInterfaces
from leobt.backends.ur_rtde.poses import pose4_to_tcp


def _vector(values) -> str:
    return "[" + " ".join(f"{float(v):.4f}" for v in values) + "]"


class CommandPrinter:
    """Writes each command as one line, stamped with the backend's clock."""

    def __init__(self, stream: TextIO, clock: Callable[[], float]) -> None:
        self._stream = stream
        self._clock = clock
        self.count = 0

    def line(self, arm: Arm, text: str) -> None:
        self._stream.write(f"t={self._clock():.3f} {arm.value} {text}\n")
        self.count += 1


class _NoAsyncOperation:
    """What getAsyncOperationProgressEx answers once a dry-run moveL has been played."""

    def isAsyncOperationRunning(self) -> bool:
        return False


class PrintingControl:
    """An RTDEControlInterface that prints its commands and remembers the last target."""

    def __init__(self, arm: Arm, printer: CommandPrinter, start_tcp: np.ndarray) -> None:
        self._arm = arm
        self._printer = printer
        self.target = np.array(start_tcp, dtype=float)

    def isConnected(self) -> bool:
        return True

    def initPeriod(self) -> None:
        """The dry run keeps its own clock: nothing to time."""

    def waitPeriod(self, start: None) -> None:
        """The dry run does not wait in real time."""

    def servoL(self, pose, speed, acceleration, time, lookahead_time, gain) -> bool:
        self.target = np.array(pose, dtype=float)
        self._printer.line(
            self._arm,
            f"servoL {_vector(pose)} v={speed:.3f} a={acceleration:.3f} dt={time:.4f} "
            f"lookahead={lookahead_time:.3f} gain={gain:.0f}",
        )
        return True

    def moveL(self, path, asynchronous: bool = False) -> bool:
        self.target = np.array(path[-1][:6], dtype=float)
        entries = "; ".join(f"{_vector(entry[:6])} v={entry[6]:.3f} a={entry[7]:.3f} blend={entry[8]:.4f}" for entry in path)
        self._printer.line(self._arm, f"moveL path of {len(path)} poses: {entries}")
        return True

    def getAsyncOperationProgressEx(self) -> _NoAsyncOperation:
        return _NoAsyncOperation()

    def servoStop(self, a: float = 10.0) -> bool:
        self._printer.line(self._arm, f"servoStop a={a:.3f}")
        return True

    def stopL(self, a: float = 10.0, asynchronous: bool = False) -> None:
        self._printer.line(self._arm, f"stopL a={a:.3f}")

    def stopScript(self) -> None:
        self._printer.line(self._arm, "stopScript")

    def disconnect(self) -> None:
        """No connection to close."""


class KinematicReceive:
    """An RTDEReceiveInterface whose arm is exactly where the last command sent it."""

    def __init__(self, control: PrintingControl) -> None:
        self._control = control

    def isConnected(self) -> bool:
        return True

    def isProtectiveStopped(self) -> bool:
        return False

    def isEmergencyStopped(self) -> bool:
        return False

    def getActualTCPPose(self) -> list[float]:
        return list(self._control.target)

    def getActualTCPForce(self) -> list[float]:
        """No force is read: nothing here touches anything, and on a twin a press ends where
        the twin's drive stops on the object (``ArmDriver.finish_where_stopped``)."""
        return [0.0] * 6

    def disconnect(self) -> None:
        """No connection to close."""


class TwinReceive(KinematicReceive):
    """An RTDEReceiveInterface reading the twin backend's arm, in the arm's base frame."""

    def __init__(self, control: PrintingControl, twin: Backend, config: ArmConfig) -> None:
        super().__init__(control)
        self._twin = twin
        self._config = config

    def getActualTCPPose(self) -> list[float]:
        return list(pose4_to_tcp(self._twin.pose(self._config.arm), self._config.T_box_base))


class PrintingIO:
    """An RTDEIOInterface for the dry run: digital outputs are printed by the gripper."""

    def disconnect(self) -> None:
        """No connection to close."""


class DryRunGripper:
    """Prints the configured gripper's command lines; finishes with the twin's gripper, or
    ``actuation_time_s`` later when there is no twin (closing then counts as holding)."""

    def __init__(self, config: GripperConfig, arm: Arm, printer: CommandPrinter, twin: Backend | None) -> None:
        self._config = config
        self._arm = arm
        self._printer = printer
        self._twin = twin
        self._close = False
        self._done_at = 0.0
        self._prefix = "robotiq" if config.kind == "robotiq" else "io"

    def start(self, close: bool, now: float) -> None:
        for line in gripper_commands(self._config, close):
            self._printer.line(self._arm, f"{self._prefix} {line}")
        self._close = close
        self._done_at = now + self._config.actuation_time_s
        if self._twin is not None:
            self._twin.start_gripper(self._arm, close)

    def poll(self, now: float) -> GripperResult | None:
        if self._twin is None:
            return GripperResult(holding=self._close) if now >= self._done_at else None
        status = self._twin.command_status(self._arm)
        if status.state is CommandState.RUNNING:
            return None
        return GripperResult(holding=self._twin.holding(self._arm), failure=status.reason if status.state is CommandState.FAILED else "")

    def stop(self) -> None:
        if self._config.kind == "robotiq":
            self._printer.line(self._arm, f"{self._prefix} SET GTO 0")
        if self._twin is not None:
            self._twin.halt(self._arm)

    def disconnect(self) -> None:
        """No connection to close."""


def dry_run_interfaces(config: ArmConfig, printer: CommandPrinter, twin: Backend | None) -> RobotInterfaces:
    """Printing control, and a receive side that follows the twin or the commands themselves."""
    start = twin.pose(config.arm) if twin is not None else config.home
    control = PrintingControl(config.arm, printer, pose4_to_tcp(start, config.T_box_base))
    receive = TwinReceive(control, twin, config) if twin is not None else KinematicReceive(control)
    return RobotInterfaces(control=control, receive=receive, io=PrintingIO())
