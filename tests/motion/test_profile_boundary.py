"""A straight move exactly at one of ruckig's profile boundaries still plans (a Δh of 80 mm)."""

import numpy as np
import pytest

from leobt.motion.follow import vertical_move
from leobt.motion.limits import MotionLimits


def test_move_of_two_a_cubed_over_j_squared_plans():
    limits = MotionLimits()
    a, j = limits.acceleration[2], limits.jerk[2]
    distance = 2 * a**3 / j**2  # the jerk phases just reach a_max: ruckig 0.19 raises here
    start = np.array([-0.048, -0.181, 0.0198195799404685 + distance, 0.043])
    trajectory = vertical_move(start, 0.0198195799404685, limits)
    # two jerk phases up to a_max and two down: 4·a/j
    assert trajectory.duration == pytest.approx(4 * a / j, rel=1e-6)
    assert trajectory.sample(trajectory.duration).position[2] == pytest.approx(0.0198195799404685)
