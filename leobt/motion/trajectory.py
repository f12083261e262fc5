"""A time-parameterised 4-DOF trajectory: ruckig segments played one after the other.

The same object drives the simulator (sampled at its step) and the UR arms (sampled at 125 Hz
or 500 Hz for servoL); backends only ever call ``sample``/``samples`` and ``stopping``.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import ruckig

from leobt.motion.errors import MotionError
from leobt.motion.limits import MotionLimits
from leobt.motion.polyline import distance_to_polyline
from leobt.motion.solver import SegmentSolver

DEVIATION_SAMPLE_STEP_S = 0.004
"""Time step at which a motion is sampled to measure its deviation from the waypoints."""


@dataclass(frozen=True)
class TrajectorySample:
    """The commanded state at one time: (4,) arrays [x, y, z, θ] and their derivatives."""

    time: float
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


@dataclass(frozen=True)
class TrajectorySamples:
    """A whole trajectory at a control rate: ``time`` (n,), the others (n, 4)."""

    time: np.ndarray
    position: np.ndarray
    velocity: np.ndarray
    acceleration: np.ndarray


class Trajectory:
    """Ruckig segments in sequence, each starting in the state where the previous one ends.

    ``waypoints`` (N, 4) is the path the motion was planned through (θ unwrapped); ``start``
    and ``goal`` are its first and last poses. ``max_deviation_m`` is the largest distance of
    the sampled motion (x, y, z) from the waypoint polyline; ``limits`` those it was planned
    with (the default for ``stopping``).
    """

    def __init__(
        self,
        segments: Sequence[ruckig.Trajectory],
        waypoints: np.ndarray,
        max_deviation_m: float | None = None,
        limits: MotionLimits | None = None,
    ) -> None:
        if not segments:
            raise MotionError("a trajectory needs at least one segment")
        self._segments = list(segments)
        durations = [float(s.duration) for s in self._segments]
        self._ends = list(np.cumsum(durations))
        self._starts = [0.0, *self._ends[:-1]]
        self.waypoints = np.array(waypoints, dtype=float)
        self.limits = limits
        self.start = self.sample(0.0).position
        self.goal = np.array(self._segments[-1].at_time(durations[-1])[0])
        if max_deviation_m is None:
            positions = self.samples(1.0 / DEVIATION_SAMPLE_STEP_S).position
            max_deviation_m = float(distance_to_polyline(positions[:, :3], self.waypoints[:, :3]).max())
        self.max_deviation_m = max_deviation_m

    @property
    def duration(self) -> float:
        """Total time (s)."""
        return self._ends[-1]

    @property
    def segment_durations(self) -> np.ndarray:
        return np.diff([0.0, *self._ends])

    def sample(self, t: float) -> TrajectorySample:
        """The state at time ``t`` (s); before 0 it is the start, after the end the final state."""
        t = min(max(float(t), 0.0), self.duration)
        index = min(bisect.bisect_left(self._ends, t), len(self._segments) - 1)
        p, v, a = self._segments[index].at_time(t - self._starts[index])
        return TrajectorySample(t, np.array(p), np.array(v), np.array(a))

    def sample_times(self, rate_hz: float) -> np.ndarray:
        """Times 0, 1/rate, 2/rate, … up to the duration, with the end time appended so the
        last command is exactly the goal."""
        if not (math.isfinite(rate_hz) and rate_hz > 0):
            raise MotionError(f"sampling rate must be positive, got {rate_hz!r} Hz")
        step = 1.0 / rate_hz
        times = np.arange(int(math.floor(self.duration / step + 1e-9)) + 1) * step
        if self.duration - times[-1] > 1e-9:
            times = np.append(times, self.duration)
        return times

    def samples(self, rate_hz: float) -> TrajectorySamples:
        """The whole trajectory at ``rate_hz`` (e.g. the simulator step, 125 Hz or 500 Hz)."""
        times = self.sample_times(rate_hz)
        p, v, a = [], [], []
        index = 0
        last = len(self._segments) - 1
        for t in times:
            while index < last and t > self._ends[index]:
                index += 1
            pi, vi, ai = self._segments[index].at_time(min(t, self._ends[index]) - self._starts[index])
            p.append(pi)
            v.append(vi)
            a.append(ai)
        return TrajectorySamples(times, np.array(p), np.array(v), np.array(a))

    def position_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The lowest and highest position each axis reaches (exact, from ruckig's extrema)."""
        lows = [[e.min for e in s.position_extrema] for s in self._segments]
        highs = [[e.max for e in s.position_extrema] for s in self._segments]
        return np.min(lows, axis=0), np.max(highs, axis=0)

    def stopping(self, t: float, limits: MotionLimits | None = None) -> Trajectory:
        """A new trajectory from the state at time ``t`` to rest, as fast as ``limits`` allow.

        ``limits`` default to the ones this trajectory was planned with. The new trajectory's
        time starts at 0; its ``max_deviation_m`` is measured against this trajectory's
        waypoints, so a backend can tell how far the stop left the planned path.
        """
        limits = limits or self.limits or MotionLimits()
        state = self.sample(t)
        segment = SegmentSolver(limits).stop((state.position, state.velocity, state.acceleration))
        return Trajectory([segment], self.waypoints, limits=limits)
