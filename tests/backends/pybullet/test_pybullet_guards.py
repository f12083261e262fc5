"""Every guard fires on a provoked fault, and the fault fails every command with what and when."""

import numpy as np
import pybullet as p
import pytest

from leobt.arms import Arm
from leobt.backends.base import CommandState
from leobt.motion import point_to_point
from leobt.backends.pybullet.backend import PyBulletBackend
from leobt.backends.registry import BackendError
from leobt.catalog import parse_box, parse_object
from leobt.scenario import Scenario, StartSpec

from pybullet_scenes import finish, move


def _fault_after_one_step(backend) -> str:
    backend.step()
    fault = backend.fault()
    assert fault is not None
    assert f"at t = {backend.time():.3f} s" in str(fault)
    return fault.message


def test_a_quiet_scene_raises_no_fault(make_backend):
    backend = make_backend()
    for _ in range(30):
        backend.step()
    assert backend.fault() is None


def test_nan_in_the_object(make_backend):
    backend = make_backend()
    p.resetBaseVelocity(backend.object.body, [float("nan"), 0.0, 0.0], [0.0, 0.0, 0.0], physicsClientId=backend.client)
    assert "not finite" in _fault_after_one_step(backend)


def _make_springs_unstable(backend) -> None:
    """Springs 10⁴ times too stiff for the step: the explicit integration blows up, as it would
    at too long a step."""
    backend.object.stiffness = backend.object.stiffness * 1e4
    backend.object.apply_springs()
    p.resetJointState(backend.object.body, 0, 0.3, 0.0, physicsClientId=backend.client)


def test_an_exploding_object(make_backend):
    backend = make_backend()
    _make_springs_unstable(backend)
    message = _step_until_fault(backend, 0.5)
    assert "exploded" in message or "not finite" in message


def _step_until_fault(backend, seconds: float) -> str:
    end = backend.time() + seconds
    while backend.fault() is None and backend.time() < end:
        backend.step()
    assert backend.fault() is not None
    return backend.fault().message


def test_the_object_through_the_table(make_backend):
    # A missed contact: the rod no longer collides with the table and sinks into it.
    backend = make_backend()
    for link in [-1, *backend.object.joints]:
        p.setCollisionFilterPair(backend.object.body, backend.table, link, -1, 0, physicsClientId=backend.client)
    assert "into the table" in _step_until_fault(backend, 1.0)


def test_the_object_through_a_box_wall(make_backend):
    # The rod starts straddling the box's −y wall, half inside the box.
    backend = make_backend(start=StartSpec(shape="points", points_m=((0.0, 0.0), (0.0, -0.30))))
    assert "−y wall" in _fault_after_one_step(backend)


def test_a_gripper_driven_into_the_table(make_backend):
    backend = make_backend()
    assert move(backend, Arm.LEFT, [-0.3, 0.2, 0.05, 0.0]).state is CommandState.SUCCEEDED
    backend.start_motion(Arm.LEFT, point_to_point(backend.pose(Arm.LEFT).as_array(), np.array([-0.3, 0.2, -0.03, 0.0])))
    status = finish(backend, Arm.LEFT)
    assert status.state is CommandState.FAILED
    assert "left gripper was driven" in status.reason and "into the table" in status.reason


@pytest.mark.parametrize(("below_m", "faults"), [(0.001, False), (0.008, True)])
def test_a_gripper_grazing_the_table_is_no_collision(make_backend, below_m, faults):
    """Closed jaws pressing a rod on the floor graze it: within GRIPPER_PENETRATION_M (3 mm,
    as on MuJoCo) a touch is no fault; driven 8 mm beyond the surface it is one."""
    backend = make_backend()
    tool_z = backend.geometry.jaws.reach_below_m - below_m  # the fingertips below_m under the table top
    assert move(backend, Arm.LEFT, [-0.3, 0.2, 0.05, 0.0]).state is CommandState.SUCCEEDED
    backend.start_motion(Arm.LEFT, point_to_point(backend.pose(Arm.LEFT).as_array(), np.array([-0.3, 0.2, tool_z, 0.0])))
    status = finish(backend, Arm.LEFT)
    for _ in range(30):  # and held there
        backend.step()
    assert (backend.fault() is not None) == faults, backend.fault()
    assert (status.state is CommandState.FAILED) == faults


def test_after_a_fault_every_command_fails_with_it(make_backend):
    backend = make_backend()
    p.resetBaseVelocity(backend.object.body, [float("nan"), 0.0, 0.0], [0.0, 0.0, 0.0], physicsClientId=backend.client)
    backend.step()
    backend.start_gripper(Arm.RIGHT, close=True)
    status = backend.command_status(Arm.RIGHT)
    assert status.state is CommandState.FAILED and "not finite" in status.reason


def test_gui_without_a_display_is_a_clear_error(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(BackendError, match="needs a display"):
        PyBulletBackend(Scenario(parse_object("PUF-250"), parse_box("314x232x80")), gui=True)
