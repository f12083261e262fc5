"""Recover: try a child, and after each failure run a recovery before trying it again (the
pattern of Nav2's RecoveryNode; here a missed grasp clears the view and looks again)."""

from __future__ import annotations

from collections.abc import Iterator

import py_trees
from py_trees.common import Status

from leobt.behaviors.failure import failure_path


class Recover(py_trees.composites.Composite):
    """Children [attempt, recovery]. The attempt runs to completion: SUCCESS ends the node
    with SUCCESS; a FAILURE, while fewer than ``attempts`` tries have failed, runs the recovery
    to completion and then the attempt again. The node fails when the recovery fails (its
    reason) or when the attempt has failed ``attempts`` times (the last try's reason: the
    failed attempt stays FAILURE below the node, so a report follows it to the action that
    failed)."""

    def __init__(
        self, *, name: str, attempt: py_trees.behaviour.Behaviour, recovery: py_trees.behaviour.Behaviour, attempts: int
    ) -> None:
        super().__init__(name=name, children=[attempt, recovery])
        self.attempts = attempts
        self.failures = 0

    @property
    def attempt(self) -> py_trees.behaviour.Behaviour:
        return self.children[0]

    @property
    def recovery(self) -> py_trees.behaviour.Behaviour:
        return self.children[1]

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status != Status.RUNNING:
            for child in self.children:
                if child.status != Status.INVALID:
                    child.stop(Status.INVALID)
            self.failures = 0
            self.feedback_message = ""
            self.current_child = self.attempt
            self.initialise()
        if self.current_child is self.recovery:
            yield from self._tick_recovery()
            return
        yield from self.attempt.tick()
        if self.attempt.status == Status.RUNNING:
            self.status = Status.RUNNING
        elif self.attempt.status == Status.SUCCESS:
            self.feedback_message = f"succeeded on try {self.failures + 1} of {self.attempts}"
            self.stop(Status.SUCCESS)
        else:
            self.failures += 1
            why = _why(self.attempt)
            if self.failures >= self.attempts:
                self.feedback_message = f"failed {self.failures} of {self.attempts} tries: {why}"
                self.stop(Status.FAILURE)
            else:
                self.feedback_message = f"try {self.failures} failed, recovering: {why}"
                self.current_child = self.recovery
                self.status = Status.RUNNING
        yield self

    def _tick_recovery(self) -> Iterator[py_trees.behaviour.Behaviour]:
        yield from self.recovery.tick()
        if self.recovery.status == Status.RUNNING:
            self.status = Status.RUNNING
        elif self.recovery.status == Status.FAILURE:
            self.attempt.stop(Status.INVALID)  # the report follows the recovery's failure, not the try before it
            self.feedback_message = f"the recovery after try {self.failures} failed: {_why(self.recovery)}"
            self.stop(Status.FAILURE)
        else:
            self.attempt.stop(Status.INVALID)
            self.recovery.stop(Status.INVALID)
            self.current_child = self.attempt
            self.status = Status.RUNNING
        yield self


def _why(child: py_trees.behaviour.Behaviour) -> str:
    """The failed child's path down to the node that failed, and that node's message."""
    path, message = failure_path(child)
    return f"{'/'.join(path)}: {message}"
