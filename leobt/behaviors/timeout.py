"""Timeout on the backend's clock: simulated seconds in a simulator, real ones on the robots.

py_trees' own Timeout reads the wall clock, which means nothing when the tree drives a
simulator in lockstep (a slow simulation would time out, a fast one never).
"""

from __future__ import annotations

from typing import Any

import py_trees
from py_trees.common import Status

from leobt.behaviors.context import context_from


class Timeout(py_trees.decorators.Decorator):
    """FAILURE (halting the child) when the child is still RUNNING ``seconds`` after it started."""

    def __init__(self, *, name: str, child: py_trees.behaviour.Behaviour, seconds: float) -> None:
        super().__init__(name=name, child=child)
        self.seconds = seconds
        self.deadline = 0.0
        self.clock = None

    def setup(self, **kwargs: Any) -> None:
        self.clock = context_from(kwargs, self.name).backend.time

    def initialise(self) -> None:
        assert self.clock is not None, "setup() gives the node its clock"
        self.deadline = self.clock() + self.seconds
        self.feedback_message = ""

    def update(self) -> Status:
        assert self.clock is not None
        if self.decorated.status == Status.RUNNING and self.clock() >= self.deadline:
            self.decorated.stop(Status.INVALID)
            self.feedback_message = f"timed out after {self.seconds:g} s"
            return Status.FAILURE
        return self.decorated.status
