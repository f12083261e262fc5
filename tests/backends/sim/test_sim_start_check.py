"""start_offset: a trajectory may start at the commanded x, y, θ and the measured height."""

import math

import numpy as np
import pytest

from leobt.backends.sim.start_check import START_TOLERANCE_M, start_offset


def test_each_coordinate_comes_from_the_nearer_pose():
    commanded = np.array([0.10, 0.00, 0.020, 0.3])  # a press sent 30 mm into the rod
    measured = np.array([0.10, 0.01, 0.050, 0.3 + math.pi])  # stopped on it, pushed 10 mm aside
    start = np.array([0.10, 0.00, 0.050, 0.3])
    offset, turn = start_offset(start, np.array([commanded, measured]))
    assert offset == pytest.approx(0.0) and turn == pytest.approx(0.0)
    assert start_offset(start, commanded[None])[0] > START_TOLERANCE_M
    assert start_offset(start, measured[None])[0] > START_TOLERANCE_M
    assert start_offset(start, measured[None])[1] == pytest.approx(math.pi)  # a turn, not the jaws' symmetry


def test_a_stale_start_is_as_far_as_its_nearest_coordinates():
    poses = np.array([[0.0, 0.0, 0.1, 0.0], [0.0, 0.004, 0.1, 0.0]])
    offset, _ = start_offset(np.array([0.003, 0.008, 0.1, 0.0]), poses)
    assert offset == pytest.approx(math.hypot(0.003, 0.004))
