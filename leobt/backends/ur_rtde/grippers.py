"""Gripper drivers: a Robotiq 2F over its URCap socket, and a fixture on one digital output.

The Robotiq URCap listens on the controller (port 63352) for ASCII lines: ``SET ACT 1``
activates, ``SET SPE n`` / ``SET FOR n`` / ``SET POS n`` (0–255) set speed, force and the
requested position, ``SET GTO 1`` goes there; each SET is answered ``ack``. ``GET VAR`` is
answered ``VAR n``: ``STA`` 3 once activated, ``PRE`` the position request it is working on,
``OBJ`` 0 while moving, 1 or 2 when an object stopped the jaws (opening, closing), 3 at the
requested position. A move is finished when PRE echoes the request and OBJ is not 0.
"""

from __future__ import annotations

import socket
import time
from dataclasses import dataclass
from typing import Any, Protocol

from leobt.backends.ur_rtde.calibration import GripperConfig
from leobt.errors import LeobtError

OBJECT_CAUGHT_CLOSING = 2
"""Robotiq OBJ: the jaws stopped on an object while closing."""


class GripperError(LeobtError):
    """A gripper that does not answer or refuses a command."""


@dataclass(frozen=True)
class GripperResult:
    """A finished gripper command: whether the gripper now holds the object, or why it failed."""

    holding: bool
    failure: str = ""


class Gripper(Protocol):
    def start(self, close: bool, now: float) -> None: ...

    def poll(self, now: float) -> GripperResult | None: ...

    def stop(self) -> None: ...

    def disconnect(self) -> None: ...


def gripper_commands(config: GripperConfig, close: bool) -> list[str]:
    """The command lines a gripper is sent to close or open (also what a dry run prints)."""
    if config.kind == "digital_output":
        level = config.close_level if close else not config.close_level
        return [f"setStandardDigitalOut {config.output} {level}"]
    position = config.close_position if close else config.open_position
    return [f"SET SPE {config.speed}", f"SET FOR {config.force}", f"SET POS {position}", "SET GTO 1"]


class RobotiqGripper:
    """A Robotiq 2F-85/140 through the URCap's socket; activated when connected."""

    def __init__(self, config: GripperConfig, where: str, *, timeout_s: float = 2.0, poll_period_s: float = 0.05) -> None:
        self._config = config
        self._where = f"Robotiq gripper of the {where} arm ({config.host}:{config.port})"
        self._poll_period_s = poll_period_s
        self._next_poll = 0.0
        self._close = False
        try:
            self._socket = socket.create_connection((config.host, config.port), timeout=timeout_s)
        except OSError as error:
            raise GripperError(f"cannot reach the {self._where}: {error} (is the Robotiq URCap installed?)") from None
        self._lines = self._socket.makefile("rb")
        try:
            self._activate(timeout_s)
        except GripperError:
            self.disconnect()
            raise

    def _request(self, line: str) -> str:
        try:
            self._socket.sendall(line.encode("ascii") + b"\n")
            answer = self._lines.readline()
        except OSError as error:
            raise GripperError(f"lost the {self._where}: {error}") from None
        if not answer:
            raise GripperError(f"lost the {self._where}: the connection was closed")
        return answer.decode("ascii", "replace").strip()

    def _send(self, line: str) -> None:
        answer = self._request(line)
        if answer != "ack":
            raise GripperError(f"the {self._where} answered {answer!r} to {line!r}")

    def _get(self, name: str) -> int:
        answer = self._request(f"GET {name}")
        key, _, value = answer.partition(" ")
        if key != name or not value.strip().isdigit():
            raise GripperError(f"the {self._where} answered {answer!r} to 'GET {name}'")
        return int(value)

    def _activate(self, timeout_s: float) -> None:
        if self._get("STA") == 3:
            return
        self._send("SET ACT 1")
        deadline = time.monotonic() + timeout_s
        while self._get("STA") != 3:
            if time.monotonic() > deadline:
                raise GripperError(f"the {self._where} did not finish activating within {timeout_s:.1f} s")
            time.sleep(self._poll_period_s)

    def start(self, close: bool, now: float) -> None:
        """Send speed, force, position and go."""
        self._close = close
        for line in gripper_commands(self._config, close):
            self._send(line)
        self._next_poll = now

    def poll(self, now: float) -> GripperResult | None:
        """The result once the jaws stopped, None while moving (asked at most every poll period)."""
        if now < self._next_poll:
            return None
        self._next_poll = now + self._poll_period_s
        target = self._config.close_position if self._close else self._config.open_position
        if self._get("PRE") != target:
            return None
        status = self._get("OBJ")
        if status == 0:
            return None
        if not self._close:
            return GripperResult(holding=False)
        return GripperResult(holding=status == OBJECT_CAUGHT_CLOSING or self._config.holding == "closed")

    def stop(self) -> None:
        """Stop the jaws where they are."""
        self._send("SET GTO 0")

    def disconnect(self) -> None:
        self._lines.close()
        self._socket.close()


class DigitalOutputGripper:
    """A fixture (a valve, a solenoid) switched by one standard digital output; no feedback."""

    def __init__(self, config: GripperConfig, io: Any, where: str) -> None:
        self._config = config
        self._io = io
        self._where = where
        self._done_at = 0.0
        self._close = False

    def start(self, close: bool, now: float) -> None:
        """Switch the output; the jaws are taken to have moved ``actuation_time_s`` later."""
        level = self._config.close_level if close else not self._config.close_level
        if not self._io.setStandardDigitalOut(self._config.output, level):
            raise GripperError(f"the {self._where} arm's controller refused to set digital output {self._config.output}")
        self._close = close
        self._done_at = now + self._config.actuation_time_s

    def poll(self, now: float) -> GripperResult | None:
        if now < self._done_at:
            return None
        return GripperResult(holding=self._close)

    def stop(self) -> None:
        """A switched output has no motion left to stop."""

    def disconnect(self) -> None:
        """The output belongs to the RTDE IO interface, closed with the arm."""
