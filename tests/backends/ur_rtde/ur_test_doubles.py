"""Test doubles of ur_rtde's interfaces (tests only): they record every call and move the TCP.

``FakeRTDEControl`` records each call as ``(name, args)`` and keeps the commanded target;
``FakeRTDEReceive`` reports that target as the measured TCP pose (an arm that tracks
perfectly), unless a test stops it (protective stop) or cuts it (disconnect), and a TCP force
that a test may set as a function of that pose (a surface to press on).
``FakeRobotiqServer`` is a loopback TCP server that answers the Robotiq URCap protocol.
"""

from __future__ import annotations

import socket
import threading
from pathlib import Path

import numpy as np

from leobt.arms import Arm
from leobt.backends.base import CommandState
from leobt.backends.ur_rtde.interfaces import RobotInterfaces
from leobt.perception.frame import DepthFrame

EXAMPLE = Path(__file__).resolve().parents[3] / "docs" / "examples" / "calibration.yaml"


class FakeAsyncStatus:
    def __init__(self, running: bool) -> None:
        self._running = running

    def isAsyncOperationRunning(self) -> bool:
        return self._running


class FakeRTDEControl:
    """Test double of RTDEControlInterface."""

    def __init__(self, start_tcp: np.ndarray, path_cycles: int = 3) -> None:
        self.calls: list[tuple[str, tuple]] = []
        self.target = np.array(start_tcp, dtype=float)
        self.connected = True
        self.path_cycles = path_cycles  # polls of the async status a moveL path takes
        self._path: list | None = None

    def names(self) -> list[str]:
        return [name for name, _ in self.calls]

    def args(self, name: str) -> list[tuple]:
        return [args for call, args in self.calls if call == name]

    def _check(self) -> None:
        if not self.connected:
            raise RuntimeError("RTDE control interface is not connected")

    def isConnected(self) -> bool:
        return self.connected

    def initPeriod(self) -> int:
        self._check()
        return len(self.calls)

    def waitPeriod(self, start: int) -> None:
        self._check()

    def servoL(self, pose, speed, acceleration, time, lookahead_time, gain) -> bool:
        self._check()
        self.calls.append(("servoL", (list(pose), speed, acceleration, time, lookahead_time, gain)))
        self.target = np.array(pose, dtype=float)
        return True

    def moveL(self, path, asynchronous=False) -> bool:
        self._check()
        self.calls.append(("moveL", ([list(p) for p in path], asynchronous)))
        self._path = [list(p) for p in path]
        self._remaining = self.path_cycles
        return True

    def advance_path(self) -> None:
        """One control period of a moveL path: it arrives after ``path_cycles`` of them."""
        if self._path is None:
            return
        self._remaining -= 1
        if self._remaining <= 0:
            self.target = np.array(self._path[-1][:6])
            self._path = None

    def getAsyncOperationProgressEx(self) -> FakeAsyncStatus:
        return FakeAsyncStatus(self._path is not None)

    def servoStop(self, a=10.0) -> bool:
        self._check()
        self.calls.append(("servoStop", (a,)))
        return True

    def stopL(self, a=10.0, asynchronous=False) -> None:
        self._check()
        self.calls.append(("stopL", (a,)))
        self._path = None

    def stopScript(self) -> None:
        self._check()
        self.calls.append(("stopScript", ()))

    def disconnect(self) -> None:
        self.calls.append(("disconnect", ()))
        self.connected = False


class FakeRTDEReceive:
    """Test double of RTDEReceiveInterface: the measured TCP is the control's target (a moveL
    path advances by one control period per read)."""

    def __init__(self, control: FakeRTDEControl) -> None:
        self.control = control
        self.protective_stop = False
        self.connected = True
        self.raise_on_read = False
        self.force_at = lambda tcp: [0.0] * 6  # the TCP force (base frame) the arm reads at a TCP pose

    def isConnected(self) -> bool:
        return self.connected

    def isProtectiveStopped(self) -> bool:
        return self.protective_stop

    def isEmergencyStopped(self) -> bool:
        return False

    def getActualTCPPose(self) -> list[float]:
        if self.raise_on_read:
            raise RuntimeError("RTDE receive: connection reset by peer")
        self.control.advance_path()
        return list(self.control.target)

    def getActualTCPForce(self) -> list[float]:
        return list(self.force_at(self.control.target))

    def disconnect(self) -> None:
        self.connected = False


class FakeRTDEIO:
    """Test double of RTDEIOInterface."""

    def __init__(self) -> None:
        self.outputs: list[tuple[int, bool]] = []

    def setStandardDigitalOut(self, output: int, level: bool) -> bool:
        self.outputs.append((output, level))
        return True

    def disconnect(self) -> None:
        """Nothing to close."""


class FakeCell:
    """A connect factory handing out test doubles, one set per arm, kept for inspection."""

    def __init__(self, start_tcp: dict, path_cycles: int = 3) -> None:
        self.start_tcp = start_tcp
        self.path_cycles = path_cycles
        self.arms: dict = {}
        self.frequencies: list[float] = []

    def __call__(self, config, frequency_hz: float) -> RobotInterfaces:
        control = FakeRTDEControl(self.start_tcp[config.arm], self.path_cycles)
        interfaces = RobotInterfaces(control=control, receive=FakeRTDEReceive(control), io=FakeRTDEIO())
        self.arms[config.arm] = interfaces
        self.frequencies.append(frequency_hz)
        return interfaces


class FakeRobotiqServer:
    """A loopback TCP server speaking the Robotiq URCap protocol (tests only).

    ``object_at`` is the position at which closing jaws meet an object (None: nothing to
    catch); ``silent`` makes it read commands and never answer.
    """

    def __init__(self, object_at: int | None = 200, silent: bool = False) -> None:
        self.lines: list[str] = []
        self.object_at = object_at
        self.silent = silent
        self.registers = {"ACT": 0, "STA": 0, "GTO": 0, "PRE": 0, "POS": 0, "OBJ": 3, "SPE": 0, "FOR": 0}
        self._server = socket.create_server(("127.0.0.1", 0))
        self._server.settimeout(0.1)
        self._stopping = False
        self.port = self._server.getsockname()[1]
        self._thread = threading.Thread(target=self._serve, daemon=True)
        self._thread.start()

    def _answer(self, line: str) -> str:
        words = line.split()
        if words[0] == "GET":
            return f"{words[1]} {self.registers[words[1]]}"
        name, value = words[1], int(words[2])
        self.registers[name] = value
        if name == "ACT" and value == 1:
            self.registers["STA"] = 3
        if name == "GTO" and value == 1:
            target = self.registers["POS"]
            self.registers["PRE"] = target
            caught = self.object_at is not None and target > self.object_at
            self.registers["OBJ"] = 2 if caught else 3
        return "ack"

    def _serve(self) -> None:
        while True:
            try:
                connection, _ = self._server.accept()
                break
            except TimeoutError:
                if self._stopping:
                    return
            except OSError:
                return
        connection.settimeout(5.0)
        with connection, connection.makefile("rb") as lines:
            for raw in lines:
                line = raw.decode("ascii").strip()
                self.lines.append(line)
                if not self.silent:
                    connection.sendall((self._answer(line) + "\n").encode("ascii"))

    def close(self) -> None:
        self._stopping = True
        self._thread.join(timeout=5.0)
        self._server.close()


class FakeCamera:
    """Test double of the RealSense: a flat table seen from 1.1 m."""

    def capture(self) -> DepthFrame:
        K = np.array([[50.0, 0.0, 32.0], [0.0, 50.0, 24.0], [0.0, 0.0, 1.0]])
        T = np.eye(4)
        T[:3, :3] = np.diag([1.0, -1.0, -1.0])
        T[2, 3] = 1.1
        return DepthFrame(np.full((48, 64), 1.1), K, T)

    def close(self) -> None:
        """Nothing to close."""


def run_until_done(backend, arms=(Arm.LEFT,), max_steps=5000) -> None:
    """Step the backend until none of the arms' commands is running."""
    for _ in range(max_steps):
        if all(backend.command_status(arm).state is not CommandState.RUNNING for arm in arms):
            return
        backend.step()
    raise AssertionError("commands still running")
