"""The gripper primitives G = {Open, Close} (paper, section Action Primitives).

Close is used two ways in the paper: to grasp the object (the active arm, in "grasp") and to
press with a closed gripper (the assistant's Hover, Approach and Fix). A backend closes the
gripper either way and reports through ``holding()`` whether it caught the object; a Close
with ``hold`` set is a grasp, and fails when the jaws closed on nothing.
"""

from __future__ import annotations

from collections.abc import Mapping

from py_trees.common import Status

from leobt.arms import Arm
from leobt.behaviors.command import ArmCommand


class Gripper(ArmCommand):
    """Open or close one arm's gripper; SUCCESS once the backend reports it done."""

    def __init__(
        self, *, name: str, arm: str, close: bool, hold: bool = False, remap: Mapping[str, str] | None = None
    ) -> None:
        super().__init__(name=name, arm=arm, remap=remap)
        self.close = close
        self.hold = hold and close

    def start(self, arm: Arm) -> str:
        self.backend.start_gripper(arm, close=self.close)
        return f"{arm.value}: {'grasp' if self.hold else 'close' if self.close else 'open'} gripper"

    def update(self) -> Status:
        status = super().update()
        if status is Status.SUCCESS and self.hold and not self.backend.holding(self.commanded):
            where = self.backend.pose(self.commanded)
            return self.fail(f"{self.commanded.value}: gripper closed on nothing at {where}")
        return status
