"""The parallel gripper's shape: two fingers hanging under the tool point, closing across y.

The tool point (TCP) is the centre of the space between the fingers; the fingers reach
``reach_below_m`` under it and ``reach_above_m`` over it, are ``finger_length_m`` long along the
tool's x-axis (the object's tangent) and ``finger_thickness_m`` thick. They open wide enough
for the object with a margin on each side, and close to the object's width when it lies between
them (to ``closed_gap_m`` on nothing).
"""

from __future__ import annotations

from dataclasses import dataclass

from leobt.backends.sim.jaws import JawSpace
from leobt.catalog import LEO


@dataclass(frozen=True)
class GripperGeometry:
    """Finger sizes and openings (m) in the tool frame."""

    opening_m: float
    object_width_m: float
    finger_length_m: float = 0.03
    finger_thickness_m: float = 0.01
    reach_below_m: float = 0.015
    reach_above_m: float = 0.06
    closed_gap_m: float = 0.002
    palm_height_m: float = 0.03

    @classmethod
    def for_object(cls, leo: LEO) -> GripperGeometry:
        """A gripper for the LEO: opens 20 mm wider than it on each side (Robotiq 2F-85: 85 mm at
        least); the fingertips stay above the table when the TCP is at the centre line."""
        width = leo.width_m
        return cls(
            opening_m=max(0.085, width + 0.04),
            object_width_m=width,
            reach_below_m=min(0.015, 0.4 * width),
            reach_above_m=max(0.06, width),
        )

    @property
    def held_gap_m(self) -> float:
        """The gap when the fingers close on the object: its width."""
        return self.object_width_m

    def jaw_space(self) -> JawSpace:
        """The space between the open fingers, for the "what is enclosed" test."""
        return JawSpace(
            length_m=self.finger_length_m,
            opening_m=self.opening_m,
            reach_below_m=self.reach_below_m,
            reach_above_m=self.reach_above_m,
        )
