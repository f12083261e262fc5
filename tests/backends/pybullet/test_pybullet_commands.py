"""The Backend protocol as PyBullet keeps it: refusals are statuses, halts decelerate, time is simulated."""

import numpy as np
import pytest

from leobt.arms import Arm
from leobt.backends.base import Backend, Capability, CommandState
from leobt.backends.pybullet.options import PyBulletOptionError
from leobt.backends.registry import create_backend
from leobt.motion import point_to_point

from pybullet_scenes import finish, scenario


def test_the_registry_builds_it_and_it_keeps_the_protocol(make_backend):
    backend = create_backend("pybullet", scenario())
    try:
        assert isinstance(backend, Backend)
        assert backend.capabilities == frozenset(Capability)
        for arm in Arm:
            assert np.allclose(backend.pose(arm).as_array(), backend.home_pose(arm).as_array(), atol=1e-3)
            assert backend.command_status(arm).state is CommandState.IDLE
        backend.step()
        assert backend.time() == pytest.approx(backend.control_period_s)
    finally:
        backend.close()
        backend.close()  # idempotent


def test_a_trajectory_that_starts_elsewhere_is_refused_with_both_positions(make_backend):
    backend = make_backend()
    home = backend.home_pose(Arm.RIGHT).as_array()
    backend.start_motion(Arm.RIGHT, point_to_point(home + [0.05, 0.0, 0.0, 0.0], home + [0.1, 0.0, 0.0, 0.0]))
    status = backend.command_status(Arm.RIGHT)
    assert status.state is CommandState.FAILED
    assert "50 mm from where the right gripper is" in status.reason


def test_halt_stops_the_arm_within_its_limits(make_backend):
    backend = make_backend()
    home = backend.home_pose(Arm.LEFT).as_array()
    goal = home + [0.0, 0.3, 0.0, 0.0]
    trajectory = point_to_point(home, goal)
    backend.start_motion(Arm.LEFT, trajectory)
    for _ in range(12):
        backend.step()
    halted_at = backend.time()
    backend.halt(Arm.LEFT)
    assert backend.command_status(Arm.LEFT).state is CommandState.FAILED
    stopping = trajectory.stopping(halted_at - 0.0, backend.motion_limits)
    for _ in range(round(stopping.duration / backend.control_period_s) + 10):
        backend.step()
    # The arm came to rest where the stopping trajectory ends, short of the goal.
    y = backend.pose(Arm.LEFT).y
    assert y == pytest.approx(stopping.goal[1], abs=0.003)
    assert y < goal[1] - 0.02
    assert "halted" in backend.command_status(Arm.LEFT).reason


def test_a_motion_succeeds_at_its_goal_on_the_simulated_clock(make_backend):
    backend = make_backend()
    home = backend.home_pose(Arm.RIGHT).as_array()
    trajectory = point_to_point(home, home + [-0.05, 0.05, -0.05, 0.5])
    backend.start_motion(Arm.RIGHT, trajectory)
    assert finish(backend, Arm.RIGHT).state is CommandState.SUCCEEDED
    assert backend.time() == pytest.approx(trajectory.duration, abs=backend.control_period_s)
    assert np.allclose(backend.pose(Arm.RIGHT).as_array(), trajectory.goal, atol=2e-3)


def test_unknown_engine_options_are_named():
    from leobt.backends.pybullet.backend import PyBulletBackend

    with pytest.raises(PyBulletOptionError, match="unknown option 'segmnets'.*did you mean 'segments'"):
        PyBulletBackend(scenario(), segmnets=10)
    with pytest.raises(PyBulletOptionError, match="'dt' must be positive"):
        PyBulletBackend(scenario(), dt=0.0)
    with pytest.raises(PyBulletOptionError, match="'rolling_friction_m' must be >= 0, got -0.001"):
        PyBulletBackend(scenario(), rolling_friction_m=-0.001)
