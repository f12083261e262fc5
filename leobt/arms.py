"""The two arms of the cell and the side of the box each one works on.

The arms stand on either side of the table along i_B: Left works the −x half of the box,
Right the +x half (the red and blue workspaces of the paper's reference-point figure).
"""

from __future__ import annotations

from enum import Enum


class Arm(str, Enum):
    LEFT = "left"
    RIGHT = "right"

    @property
    def side(self) -> float:
        """−1 for Left (x < 0), +1 for Right (x > 0)."""
        return -1.0 if self is Arm.LEFT else 1.0

    @property
    def other(self) -> Arm:
        """r̄: the assistant when this arm is active."""
        return Arm.RIGHT if self is Arm.LEFT else Arm.LEFT
