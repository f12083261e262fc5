"""The gripper primitives G = {Open, Close} (paper, section Action Primitives)."""

from __future__ import annotations

from collections.abc import Mapping

from leobt.arms import Arm
from leobt.behaviors.command import ArmCommand


class Gripper(ArmCommand):
    """Open or close one arm's gripper; SUCCESS once the backend reports it done."""

    def __init__(self, *, name: str, arm: str, close: bool, remap: Mapping[str, str] | None = None) -> None:
        super().__init__(name=name, arm=arm, remap=remap)
        self.close = close

    def start(self, arm: Arm) -> str:
        self.backend.start_gripper(arm, close=self.close)
        return f"{arm.value}: {'close' if self.close else 'open'} gripper"
