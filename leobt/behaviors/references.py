"""The reference point generator as a node: p^L, p^G, p^F for this cycle's active arm."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import ClassVar

import numpy as np
from py_trees.common import Access, Status

from leobt.behaviors.base import Leaf
from leobt.errors import LeobtError
from leobt.geometry.reference_points import ReferenceParameters, fixing_from_held, reference_points


class PlanReferences(Leaf):
    """/refs from the hybrid /model (P*, its split s and P^O), the /active arm and the last
    cycle's /refs (each cycle's p^L advances from the previous one). Planned again within the
    same /cycle (a grasp retried after a new look), p^L advances from the same earlier cycle's
    p^L, not from the one this cycle planned first."""

    KEYS: ClassVar[Mapping[str, Access]] = {
        "/model": Access.READ,
        "/active": Access.READ,
        "/cycle": Access.READ,
        "/refs": Access.WRITE,
    }

    def __init__(
        self,
        *,
        name: str,
        placing_offset_m: float,
        fixing_distance_m: float,
        min_advance_m: float,
        wall_clearance_m: float,
        end_margin_m: float,
        finger_thickness_m: float,
        jaw_length_m: float,
        fixing_reach_m: float,
        jaw_spare_m: float,
        clear_packed_turns: bool,
        overbend_end: bool,
        remap: Mapping[str, str] | None = None,
    ) -> None:
        super().__init__(name=name, remap=remap)
        self.parameters = ReferenceParameters(
            delta_l_m=placing_offset_m, delta_f_m=fixing_distance_m, min_advance_m=min_advance_m,
            wall_clearance_m=wall_clearance_m, end_margin_m=end_margin_m,
            finger_thickness_m=finger_thickness_m, jaw_length_m=jaw_length_m,
            fixing_reach_m=fixing_reach_m, jaw_spare_m=jaw_spare_m, clear_packed_turns=clear_packed_turns,
            overbend_end=overbend_end,
        )
        self._advanced_from: tuple[int, int | None] | None = None  # (cycle, the p^L index it advances from)

    def room_for_both(self) -> ReferenceParameters:
        """The parameters with δ_f at least two gripper radii: the paper's 100 mm is for 38 mm
        rods; NL-600's 127 mm jaws at p^L and the assistant's press 100 mm on met (their palms
        are 82 mm in radius). The poses at p^L and p^F, once inset from the walls, keep the
        two radii too."""
        assert self.context is not None, "setup() gives the node its context"
        radius = self.context.backend.gripper_size_m[0]
        return dataclasses.replace(self.parameters, delta_f_m=max(self.parameters.delta_f_m, 2 * radius),
                                   grippers_apart_m=2 * radius)

    def update(self) -> Status:
        try:
            model, active = self.read("/model"), self.read("/active")
            previous_k = self._previous_k(self.read_optional("/cycle"))
            refs = reference_points(model.template, model.s, model.skeleton, active, self.room_for_both(), previous_k)
        except (LeobtError, ValueError) as error:
            return self.fail(f"reference points: {error}")
        self.write("/refs", refs)
        end = ", the object's end" if refs.is_end else ""
        return self.succeed(f"{active.value}: p^L = p*_{refs.k + 1}{end}, p^F = p*_{refs.f + 1}, grasp at {refs.grasping}")

    def _previous_k(self, cycle: int | None) -> int | None:
        """The p^L index this cycle advances from: the last /refs, unless this /cycle already
        planned (then the one its first plan advanced from); a tree that counts no cycles
        always advances from the last /refs."""
        if cycle is not None and self._advanced_from is not None and self._advanced_from[0] == cycle:
            return self._advanced_from[1]
        previous = self.read_optional("/refs")
        previous_k = previous.k if previous is not None else None
        if cycle is not None:
            self._advanced_from = (int(cycle), previous_k)
        return previous_k


class FixAtHeld(Leaf):
    """/refs.fixing, when p^F lies ahead of p^L, moved with the active arm's jaws to where they
    really hold the object (``fixing_from_held``): run once the object is placed, before the
    assistant goes to p^F. On a stiff arm at p^L it changes nothing."""

    KEYS: ClassVar[Mapping[str, Access]] = {"/model": Access.READ, "/active": Access.READ, "/refs": Access.WRITE}

    def update(self) -> Status:
        assert self.context is not None, "setup() gives the node its context"
        refs = self.read_optional("/refs")
        if refs is None:
            return self.fail("no reference points planned yet")
        held = self.context.backend.pose(self.read("/active"))
        moved = fixing_from_held(refs, held, self.read("/model").template, ReferenceParameters())
        self.write("/refs", moved)
        shift = float(np.linalg.norm(moved.fixing.position[:2] - refs.fixing.position[:2]))
        return self.succeed(f"p^F at {moved.fixing}, {shift * 1e3:.1f} mm from the planned one")
