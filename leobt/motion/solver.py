"""The one place leobt talks to ruckig: state-to-state segments and stops, computed offline.

Only the community features that run locally are used: a segment goes from one full state
(position, velocity, acceleration) to another, never through ``intermediate_positions``
(the community version sends those to a remote service; our cells are offline).
"""

from __future__ import annotations

import numpy as np
import ruckig

from leobt.motion.errors import MotionError
from leobt.motion.limits import MotionLimits

_SUCCESS = (ruckig.Result.Working, ruckig.Result.Finished)


class SegmentSolver:
    """A 4-DOF ruckig instance with fixed limits, reused for every segment of a path."""

    def __init__(self, limits: MotionLimits) -> None:
        self.limits = limits
        self._otg = ruckig.Ruckig(4)
        self._input = ruckig.InputParameter(4)
        self._input.max_velocity = list(limits.velocity)
        self._input.max_acceleration = list(limits.acceleration)
        self._input.max_jerk = list(limits.jerk)

    def between(
        self,
        start: tuple[np.ndarray, np.ndarray, np.ndarray],
        target: tuple[np.ndarray, np.ndarray, np.ndarray],
        minimum_duration_s: float | None = None,
    ) -> ruckig.Trajectory:
        """The time-optimal segment from ``start`` to ``target`` states (p, v, a), all axes
        arriving together, lasting at least ``minimum_duration_s``; phase-synchronised (a
        straight line) when both are at rest."""
        inp = self._input
        inp.minimum_duration = minimum_duration_s
        inp.control_interface = ruckig.ControlInterface.Position
        inp.synchronization = ruckig.Synchronization.Phase
        inp.current_position, inp.current_velocity, inp.current_acceleration = (list(map(float, x)) for x in start)
        inp.target_position, inp.target_velocity, inp.target_acceleration = (list(map(float, x)) for x in target)
        return self._calculate(f"segment from {np.round(start[0], 4).tolist()} to {np.round(target[0], 4).tolist()}")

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
