"""UR3 kinematics: every IK branch reproduces its target through the DH forward kinematics."""

import math

import numpy as np
import pytest

from leobt.backends.sim import ur3


def test_published_dh_parameters_give_the_ur3_reach():
    # Fully stretched horizontally, the wrist is |a2| + |a3| from the shoulder axis.
    flange = ur3.forward(np.zeros(6))[-1]
    assert abs(flange[0, 3]) == pytest.approx(0.24365 + 0.21325)
    assert abs(flange[1, 3]) == pytest.approx(0.11235 + 0.0819)


def test_every_inverse_solution_reaches_the_target():
    rng = np.random.default_rng(7)
    for _ in range(100):
        q = rng.uniform(-math.pi, math.pi, 6)
        target = ur3.forward(q)[-1]
        solutions = ur3.inverse(target)
        assert len(solutions) >= 1
        for solution in solutions:
            assert np.allclose(ur3.forward(solution)[-1], target, atol=1e-9)
        assert np.min(np.abs((solutions - q + math.pi) % (2 * math.pi) - math.pi).max(axis=1)) < 1e-6


def test_a_tool_pose_pointing_down_round_trips_through_the_mount():
    mount = ur3.mount_facing((0.435, -0.05, 0.0), (0.0, 0.0), tool_length_m=0.15)
    pose = np.array([0.2, -0.1, 0.03, 0.4])
    q = mount.solve(pose, np.zeros(6))
    assert np.allclose(mount.tool_pose(q), pose, atol=1e-9)
    nearby = mount.solve(pose + [0.001, 0.0, 0.0, 0.0], q)
    assert np.abs(nearby - q).max() < 0.05  # the nearest branch: no flip for a 1 mm step


def test_targets_beyond_the_reach_have_no_solution():
    mount = ur3.mount_facing((0.435, -0.05, 0.0), (0.0, 0.0), tool_length_m=0.15)
    assert mount.solve(np.array([-0.2, -0.05, 0.05, 0.0]), np.zeros(6)) is None
