"""Where the assistant presses, and whether the active arm can come down at a reference beside it.

After a change of roles the assistant is the arm that placed the last p^L, and it fixes the
object there (change.yaml). When the next cycle places at the same point again (the end,
placed once and sprung back out, is placed a second time), the active arm's Approach to p^L
came straight down onto the assistant's gripper (PEF-972 in 314x232x80 on PyBullet, seed 0:
the carry ended on top of it, 164 mm up, and the assistant's next Hover lifted both).
``AssistantClearOf`` tells; place.yaml then moves the assistant's press to p^F first.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

import numpy as np
from py_trees.common import Access, Status

from leobt.arms import Arm
from leobt.backends.base import Backend
from leobt.behaviors.base import Leaf
from leobt.behaviors.motion import GRIPPER_CLEARANCE_M, TARGETS


LIFTED_MARGIN_M = 0.05
"""An assistant this close below z(t0) or higher is lifted clear of the object, not pressing it."""


def pressing_xy(backend: Backend, arm: Arm) -> np.ndarray | None:
    """The arm's xy while it presses in the box; None when it is up at z(t0), where Leave and
    Reset take it. Pressing on a rod that stands up, its tool point can stay above the rim
    (PEF-900 in 270x207x80: 89 mm, the rim at 80)."""
    pose, home = backend.pose(arm), backend.home_pose(arm)
    return pose.position[:2] if pose.z < home.z - LIFTED_MARGIN_M else None


def palms_apart_m(backend: Backend) -> float:
    """Two gripper body radii: closer than this to the other arm's tool point, the palms meet."""
    return 2 * backend.gripper_size_m[0]


def reach_m(backend: Backend) -> float:
    """How close to the other arm's tool point a gripper may not come on a path: the palms and a clearance."""
    return palms_apart_m(backend) + GRIPPER_CLEARANCE_M


class AssistantClearOf(Leaf):
    """SUCCESS when the assistant is lifted, or presses at least two gripper radii from the
    reference ``target`` (``place``: p^L), so the active arm can come straight down there (the
    palms do not meet); FAILURE naming how close it presses."""

    KEYS: ClassVar[Mapping[str, Access]] = {"/refs": Access.READ, "/assistant": Access.READ}

    def __init__(self, *, name: str, target: str, remap: Mapping[str, str] | None = None) -> None:
        super().__init__(name=name, remap=remap)
        self.target = target

    def update(self) -> Status:
        assert self.context is not None, "setup() gives the node its context"
        refs = self.read_optional("/refs")
        reference = getattr(refs, TARGETS[self.target], None) if refs is not None else None
        if reference is None:
            return self.fail(f"no {TARGETS[self.target]} pose planned yet")
        backend = self.context.backend
        pressing = pressing_xy(backend, self.read("/assistant"))
        if pressing is None:
            return self.succeed("the assistant is lifted clear of the object")
        distance = float(np.linalg.norm(pressing - reference.position[:2]))
        verdict = f"the assistant presses {distance * 1e3:.0f} mm from the {TARGETS[self.target]} pose"
        if distance >= palms_apart_m(backend):
            return self.succeed(verdict)
        return self.fail(f"{verdict} (the palms need {palms_apart_m(backend) * 1e3:.0f} mm)")
