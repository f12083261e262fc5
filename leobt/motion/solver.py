"""The one place leobt talks to ruckig: state-to-state segments and stops, computed offline.

Only the community features that run locally are used: a segment goes from one full state
(position, velocity, acceleration) to another, never through ``intermediate_positions``
(the community version sends those to a remote service; our cells are offline).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import ruckig

from leobt.motion.errors import MotionError
from leobt.motion.limits import MotionLimits

_SUCCESS = (ruckig.Result.Working, ruckig.Result.Finished)


@dataclass(frozen=True)
class _Extent:
    min: float
    max: float


class StraightSegment:
    """A rest-to-rest move on the straight line p0 + s·Δ, s from 0 to 1 planned by a 1-DOF
    ruckig with each axis's limits divided by its share of Δ: the time-optimal motion along
    the line, exactly straight (ruckig's phase synchronisation is not always available)."""

    def __init__(self, start: np.ndarray, delta: np.ndarray, path: ruckig.Trajectory) -> None:
        self._start, self._delta, self._path = start, delta, path
        self.duration = float(path.duration)
        self.position_extrema = [_Extent(min(p, p + d), max(p, p + d)) for p, d in zip(start, delta)]

    def at_time(self, t: float) -> tuple[list[float], list[float], list[float]]:
        (s,), (ds,), (dds,) = self._path.at_time(t)
        return list(self._start + s * self._delta), list(ds * self._delta), list(dds * self._delta)


class SegmentSolver:
    """A 4-DOF ruckig instance with fixed limits, reused for every segment of a path."""

    def __init__(self, limits: MotionLimits) -> None:
        self.limits = limits
        self._otg = ruckig.Ruckig(4)
        self._line = ruckig.Ruckig(1)
        self._input = ruckig.InputParameter(4)
        self._input.max_velocity = list(limits.velocity)
        self._input.max_acceleration = list(limits.acceleration)
        self._input.max_jerk = list(limits.jerk)

    def between(
        self,
        start: tuple[np.ndarray, np.ndarray, np.ndarray],
        target: tuple[np.ndarray, np.ndarray, np.ndarray],
        minimum_duration_s: float | None = None,
    ) -> ruckig.Trajectory | StraightSegment:
        """The time-optimal segment from ``start`` to ``target`` states (p, v, a), all axes
        arriving together, lasting at least ``minimum_duration_s``; a ``StraightSegment`` when
        both are at rest."""
        if not (np.any(start[1]) or np.any(start[2]) or np.any(target[1]) or np.any(target[2])):
            return self.straight(np.asarray(start[0], dtype=float), np.asarray(target[0], dtype=float))
        inp = self._input
        inp.minimum_duration = minimum_duration_s
        inp.control_interface = ruckig.ControlInterface.Position
        inp.synchronization = ruckig.Synchronization.Phase
        inp.current_position, inp.current_velocity, inp.current_acceleration = (np.asarray(x, dtype=float).tolist() for x in start)
        inp.target_position, inp.target_velocity, inp.target_acceleration = (np.asarray(x, dtype=float).tolist() for x in target)
        return self._calculate(f"segment from {np.round(start[0], 4).tolist()} to {np.round(target[0], 4).tolist()}")

    def straight(self, start: np.ndarray, goal: np.ndarray) -> StraightSegment:
        """The time-optimal rest-to-rest move from ``start`` to ``goal`` on the straight line."""
        delta = goal - start
        share = np.abs(delta)
        moving = share > 1e-12
        line = ruckig.InputParameter(1)
        line.current_position, line.target_position = [0.0], [1.0 if moving.any() else 0.0]
        for name, limit in (("velocity", self.limits.max_velocity), ("acceleration", self.limits.max_acceleration), ("jerk", self.limits.max_jerk)):
            value = float(np.min(limit[moving] / share[moving])) if moving.any() else 1.0
            setattr(line, f"max_{name}", [value])
        path = ruckig.Trajectory(1)
        try:
            result = self._line.calculate(line, path)
        except ruckig.RuckigError:
            # ruckig 0.19 fails on inputs exactly at a profile boundary: 80 mm at 1 m/s² and
            # 5 m/s³ is 2·a³/j², where the jerk phases just reach a_max. An acceleration limit
            # lower by one part in 10⁹ is off that boundary and changes the duration by as little.
            line.max_acceleration = [line.max_acceleration[0] * (1 - 1e-9)]
            result = self._line.calculate(line, path)
        if result not in _SUCCESS:
            raise MotionError(f"ruckig cannot plan the straight move from {start.tolist()} to {goal.tolist()}: {result.name}")
        return StraightSegment(start, delta, path)

    def stop(self, state: tuple[np.ndarray, np.ndarray, np.ndarray]) -> ruckig.Trajectory:
        """Bring every axis from ``state`` to rest as fast as the limits allow.

        Velocity control to zero velocity and acceleration, each axis on its own (no time
        synchronisation): every axis stops at its earliest time, so it travels the least
        distance past the point where the stop was asked — what an emergency stop wants.
        """
        inp = self._input
        inp.control_interface = ruckig.ControlInterface.Velocity
        inp.minimum_duration = None
        inp.synchronization = ruckig.Synchronization.No
        inp.current_position, inp.current_velocity, inp.current_acceleration = (list(map(float, x)) for x in state)
        inp.target_velocity = [0.0] * 4
        inp.target_acceleration = [0.0] * 4
        return self._calculate("stop")

    def _calculate(self, what: str) -> ruckig.Trajectory:
        trajectory = ruckig.Trajectory(4)
        try:
            result = self._otg.calculate(self._input, trajectory)
        except RuntimeError as error:  # ruckig raises on inputs it refuses outright
            raise MotionError(f"ruckig cannot plan the {what}: {error}") from None
        if result not in _SUCCESS:
            raise MotionError(f"ruckig cannot plan the {what} within the limits {self.limits}: {result.name}")
        return trajectory
