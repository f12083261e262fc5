"""The loop's two tests: nothing outside the box (the planner stops), e has converged to e*."""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

from py_trees.common import Access, Status

from leobt.behaviors.base import Leaf
from leobt.errors import LeobtError
from leobt.geometry.shape_difference import ideal_shape_difference


class NothingOutsideBox(Leaf):
    """SUCCESS when the latest perception sees no more than ``max_outside_m`` of object outside."""

    KEYS: ClassVar[Mapping[str, Access]] = {"/perception": Access.READ}

    def __init__(self, *, name: str, max_outside_m: float, remap: Mapping[str, str] | None = None) -> None:
        super().__init__(name=name, remap=remap)
        self.max_outside_m = max_outside_m

    def update(self) -> Status:
        try:
            perception = self.read("/perception")
        except LeobtError as error:
            return self.fail(str(error))
        outside = perception.outside_length_m
        if outside <= self.max_outside_m:
            return self.succeed(f"nothing outside the box ({outside * 1e3:.0f} mm of skeleton)")
        return self.fail(f"{outside * 1e3:.0f} mm of the object still outside the box")


class EConverged(Leaf):
    """SUCCESS when the latest shape difference e is within ``tolerance``·e* of e* (d_O/2 for a
    round section; geometry.shape_difference.ideal_shape_difference)."""

    KEYS: ClassVar[Mapping[str, Access]] = {"/history": Access.READ}

    def __init__(self, *, name: str, tolerance: float, remap: Mapping[str, str] | None = None) -> None:
        super().__init__(name=name, remap=remap)
        self.tolerance = tolerance

    def update(self) -> Status:
        try:
            history = self.read("/history")
        except LeobtError as error:
            return self.fail(str(error))
        if not history:
            return self.fail("no shape difference measured yet")
        assert self.context is not None
        e = float(history[-1].e)
        e_star = ideal_shape_difference(self.context.scenario.leo.section)
        verdict = f"e = {e * 1e3:.1f} mm, e* = {e_star * 1e3:.1f} mm (tolerance {self.tolerance:.0%})"
        if abs(e - e_star) <= self.tolerance * e_star:
            return self.succeed(f"converged: {verdict}")
        return self.fail(f"not converged: {verdict}")


class PlacesObjectEnd(Leaf):
    """SUCCESS when this cycle's p^L is the object's end (/refs.is_end): the last cycle."""

    KEYS: ClassVar[Mapping[str, Access]] = {"/refs": Access.READ}

    def update(self) -> Status:
        refs = self.read_optional("/refs")
        if refs is None:
            return self.fail("no reference points planned yet")
        if refs.is_end:
            return self.succeed(f"this cycle places the object's end at p*_{refs.k + 1}")
        return self.fail(f"p^L = p*_{refs.k + 1} is not the object's end")
