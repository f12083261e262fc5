"""The pinch grasp on MuJoCo: a hinge about the jaws' closing axis with the pads' friction.

A PEF-400 rod is held at its middle 120 mm above the table (balanced: its weight puts no
moment on the grip) and a torque is put on the held segment about one tool axis. About the
closing axis (the tool's y) a torque above the pads' friction turns the rod in the jaws and
one below it does not; about the other axes (yaw: the tool's z, twist: the tool's x) the grip
holds whatever the torque, as the fingers' faces do.
"""

from __future__ import annotations

import numpy as np
import pytest
from mujoco_scenes import grip, move, rod_point, short_scenario

from leobt.arms import Arm
from leobt.backends.base import CommandState
from leobt.backends.mujoco.backend import MuJoCoBackend
from leobt.backends.mujoco.mjcf import gripper_body, rod_body

LIFT_M = 0.12
TORQUE_S = 0.5


def held_middle() -> tuple[MuJoCoBackend, int]:
    """The backend with the rod grasped at its middle and lifted; the held segment's index."""
    sim = MuJoCoBackend(short_scenario())
    point = rod_point(sim, 0.5)
    assert move(sim, Arm.RIGHT, [point[0], point[1], 0.15, 0.0]).state is CommandState.SUCCEEDED
    assert move(sim, Arm.RIGHT, [*point, 0.0]).state is CommandState.SUCCEEDED
    assert grip(sim, Arm.RIGHT, True).state is CommandState.SUCCEEDED and sim.holding(Arm.RIGHT)
    assert move(sim, Arm.RIGHT, [point[0], point[1], point[2] + LIFT_M, 0.0]).state is CommandState.SUCCEEDED
    return sim, sim.rod.segments // 2


def relative_rotation(sim: MuJoCoBackend, k: int) -> np.ndarray:
    """Segment k's rotation in the tool frame."""
    tool = sim.data.xmat[sim.model.body(gripper_body(Arm.RIGHT)).id].reshape(3, 3)
    return tool.T @ sim.data.xmat[sim.model.body(rod_body(k)).id].reshape(3, 3)


def turn_under_torque(axis: int, torque_nm: float) -> tuple[np.ndarray, np.ndarray]:
    """Hold a torque on the held segment about a tool axis for TORQUE_S: the rotation vector (rad,
    tool frame) it turned by in the jaws, and how far the held point moved from the tool (m)."""
    sim, k = held_middle()
    try:
        before = relative_rotation(sim, k)
        offset = rod_point(sim, 0.5) - sim.pose(Arm.RIGHT).position
        tool = sim.data.xmat[sim.model.body(gripper_body(Arm.RIGHT)).id].reshape(3, 3)
        body = sim.model.body(rod_body(k)).id
        for _ in range(round(TORQUE_S / sim.control_period_s)):
            sim.data.xfrc_applied[body, 3:] = torque_nm * tool[:, axis]
            sim.step()
        assert sim.fault() is None
        change = before.T @ relative_rotation(sim, k)
        angle = np.arccos(np.clip((np.trace(change) - 1) / 2, -1.0, 1.0))
        axis_vector = np.array([change[2, 1] - change[1, 2], change[0, 2] - change[2, 0], change[1, 0] - change[0, 1]])
        rotation = before @ (axis_vector / (np.linalg.norm(axis_vector) or 1.0) * angle)
        drift = rod_point(sim, 0.5) - sim.pose(Arm.RIGHT).position - offset
        return rotation, drift
    finally:
        sim.close()


def test_a_moment_above_the_pads_friction_turns_the_rod_about_the_closing_axis():
    rotation, drift = turn_under_torque(axis=1, torque_nm=0.1)
    assert abs(rotation[1]) > 0.3  # turned freely: a rigid rod would need E·I-scale moments
    assert np.hypot(rotation[0], rotation[2]) < 0.02 * abs(rotation[1])  # about the closing axis only
    assert np.linalg.norm(drift) < 0.003  # the held point stays in the jaws


def test_a_moment_below_the_pads_friction_does_not_turn_the_rod():
    rotation, _ = turn_under_torque(axis=1, torque_nm=0.01)
    assert np.linalg.norm(rotation) < 0.01


@pytest.mark.parametrize("axis", [0, 2], ids=["twist", "yaw"])
def test_the_grip_holds_the_rod_about_the_other_axes(axis):
    rotation, drift = turn_under_torque(axis=axis, torque_nm=0.1)
    assert np.linalg.norm(rotation) < 0.03  # the weld's compliance only: a tenth of the turn about y
    assert np.linalg.norm(drift) < 0.003
