"""The roles R = {r, r̄}: choosing the active arm (nearer to P^O), comparing and swapping roles."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

from py_trees.common import Access, Status

from leobt.arms import Arm
from leobt.behaviors.base import Leaf
from leobt.errors import LeobtError
from leobt.geometry.reference_points import nearest_arm


class ChooseActiveArm(Leaf):
    """r: the arm nearer to the object's part outside the box, written to /nearest.

    On the first call (no /active yet) it also gives the roles: /active = r, /assistant = r̄.
    With nothing left outside the box, /nearest is the current active arm (no change needed).
    """

    KEYS: ClassVar[Mapping[str, Access]] = {
        "/perception": Access.READ,
        "/nearest": Access.WRITE,
        "/active": Access.WRITE,
        "/assistant": Access.WRITE,
    }

    def update(self) -> Status:
        try:
            perception = self.read("/perception")
        except LeobtError as error:
            return self.fail(str(error))
        active = self.read_optional("/active")
        skeleton = perception.skeleton
        if len(skeleton) == 0:
            if active is None:
                return self.fail("no object outside the box to choose an active arm for")
            self.write("/nearest", active)
            return self.succeed(f"nothing outside the box: {active.value} stays active")
        assert self.context is not None
        bases = {arm: self.context.backend.base_xy(arm) for arm in Arm}
        nearest = nearest_arm(skeleton, bases)
        self.write("/nearest", nearest)
        if active is None:
            self.write("/active", nearest)
            self.write("/assistant", nearest.other)
            return self.succeed(f"active arm: {nearest.value} (nearer to P^O)")
        return self.succeed(f"nearer to P^O: {nearest.value}")


class ActiveIsNearest(Leaf):
    """Condition: the active arm is the one nearer to P^O (no change of roles needed)."""

    KEYS: ClassVar[Mapping[str, Access]] = {"/active": Access.READ, "/nearest": Access.READ}

    def update(self) -> Status:
        try:
            active, nearest = self.read("/active"), self.read("/nearest")
        except LeobtError as error:
            return self.fail(str(error))
        if active == nearest:
            return self.succeed(f"{active.value} is active and nearer to P^O")
        return self.fail(f"{nearest.value} is nearer to P^O but {active.value} is active")


class SwapRoles(Leaf):
    """r ↔ r̄: the assistant becomes the active arm and the active arm the assistant."""

    KEYS: ClassVar[Mapping[str, Access]] = {"/active": Access.WRITE, "/assistant": Access.WRITE}

    def update(self) -> Status:
        try:
            active, assistant = self.read("/active"), self.read("/assistant")
        except LeobtError as error:
            return self.fail(str(error))
        self.write("/active", assistant)
        self.write("/assistant", active)
        return self.succeed(f"active arm: {assistant.value}, assistant: {active.value}")
