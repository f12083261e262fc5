"""Short PyBullet scenes: a short rod lying straight along −x in front of the box, no jitter."""

from __future__ import annotations

import numpy as np
import pytest

from leobt.arms import Arm
from leobt.backends.base import CommandState, CommandStatus
from leobt.backends.pybullet.backend import PyBulletBackend
from leobt.catalog import parse_box, parse_object
from leobt.motion import point_to_point
from leobt.scenario import Scenario, StartSpec

BOX = parse_box("270x207x80")


def scenario(spec: str = "PEF-360", segments: int = 12, first_end=(0.18, -0.2), **fields) -> Scenario:
    """``materials`` (in ``fields``): the codes the spec may use, as a scenario file's."""
    start = fields.pop("start", StartSpec(first_end_m=first_end, jitter_m=0.0, jitter_rad=0.0))
    leo = parse_object(spec, fields.get("materials"))
    return Scenario(leo=leo, box=BOX, start=start, engine={"pybullet": {"segments": segments}}, **fields)


@pytest.fixture
def make_backend():
    """Backends made by a test are closed after it."""
    made: list[PyBulletBackend] = []

    def make(spec: str = "PEF-360", **fields) -> PyBulletBackend:
        backend = PyBulletBackend(scenario(spec, **fields))
        made.append(backend)
        return backend

    yield make
    for backend in made:
        backend.close()


def finish(backend: PyBulletBackend, arm: Arm, limit_s: float = 10.0) -> CommandStatus:
    """Step until the arm's command is no longer running."""
    end = backend.time() + limit_s
    while backend.command_status(arm).state is CommandState.RUNNING and backend.time() < end:
        backend.step()
    return backend.command_status(arm)


def move(backend: PyBulletBackend, arm: Arm, goal) -> CommandStatus:
    """A straight motion from where the arm is to ``goal`` [x, y, z, θ], run to its end."""
    start = backend.pose(arm).as_array()
    backend.start_motion(arm, point_to_point(start, np.asarray(goal, dtype=float)))
    return finish(backend, arm)


def gripper(backend: PyBulletBackend, arm: Arm, close: bool) -> CommandStatus:
    backend.start_gripper(arm, close)
    return finish(backend, arm)


def settle(backend: PyBulletBackend, seconds: float) -> None:
    for _ in range(round(seconds / backend.control_period_s)):
        backend.step()


def grasp_at(backend: PyBulletBackend, arm: Arm, point: np.ndarray, theta: float = 0.0) -> CommandStatus:
    """Hover over a centre-line point, approach it and close: the paper's grasp (it must hold)."""
    assert move(backend, arm, [point[0], point[1], point[2] + 0.1, theta]).state is CommandState.SUCCEEDED
    assert move(backend, arm, [point[0], point[1], point[2], theta]).state is CommandState.SUCCEEDED
    status = gripper(backend, arm, close=True)
    assert backend.holding(arm), f"the {arm.value} gripper closed on nothing at {point}"
    return status
