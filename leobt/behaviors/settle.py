"""A last press before the final look: push down where the packed object stands raised.

When nothing is left outside, the paper's planner stops and e should have converged to e*.
An elastic rod carried round a box end can instead rest with its bend propped up a wall, or a
loop lifted off the floor, and e stays high (PUF-558 in 270x207x80 on MuJoCo: e 31 mm against
e* = 15). ObjectLiesFlat checks the last observation; PlanPress places the press x* above the
most raised place, at the layer's height (the centre line's z on the template), with the closed
jaws across the template there; the tree then runs the paper's Fix there with a free arm.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import ClassVar

import numpy as np
from py_trees.common import Access, Status

from leobt.behaviors.base import Leaf
from leobt.behaviors.room import palms_apart_m, pressing_xy, reach_m
from leobt.geometry.frames import frame_yaw, template_frames
from leobt.geometry.pose import Pose4
from leobt.geometry.raised import CREST_REACH, RAISED_CELL_M, RaisedPlace, most_raised
from leobt.geometry.reference_points import ReferenceParameters, gripper_yaw_across, inset_from_walls
from leobt.geometry.template import Template


class _RaisedLeaf(Leaf):
    """Reads the last observation's packed points P and the template; what lies where the
    assistant still presses is left out (the object rises from under a press, and a second
    gripper cannot press there: PEF-600's press went into the assistant's palm). An assistant
    lifted to z(t0) presses nothing, and nothing is left out: a footprint round its home over
    the −x end hid a tail standing up there from the look after both arms had left."""

    KEYS: ClassVar[Mapping[str, Access]] = {"/perception": Access.READ, "/model": Access.READ, "/assistant": Access.READ}

    def raised(self, points: np.ndarray | None = None) -> RaisedPlace | None:
        """The most raised place of ``points`` (by default the packed points the assistant does not press)."""
        assert self.context is not None, "setup() gives the node its context"
        points = self.unpressed_points() if points is None else points
        return most_raised(points, self.read("/model").template.points, self.context.scenario.leo.width_m)

    def unpressed_points(self) -> np.ndarray:
        """P (n, 3) less what lies within the assistant's reach while it presses in the box."""
        assert self.context is not None, "setup() gives the node its context"
        points = np.asarray(self.read("/perception").inside_points, dtype=float).reshape(-1, 3)
        pressing = self.assistant_pressing_xy()
        if pressing is None:
            return points
        return points[np.linalg.norm(points[:, :2] - pressing, axis=1) > reach_m(self.context.backend)]

    def assistant_pressing_xy(self) -> np.ndarray | None:
        """The assistant's xy while it presses in the box; None when it is lifted (room.pressing_xy)."""
        assert self.context is not None, "setup() gives the node its context"
        return pressing_xy(self.context.backend, self.read("/assistant"))


class ObjectLiesFlat(_RaisedLeaf):
    """SUCCESS when no part of the packed object stands more than ``tolerance_m`` above its layer."""

    def __init__(self, *, name: str, tolerance_m: float, remap: Mapping[str, str] | None = None) -> None:
        super().__init__(name=name, remap=remap)
        self.tolerance_m = tolerance_m

    def update(self) -> Status:
        place = self.raised()
        if place is None or place.excess_m <= self.tolerance_m:
            height = 0.0 if place is None else place.excess_m
            return self.succeed(f"the packed object lies flat: at most {height * 1e3:.1f} mm above its layer")
        return self.fail(f"the packed object stands {place.excess_m * 1e3:.1f} mm above its layer at "
                         f"[{place.xy[0] * 1e3:.1f}, {place.xy[1] * 1e3:.1f}] mm")


class PlanPress(_RaisedLeaf):
    """/refs.pressing: x* above the most raised place of the packed object, at its layer's
    height, the closed jaws across the template, inset from the walls as p^F is. A place whose
    inset press would come down less than two gripper radii from the assistant gives way to the
    next most raised one (PEF-900 in 270x207x80 on MuJoCo: a place 87 mm from the assistant,
    inset from the −x wall, put the press 62 mm from it, and the palms, 47 mm in radius, met).
    The raised places themselves are taken beyond the reach that also keeps a path's clearance;
    a press that comes straight down needs only the radii (SCF-830 in 314x232x80: 107 mm).
    A place on a rod's crest (geometry.raised) is pressed there only if, inset from the walls,
    that press still lies more than d_O/4 from the cell's (PUF-700 in 300x220x80: the inset
    took them within 1.7 mm, and the press moved by that much pushed the object out)."""

    KEYS: ClassVar[Mapping[str, Access]] = {**_RaisedLeaf.KEYS, "/refs": Access.WRITE}

    def update(self) -> Status:
        assert self.context is not None, "setup() gives the node its context"
        refs = self.read_optional("/refs")
        if refs is None:
            return self.fail("nothing to press: no reference points planned yet")
        template = self.read("/model").template
        points = self.unpressed_points()
        pressing = self.assistant_pressing_xy()
        while (place := self.raised(points)) is not None:
            pose = self._press_pose(place.xy, place.template_index, template)
            if not np.array_equal(place.xy, place.cell_xy):  # on the crest, unless inset the two presses come within d_O/4
                at_cell = self._press_pose(place.cell_xy, place.cell_index, template)
                if np.linalg.norm(at_cell.position[:2] - pose.position[:2]) <= CREST_REACH * self.context.scenario.leo.width_m:
                    pose = at_cell
            if pressing is None or np.linalg.norm(pose.position[:2] - pressing) > palms_apart_m(self.context.backend):
                self.write("/refs", dataclasses.replace(refs, pressing=pose))
                return self.succeed(f"press at {pose}: the object stands {place.excess_m * 1e3:.1f} mm above its layer there")
            # inset from a wall, the press would come down onto the assistant's palm: the next place
            points = points[np.linalg.norm(points[:, :2] - place.xy, axis=1) > np.sqrt(2) * RAISED_CELL_M]
        return self.fail("nothing to press: no packed points clear of the assistant")

    @staticmethod
    def _press_pose(xy: np.ndarray, index: int, template: Template) -> Pose4:
        """x* above ``xy`` at the layer's height, the closed jaws across the template at p*_index, inset from the walls."""
        heading = frame_yaw(template_frames(template.points)[min(index, template.count - 2)])
        yaw = gripper_yaw_across(heading)
        point = np.array([*xy, template.points[index, 2]])
        point = inset_from_walls(point, yaw, template, ReferenceParameters(), closed=True)
        return Pose4(point[0], point[1], point[2], yaw)
