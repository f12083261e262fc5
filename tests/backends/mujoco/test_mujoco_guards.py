"""The guards end the run with a message, and every command after it fails with that message."""

from __future__ import annotations

import numpy as np
import pytest
from mujoco_scenes import grip, move, short_scenario

from leobt.arms import Arm
from leobt.backends.base import CommandState
from leobt.backends.mujoco.backend import MuJoCoBackend
from leobt.motion import point_to_point


def assert_everything_fails_after(sim: MuJoCoBackend, words: str) -> None:
    fault = sim.fault()
    assert fault is not None and words in fault.message
    nodes = sim.true_centreline()
    sim.step()
    assert np.array_equal(sim.true_centreline(), nodes)  # a faulted simulation stands still
    sim.start_gripper(Arm.RIGHT, True)
    assert sim.command_status(Arm.RIGHT).state is CommandState.FAILED
    assert fault.message in sim.command_status(Arm.RIGHT).reason
    start = sim.pose(Arm.RIGHT).as_array()
    sim.start_motion(Arm.RIGHT, point_to_point(start, start + [0.0, 0.0, 0.05, 0.0], sim.motion_limits))
    assert sim.command_status(Arm.RIGHT).state is CommandState.FAILED


def test_a_gripper_driven_into_a_wall_faults_and_fails_its_motion(backend):
    wall_x = backend.box.length_m / 2 + backend.scenario.wall_thickness_m / 2
    assert move(backend, Arm.RIGHT, [wall_x + 0.06, 0.0, 0.06, 0.0]).state is CommandState.SUCCEEDED
    status = move(backend, Arm.RIGHT, [wall_x, 0.0, 0.06, 0.0])
    assert status.state is CommandState.FAILED and "+x wall" in status.reason
    assert_everything_fails_after(backend, "right gripper")


def test_a_rod_across_a_wall_faults(backend):
    box = backend.box
    nodes = np.column_stack(
        [np.full(backend.rod.segments + 1, 0.05), np.linspace(-0.05, 0.35, backend.rod.segments + 1),
         np.full(backend.rod.segments + 1, 0.03)]
    )
    backend._chain.place(backend.model, backend.data, nodes)  # straight through the +y wall, 30 mm up
    backend.step()
    assert_everything_fails_after(backend, "+y wall")
    assert backend.fault().time_s > 0 and nodes[:, 1].max() > box.width_m / 2


def test_an_exploding_rod_faults(backend):
    backend.data.qvel[backend._chain.dof_addresses[0] + 2] = 30.0  # the first segment thrown up at 30 m/s
    backend.step()
    assert_everything_fails_after(backend, "exploded")


def test_grippers_driven_into_each_other_fault(backend):
    assert move(backend, Arm.LEFT, [-0.02, 0.0, 0.15, 0.0]).state is CommandState.SUCCEEDED
    status = move(backend, Arm.RIGHT, [0.01, 0.0, 0.15, 0.0])  # palms 40 mm long: 10 mm overlap
    assert status.state is CommandState.FAILED
    assert "left gripper" in status.reason and "into the right gripper" in status.reason
    assert_everything_fails_after(backend, "gripper")


def test_nan_in_the_rod_faults(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo logs its instability warning to MUJOCO_LOG.TXT in the cwd
    sim = MuJoCoBackend(short_scenario())
    assert grip(sim, Arm.LEFT, True).state is CommandState.SUCCEEDED and not sim.holding(Arm.LEFT)
    sim.data.qvel[sim._chain.dof_addresses[3]] = np.nan
    clock = sim.time()
    sim.step()
    assert sim.fault() is not None and "unstable" in sim.fault().message
    assert sim.fault().time_s == pytest.approx(clock + sim.control_period_s)
    assert_everything_fails_after(sim, "")
    sim.close()
