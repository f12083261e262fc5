"""The base of leobt's leaf nodes: declared blackboard keys (remappable) and the run context."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, ClassVar

import py_trees
from py_trees.common import Access, Status

from leobt.arms import Arm
from leobt.behaviors.context import RunContext, context_from
from leobt.errors import LeobtError


class InputError(LeobtError):
    """A node's input is missing from the blackboard or has the wrong kind of value."""


class Leaf(py_trees.behaviour.Behaviour):
    """A leaf with blackboard ``KEYS`` ({key: READ or WRITE}) that a tree may remap.

    ``remap`` maps a declared key to the key really used (``{"/active": "/left_role"}``).
    A failure's reason goes into ``feedback_message``; :meth:`fail` sets both at once.
    """

    KEYS: ClassVar[Mapping[str, Access]] = {}

    def __init__(self, *, name: str, remap: Mapping[str, str] | None = None) -> None:
        super().__init__(name=name)
        remap = dict(remap or {})
        self.board = self.attach_blackboard_client(name=name)
        for key, access in self.KEYS.items():
            self.board.register_key(key=key, access=access, remap_to=remap.get(key, key))
        self.remapped = {key: remap.get(key, key) for key in self.KEYS}
        self.context: RunContext | None = None

    def setup(self, **kwargs: Any) -> None:
        self.context = context_from(kwargs, self.name)

    def read(self, key: str) -> Any:
        """A blackboard value; a missing one is an InputError naming the (remapped) key."""
        if not self.board.exists(key):
            raise InputError(f"blackboard key {self.remapped[key]} is not set")
        return self.board.get(key)

    def read_optional(self, key: str, default: Any = None) -> Any:
        return self.board.get(key) if self.board.exists(key) else default

    def write(self, key: str, value: Any) -> None:
        self.board.set(key, value, overwrite=True)

    def fail(self, reason: str) -> Status:
        self.feedback_message = reason
        return Status.FAILURE

    def succeed(self, message: str) -> Status:
        self.feedback_message = message
        return Status.SUCCESS

    def arm(self, role: str) -> Arm:
        """The arm a role names: ``left``/``right``, or ``active``/``assistant`` from the blackboard."""
        if role in ("left", "right"):
            return Arm(role)
        value = self.read(f"/{role}")
        if not isinstance(value, Arm):
            raise InputError(f"blackboard key {self.remapped['/' + role]} holds {value!r}, not an arm")
        return value
