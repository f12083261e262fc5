"""Box-frame Pose4 ↔ ur_rtde TCP pose in each arm's base frame."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from leobt.backends.ur_rtde.poses import (
    base_transform,
    continuous_rotvec,
    pose4_to_tcp,
    tcp_to_pose4,
    tool_tilt,
)
from leobt.geometry.pose import Pose4, wrap_angle


def test_left_arm_facing_the_box_sees_a_pose_shifted_by_its_base_and_the_tool_half_turned_about_x():
    T = base_transform(np.array([-0.435, -0.05, 0.0]), 0.0)
    tcp = pose4_to_tcp(Pose4(-0.145, 0.02, 0.18, 0.0), T)
    np.testing.assert_allclose(tcp[:3], [0.29, 0.07, 0.18], atol=1e-12)
    # tool down with x along i_B: a half turn about the base x-axis
    assert abs(abs(tcp[3]) - math.pi) < 1e-9 and np.allclose(tcp[4:], 0.0, atol=1e-9)


def test_right_arm_turned_round_sees_x_and_y_mirrored_and_the_tool_half_turned_about_y():
    T = base_transform(np.array([0.435, -0.05, 0.0]), math.pi)
    tcp = pose4_to_tcp(Pose4(0.145, 0.0, 0.18, 0.0), T)
    np.testing.assert_allclose(tcp[:3], [0.29, -0.05, 0.18], atol=1e-12)
    assert abs(abs(tcp[4]) - math.pi) < 1e-9 and np.allclose(tcp[[3, 5]], 0.0, atol=1e-9)


@pytest.mark.parametrize("seed", range(5))
def test_round_trip_through_an_upright_and_a_tilted_base(seed):
    rng = np.random.default_rng(seed)
    upright = base_transform(rng.uniform(-0.5, 0.5, 3), rng.uniform(-math.pi, math.pi))
    tilted = np.eye(4)
    tilted[:3, :3] = Rotation.from_rotvec(rng.normal(0.0, 0.3, 3)).as_matrix()
    tilted[:3, 3] = rng.uniform(-0.5, 0.5, 3)
    for T in (upright, tilted):
        pose = Pose4(*rng.uniform(-0.3, 0.3, 3), rng.uniform(-math.pi, math.pi))
        tcp = pose4_to_tcp(pose, T)
        back = tcp_to_pose4(tcp, T)
        np.testing.assert_allclose(back.position, pose.position, atol=1e-12)
        assert abs(wrap_angle(back.theta - pose.theta)) < 1e-9
        assert tool_tilt(tcp, T) < 1e-6


def test_tilt_of_a_tool_turned_ten_degrees_off_vertical_is_ten_degrees():
    T = base_transform(np.zeros(3), 0.0)
    down = Rotation.from_matrix(np.diag([1.0, -1.0, -1.0]))
    tilted = Rotation.from_rotvec([0.0, math.radians(10.0), 0.0]) * down
    tcp = np.concatenate([[0.2, 0.0, 0.2], tilted.as_rotvec()])
    assert tool_tilt(tcp, T) == pytest.approx(math.radians(10.0))


def test_continuous_rotvec_keeps_the_sign_of_the_previous_command_for_the_same_rotation():
    r = np.array([-math.pi + 1e-4, 0.0, 0.0])
    chosen = continuous_rotvec(r, np.array([math.pi, 0.0, 0.0]))
    assert chosen[0] > 0
    np.testing.assert_allclose(Rotation.from_rotvec(chosen).as_matrix(), Rotation.from_rotvec(r).as_matrix(), atol=1e-9)


def test_a_sequence_of_turning_targets_has_no_sign_flips():
    T = base_transform(np.array([0.4, 0.0, 0.0]), math.pi)
    reference = None
    rotvecs = []
    for theta in np.linspace(-1.5, 1.5, 61):
        tcp = pose4_to_tcp(Pose4(0.1, 0.0, 0.2, theta), T, reference)
        reference = tcp[3:]
        rotvecs.append(reference)
    steps = np.linalg.norm(np.diff(rotvecs, axis=0), axis=1)
    # a 0.05 rad turn of the tool moves a half-turn rotation vector by about 0.05·π/2
    assert steps.max() < 0.2
