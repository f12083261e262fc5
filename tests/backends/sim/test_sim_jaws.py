"""The jaws test: segments between the open jaws, in the tool frame rotated by θ."""

import math

import numpy as np

from leobt.backends.sim.jaws import JawSpace, enclosed_segments
from leobt.geometry.pose import Pose4

JAWS = JawSpace(length_m=0.03, opening_m=0.05, reach_below_m=0.02, reach_above_m=0.02)


def _rod_along_x(y: float = 0.0, z: float = 0.02) -> np.ndarray:
    x = np.linspace(-0.2, 0.2, 11)  # 10 segments of 40 mm
    return np.column_stack([x, np.full(11, y), np.full(11, z)])


def test_jaws_across_the_rod_enclose_the_segment_under_the_tool_first():
    found = enclosed_segments(JAWS, Pose4(0.01, 0.0, 0.02, 0.0), _rod_along_x())
    assert found[0] == 5  # the segment from x = 0 to 40 mm
    assert set(found) <= {4, 5}


def test_a_rod_beside_the_jaws_or_below_their_reach_is_not_enclosed():
    assert enclosed_segments(JAWS, Pose4(0.0, 0.0, 0.02, 0.0), _rod_along_x(y=0.04)).size == 0
    assert enclosed_segments(JAWS, Pose4(0.0, 0.0, 0.10, 0.0), _rod_along_x()).size == 0


def test_yaw_turns_the_jaws():
    rod_along_y = _rod_along_x()[:, [1, 0, 2]]
    # θ = π/2: the tool's x (the 30 mm jaw length) runs along the rod, the 50 mm opening across
    # it, so a tool 20 mm beside the rod still has it between the jaws.
    assert enclosed_segments(JAWS, Pose4(0.02, 0.0, 0.02, math.pi / 2), rod_along_y).size > 0
    # θ = 0: the opening runs along the rod and the jaws are only 15 mm either side of the tool.
    assert enclosed_segments(JAWS, Pose4(0.02, 0.0, 0.02, 0.0), rod_along_y).size == 0
    assert enclosed_segments(JAWS, Pose4(0.01, 0.0, 0.02, 0.0), rod_along_y).size > 0
