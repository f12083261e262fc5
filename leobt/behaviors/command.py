"""Nodes that command an arm: start in initialise(), poll each tick, halt when preempted.

This is the paper's transition function T: RUNNING while the backend runs the command,
SUCCESS once it reports the command complete, FAILURE with its reason when it refused or
faulted. A node interrupted while RUNNING (new status INVALID) halts its arm, so a preempted
tree leaves no arm moving.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

from py_trees.common import Access, Status

from leobt.arms import Arm
from leobt.backends.base import Backend, CommandState
from leobt.behaviors.base import Leaf
from leobt.errors import LeobtError

ROLE_KEYS: Mapping[str, Access] = {"/active": Access.READ, "/assistant": Access.READ}


class ArmCommand(Leaf):
    """An arm command; subclasses implement :meth:`start`, which calls one backend method."""

    KEYS: ClassVar[Mapping[str, Access]] = ROLE_KEYS

    def __init__(self, *, name: str, arm: str, remap: Mapping[str, str] | None = None) -> None:
        super().__init__(name=name, remap=remap)
        self.role = arm
        self.commanded: Arm | None = None
        self.refusal = ""

    @property
    def backend(self) -> Backend:
        assert self.context is not None, "setup() gives the node its context"
        return self.context.backend

    def start(self, arm: Arm) -> str:
        """Start the command on ``arm``; returns what was started, for the log."""
        raise NotImplementedError

    def initialise(self) -> None:
        self.commanded, self.refusal = None, ""
        try:
            arm = self.arm(self.role)
            started = self.start(arm)
        except LeobtError as error:  # an unreachable pose, a missing input: explained, not raised
            self.refusal = str(error)
            return
        self.commanded = arm
        self.feedback_message = started
        if self.context is not None:
            self.context.emit(self.name, started)

    def update(self) -> Status:
        if self.commanded is None:
            return self.fail(self.refusal)
        status = self.backend.command_status(self.commanded)
        if status.state is CommandState.RUNNING:
            return Status.RUNNING
        if status.state is CommandState.SUCCEEDED:
            return self.succeed(f"{self.commanded.value}: {status.reason or 'done'}")
        if status.state is CommandState.FAILED:
            return self.fail(f"{self.commanded.value}: {status.reason or 'the backend reports a failure'}")
        return self.fail(f"{self.commanded.value}: the backend has no command running (state {status.state.value})")

    def terminate(self, new_status: Status) -> None:
        if new_status is Status.INVALID and self.status is Status.RUNNING and self.commanded is not None:
            self.backend.halt(self.commanded)
            self.feedback_message = f"{self.commanded.value}: halted (preempted)"
            if self.context is not None:
                self.context.emit(self.name, self.feedback_message)
