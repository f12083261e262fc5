"""Holding a relaxing foam still until it takes its set (leobt.backends.sim.relaxation).

A foam held bent relaxes part of its bending stress (the material's relaxing fraction f over
its relaxation time τ, leobt.catalog.Material); let go at once, it springs back by all of it.
PEF-972's last turn in 270x207x80 (radius 46.5 mm) sprang up and out over the rim when the
jaws opened 4 s after placing the end; held 3τ (30 s), it stayed on the floor. A material that
does not relax takes no set, so there is nothing to wait for.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import ClassVar

from py_trees.common import Access, Status

from leobt.behaviors.base import Leaf


class HoldForSet(Leaf):
    """RUNNING for ``time_constants``·τ of the object's material on the backend clock, then
    SUCCESS; SUCCESS at once for a material that does not relax. The arms keep what they hold."""

    KEYS: ClassVar[Mapping[str, Access]] = {}

    def __init__(self, *, name: str, time_constants: float, remap: Mapping[str, str] | None = None) -> None:
        super().__init__(name=name, remap=remap)
        self.time_constants = time_constants
        self.until_s: float | None = None

    def initialise(self) -> None:
        self.until_s = None

    def update(self) -> Status:
        assert self.context is not None, "setup() gives the node its context"
        material = self.context.scenario.leo.material
        if not material.relaxes:
            return self.succeed(f"{material.code} does not relax: nothing to hold for")
        clock = self.context.backend.time
        held_s = self.time_constants * material.relaxation_time_s
        if self.until_s is None:
            self.until_s = clock() + held_s
        if clock() < self.until_s - 1e-9:
            return Status.RUNNING
        relaxed = material.relaxing_fraction * (1 - math.exp(-self.time_constants))
        return self.succeed(f"held {held_s:.0f} s: {material.code}'s bending moment relaxed by {relaxed:.0%}")
