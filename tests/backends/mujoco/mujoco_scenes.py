"""Short MuJoCo scenes: a 400 mm PEF rod lying straight along −x in front of the box, and
helpers that run a command to its end."""

from __future__ import annotations

import math

import numpy as np
from leobt.arms import Arm
from leobt.backends.base import CommandState, CommandStatus
from leobt.backends.mujoco.backend import MuJoCoBackend
from leobt.catalog import parse_box, parse_object
from leobt.motion import point_to_point
from leobt.scenario import Scenario, StartSpec

ROD_Y_M = -0.18
ROD_FIRST_END_X_M = 0.25


def short_scenario(spec: str = "PEF-400", **changes: object) -> Scenario:
    """A rod straight along −x at y = −180 mm from x = 250 mm, no jitter, noise-free camera unless asked."""
    start = StartSpec(first_end_m=(ROD_FIRST_END_X_M, ROD_Y_M), heading_rad=math.pi, jitter_m=0.0, jitter_rad=0.0)
    return Scenario(parse_object(spec), parse_box("270x207x80"), start=start, **changes)


def wait(sim: MuJoCoBackend, arm: Arm, max_s: float = 10.0) -> CommandStatus:
    """Step until the arm's command ends (or max_s simulated seconds pass)."""
    end = sim.time() + max_s
    while sim.command_status(arm).state is CommandState.RUNNING and sim.time() < end:
        sim.step()
    return sim.command_status(arm)


def move(sim: MuJoCoBackend, arm: Arm, goal: list[float] | np.ndarray) -> CommandStatus:
    """Move the arm to a goal pose along a ruckig point-to-point trajectory and wait for the end."""
    sim.start_motion(arm, point_to_point(sim.pose(arm).as_array(), np.asarray(goal, dtype=float), sim.motion_limits))
    return wait(sim, arm)


def grip(sim: MuJoCoBackend, arm: Arm, close: bool) -> CommandStatus:
    sim.start_gripper(arm, close)
    return wait(sim, arm)


def rod_point(sim: MuJoCoBackend, fraction: float) -> np.ndarray:
    """The true centre-line point at a fraction of the rod's length from its first end."""
    nodes = sim.true_centreline()
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(nodes, axis=0), axis=1))])
    s = fraction * along[-1]
    return np.array([np.interp(s, along, nodes[:, axis]) for axis in range(3)])
