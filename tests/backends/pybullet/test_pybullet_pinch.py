"""The packing gripper on PyBullet: a pinch grasp, fingers that reach above the rim, fingers
that stop on a wall while opening.

The pinch: a PEF-360 rod is held at its middle 120 mm above the table (balanced: its weight puts
no moment on the grip) and a torque is put on the held segment about one tool axis. About the
closing axis (the tool's y) a torque above the pads' friction turns the rod in the jaws and one
below it does not; about the other axes (yaw: the tool's z, twist: the tool's x) the grip holds,
as the fingers' faces do. The same test as the MuJoCo backend's.
"""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest
from scipy.spatial.transform import Rotation

from leobt.arms import Arm
from leobt.backends.base import CommandState
from leobt.backends.pybullet.gripper import FINGER_THICKNESS_M
from leobt.motion.polyline import distance_to_polyline

from pybullet_scenes import BOX, grasp_at, gripper, move, settle

OK = CommandState.SUCCEEDED
LIFT_M = 0.12
TORQUE_S = 0.5
WALL_ROOM_M = 0.014  # the planner's inset of p^L: a finger's room beside the object


def held_middle(make_backend):
    """The backend with the rod grasped at its middle and lifted; the held segment's index."""
    backend = make_backend("PEF-360")
    line = backend.true_centreline()
    middle = line[len(line) // 2]
    assert grasp_at(backend, Arm.RIGHT, middle).state is OK
    assert move(backend, Arm.RIGHT, [middle[0], middle[1], middle[2] + LIFT_M, 0.0]).state is OK
    segment = int(backend._enclosed(backend._arms[Arm.RIGHT].gripper)[0])
    return backend, segment


def tool_rotation(backend) -> np.ndarray:
    return Rotation.from_euler("z", backend.pose(Arm.RIGHT).theta).as_matrix()


def segment_rotation(backend, segment: int) -> np.ndarray:
    """The segment's rotation in the tool frame."""
    _, orientation = backend.object.segment_pose(segment)
    return tool_rotation(backend).T @ Rotation.from_quat(orientation).as_matrix()


def turn_under_torque(make_backend, axis: int, torque_nm: float) -> tuple[np.ndarray, float]:
    """Hold a torque on the held segment about a tool axis for TORQUE_S: the rotation vector (rad,
    tool frame) it turned by in the jaws, and how far the rod's centre line ends up from the tool (m)."""
    backend, segment = held_middle(make_backend)
    before = segment_rotation(backend, segment)
    torque = (torque_nm * tool_rotation(backend)[:, axis]).tolist()
    chain, link = backend.object, backend.object.segment_links[segment]
    springs = chain.apply_springs

    def springs_and_torque() -> None:  # every physics step, as Bullet clears external torques
        springs()
        p.applyExternalTorque(chain.body, link, torque, p.WORLD_FRAME, physicsClientId=chain.client)

    chain.apply_springs = springs_and_torque
    settle(backend, TORQUE_S)
    assert backend.fault() is None
    turn = Rotation.from_matrix(before.T @ segment_rotation(backend, segment)).as_rotvec()
    off = distance_to_polyline(backend.pose(Arm.RIGHT).position[None, :], backend.true_centreline())[0]
    return before @ turn, float(off)


def test_a_moment_above_the_pads_friction_turns_the_rod_about_the_closing_axis(make_backend):
    rotation, off = turn_under_torque(make_backend, axis=1, torque_nm=0.1)
    assert abs(rotation[1]) > 0.3  # turned freely: a rigid grip would need E·I-scale moments
    assert np.hypot(rotation[0], rotation[2]) < 0.05 * abs(rotation[1])  # about the closing axis only
    assert off < 0.003  # the held point stays in the jaws


def test_a_moment_below_the_pads_friction_does_not_turn_the_rod(make_backend):
    rotation, _ = turn_under_torque(make_backend, axis=1, torque_nm=0.01)
    assert np.linalg.norm(rotation) < 0.01


@pytest.mark.parametrize("axis", [0, 2], ids=["twist", "yaw"])
def test_the_grip_holds_the_rod_about_the_other_axes(make_backend, axis):
    rotation, _ = turn_under_torque(make_backend, axis=axis, torque_nm=0.1)
    assert np.linalg.norm(rotation) < 0.03  # the constraint's compliance only: a tenth of the turn about y


def wall_y(backend) -> float:
    """The −y wall's inner face."""
    return -BOX.width_m / 2


def test_the_palm_clears_the_rim_and_the_opening_fingers_stop_on_the_wall(make_backend):
    # A short rod laid on the box's floor beside the −y wall at the planner's inset: the palm,
    # wider than the open jaws, is over the wall, above the rim; opening, the wall-side finger
    # stops on the wall, wider than the rod: a release.
    backend = make_backend("PEF-200", segments=8, first_end=(0.1, -0.2))
    radius = backend.scenario.leo.width_m / 2
    line = backend.true_centreline()
    middle = line[len(line) // 2]
    assert grasp_at(backend, Arm.RIGHT, middle).state is OK
    y = wall_y(backend) + radius + WALL_ROOM_M
    assert move(backend, Arm.RIGHT, [middle[0], middle[1], 0.2, 0.0]).state is OK
    assert move(backend, Arm.RIGHT, [middle[0], y, 0.2, 0.0]).state is OK
    assert move(backend, Arm.RIGHT, [middle[0], y, radius + 0.002, 0.0]).state is OK
    settle(backend, 0.3)
    assert backend.fault() is None  # the palm is over the wall without touching it
    jaws = backend.geometry.jaws
    assert backend.pose(Arm.RIGHT).z + jaws.reach_above_m > BOX.height_m  # the palm's underside above the rim
    status = gripper(backend, Arm.RIGHT, close=False)
    assert status.state is OK, status.reason
    assert backend.fault() is None and not backend.holding(Arm.RIGHT)
    gap = backend._arms[Arm.RIGHT].gripper.finger_gap()
    wall_gap = 2 * (backend.pose(Arm.RIGHT).y - wall_y(backend) - FINGER_THICKNESS_M)  # the finger on the wall
    assert wall_gap - 0.003 < gap < wall_gap < jaws.opening_m


def test_fingers_that_stop_narrower_than_the_object_fail_the_open(make_backend):
    # A closed empty gripper 4 mm from the −y wall inside the box opens: its finger stops on the
    # wall at a gap far narrower than the object, and the Open fails naming the gap.
    backend = make_backend("PEF-360")
    y = wall_y(backend) + FINGER_THICKNESS_M + 0.004
    assert move(backend, Arm.LEFT, [0.0, y, 0.2, 0.0]).state is OK
    assert gripper(backend, Arm.LEFT, close=True).state is OK and not backend.holding(Arm.LEFT)
    assert move(backend, Arm.LEFT, [0.0, y, 0.05, 0.0]).state is OK
    status = gripper(backend, Arm.LEFT, close=False)
    assert status.state is CommandState.FAILED
    assert "gap" in status.reason
    assert backend.fault() is None
    assert backend._arms[Arm.LEFT].gripper.finger_gap() < backend.scenario.leo.width_m
