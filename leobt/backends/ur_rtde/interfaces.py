"""The three ur_rtde interfaces of one arm, and the lazy connection that creates them.

The backend is given a ``connect`` factory, ``connect(arm_config, frequency_hz)`` →
:class:`RobotInterfaces`; the default one imports ur_rtde only when called, so leobt imports
without the ``robot`` extra and tests can pass test doubles instead.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

from leobt.backends.registry import BackendError
from leobt.backends.ur_rtde.calibration import ArmConfig


@dataclass
class RobotInterfaces:
    """RTDEControlInterface, RTDEReceiveInterface and RTDEIOInterface of one controller."""

    control: Any
    receive: Any
    io: Any


class Connect(Protocol):
    def __call__(self, arm: ArmConfig, frequency_hz: float) -> RobotInterfaces: ...


def connect_ur_rtde(arm: ArmConfig, frequency_hz: float) -> RobotInterfaces:
    """Open the RTDE control, receive and IO interfaces of one controller at ``frequency_hz``."""
    try:
        import rtde_control
        import rtde_io
        import rtde_receive
    except ImportError:
        raise BackendError(
            "the ur_rtde backend needs the ur_rtde package: pip install 'leobt[robot]'"
        ) from None
    try:
        receive = rtde_receive.RTDEReceiveInterface(arm.host, frequency_hz)
        control = rtde_control.RTDEControlInterface(arm.host, frequency_hz)
        io = rtde_io.RTDEIOInterface(arm.host)
    except RuntimeError as error:
        raise BackendError(
            f"cannot connect to the {arm.arm.value} arm at {arm.host}: {error} "
            f"(is it on the network, powered, and on e-Series in remote control mode?)"
        ) from None
    return RobotInterfaces(control=control, receive=receive, io=io)
