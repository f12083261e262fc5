"""The UR3 arms: generated from the DH parameters, driven by IK, refusing what they cannot reach."""

import math

import numpy as np
import pybullet as p

from leobt.arms import Arm
from leobt.backends.base import CommandState
from leobt.backends.sim import ur3
from leobt.motion import point_to_point

from pybullet_scenes import finish, grasp_at, move


def test_the_urdf_has_the_dh_kinematics(make_backend):
    backend = make_backend(arm_model="ur3")
    arm = backend._ur3[Arm.RIGHT]
    q = np.array([0.3, -1.0, 1.2, -0.5, 0.7, 0.2])
    arm.set_joints(q)
    frames = ur3.forward(q)
    for k in range(1, 6):
        link_origin = p.getLinkState(arm.body, k, computeForwardKinematics=1, physicsClientId=backend.client)[4]
        expected = arm.mount.T_box_base @ np.append(frames[k - 1][:3, 3], 1.0)
        assert np.allclose(link_origin, expected[:3], atol=1e-6)


def test_arms_carry_their_grippers_and_grasp(make_backend):
    backend = make_backend(arm_model="ur3")
    line = backend.true_centreline()
    assert grasp_at(backend, Arm.RIGHT, line[2]).state is CommandState.SUCCEEDED
    goal = np.array([line[2][0], line[2][1], 0.2, 0.3])
    assert move(backend, Arm.RIGHT, goal).state is CommandState.SUCCEEDED
    # The arm's flange is straight above the tool point, the tool length up.
    arm = backend._ur3[Arm.RIGHT]
    assert np.allclose(arm.mount.tool_pose(arm.q), goal, atol=1e-6)
    assert np.linalg.norm(backend.pose(Arm.RIGHT).position - goal[:3]) < 0.003
    assert backend.true_centreline()[2][2] > 0.18


def test_an_unreachable_target_fails_the_motion_with_where(make_backend):
    backend = make_backend(arm_model="ur3")
    start = backend.pose(Arm.LEFT).as_array()
    backend.start_motion(Arm.LEFT, point_to_point(start, np.array([0.2, 0.1, 0.05, 0.0])))
    status = backend.command_status(Arm.LEFT)
    assert status.state is CommandState.FAILED
    assert "out of reach of the left UR3" in status.reason
    # Nothing moved.
    assert np.allclose(backend.pose(Arm.LEFT).as_array(), start, atol=1e-3)


def test_an_arm_link_on_the_table_faults(make_backend):
    backend = make_backend(arm_model="ur3")
    arm = backend._ur3[Arm.LEFT]
    # Upper arm level at the shoulder, forearm straight down through the table.
    arm.q = np.array([arm.q[0], 0.0, math.pi / 2, 0.0, 0.0, 0.0])
    backend.step()
    fault = backend.fault()
    assert fault is not None and "left UR3's link" in fault.message and "the table" in fault.message
    backend.start_motion(Arm.RIGHT, point_to_point(backend.pose(Arm.RIGHT).as_array(), backend.pose(Arm.RIGHT).as_array() + [0, 0, 0.01, 0]))
    assert finish(backend, Arm.RIGHT).state is CommandState.FAILED
