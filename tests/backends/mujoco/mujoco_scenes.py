"""Short MuJoCo scenes: a 400 mm PEF rod lying straight along −x in front of the box, and
helpers that run a command to its end."""

from __future__ import annotations

import math

import numpy as np
from leobt.arms import Arm
from leobt.backends.base import CommandState, CommandStatus
from leobt.backends.mujoco.backend import MuJoCoBackend
from leobt.catalog import parse_box, parse_object
from leobt.motion import point_to_point, through_waypoints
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


def swing(sim: MuJoCoBackend, arm: Arm, pivot_xy: np.ndarray, angle_rad: float) -> CommandStatus:
    """Carry the arm's tool along a horizontal arc about ``pivot_xy``, turning the tool with it:
    a pure bend of a rod held at the pivot, no pull along it."""
    start = sim.pose(arm).as_array()
    radius_xy = start[:2] - pivot_xy
    angles = np.linspace(0.0, angle_rad, 13)
    c, s = np.cos(angles), np.sin(angles)
    xy = pivot_xy + np.column_stack([c * radius_xy[0] - s * radius_xy[1], s * radius_xy[0] + c * radius_xy[1]])
    waypoints = np.column_stack([xy, np.full(len(angles), start[2]), start[3] + angles])
    sim.start_motion(arm, through_waypoints(waypoints, sim.motion_limits, max_deviation_m=0.001))
    return wait(sim, arm)


def off_clamped_line(sim: MuJoCoBackend, clamp: Arm) -> float:
    """How far the rod's first end stands off the straight line of the segment ``clamp`` holds."""
    held = sim._arms[clamp].held[0]
    nodes = sim.true_centreline()
    axis = (nodes[held + 1] - nodes[held])[:2]
    axis /= np.linalg.norm(axis)
    relative = (nodes[0] - nodes[held])[:2]
    return abs(float(axis[0] * relative[1] - axis[1] * relative[0]))
