"""Counting the planner's cycles, with a guard on how many a run may take."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

from py_trees.common import Access, Status

from leobt.behaviors.base import Leaf


class NextCycle(Leaf):
    """/cycle += 1; FAILURE once it would exceed ``max_cycles`` (a run that does not converge)."""

    KEYS: ClassVar[Mapping[str, Access]] = {"/cycle": Access.WRITE}

    def __init__(self, *, name: str, max_cycles: int, remap: Mapping[str, str] | None = None) -> None:
        super().__init__(name=name, remap=remap)
        self.max_cycles = max_cycles

    def update(self) -> Status:
        cycle = int(self.read_optional("/cycle", 0)) + 1
        if cycle > self.max_cycles:
            return self.fail(f"cycle {cycle} would exceed max_cycles = {self.max_cycles}: the object is still not packed")
        self.write("/cycle", cycle)
        return self.succeed(f"cycle {cycle} of at most {self.max_cycles}")
