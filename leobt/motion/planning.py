"""Point-to-point and multi-waypoint trajectories: segments chained with pass-through states.

``through_waypoints`` does not stop at every waypoint: each interior waypoint is passed with
a velocity and acceleration derived from the path (see ``pass_through``). The chaining then
enforces the deviation bound: every segment is sampled, and where the motion leaves the
waypoint polyline by more than the bound, the pass-through speeds at both ends of that segment
are halved (acceleration quartered) and the neighbouring segments recomputed, down to a full
stop, where a segment is a phase-synchronised straight line. Everything is checked before a
trajectory is returned, so nothing moves on a plan that breaks a limit or the workspace.
"""

from __future__ import annotations

import math

import numpy as np
import ruckig

from leobt.motion.angles import nearest_equivalent, unwrap_waypoints
from leobt.motion.errors import MotionError
from leobt.motion.limits import MotionLimits
from leobt.motion.pass_through import PassThrough
from leobt.motion.polyline import distances_to_pieces
from leobt.motion.solver import SegmentSolver, StraightSegment
from leobt.motion.trajectory import Trajectory
from leobt.motion.workspace import Workspace

DEFAULT_MAX_DEVIATION_M = 0.003
"""How far (m) a chained motion may leave its waypoint polyline unless told otherwise."""

_MIN_PASS_SPEED = 1e-4
"""Below this speed (m/s) a pass-through waypoint becomes a stop."""

_MAX_ROUNDS = 60

_LATE_FACTOR = 0.8
"""A segment slower than rest to rest (within the bound) has its end speeds scaled by this:
a gentler step than a deviation's halving, as a blocked interval often clears with less."""

DEVIATION_SAG_M = 5e-5
"""How far (m) the motion may sag from the chord between two deviation samples: sets the
sampling step, and is added to the sampled bound so the reported deviation is an upper bound."""


def point_to_point(
    start: np.ndarray,
    goal: np.ndarray,
    limits: MotionLimits | None = None,
    workspace: Workspace | None = None,
) -> Trajectory:
    """A rest-to-rest straight-line motion from ``start`` to ``goal`` [x, y, z, θ].

    All axes are phase-synchronised, so the tool moves on the straight line; θ turns the
    short way (the goal's θ is replaced by its equivalent nearest to the start's).
    """
    start = _pose(start, "start")
    goal = _pose(goal, "goal")
    goal[3] = nearest_equivalent(start[3], goal[3])
    return through_waypoints(np.stack([start, goal]), limits, workspace=workspace)


def through_waypoints(
    waypoints: np.ndarray,
    limits: MotionLimits | None = None,
    max_deviation_m: float = DEFAULT_MAX_DEVIATION_M,
    workspace: Workspace | None = None,
    *,
    stop_at_waypoints: bool = False,
) -> Trajectory:
    """A trajectory through (N, 4) waypoints that stays within ``max_deviation_m`` of their
    polyline, at rest only at the ends (or at every waypoint with ``stop_at_waypoints``,
    the baseline the benchmark compares with).

    Raises MotionError, before anything moves, for bad waypoints, a waypoint or an overshoot
    outside ``workspace``, or a bound the chaining cannot keep.
    """
    limits = MotionLimits() if limits is None else limits
    if not (math.isfinite(max_deviation_m) and max_deviation_m >= 0):
        raise MotionError(f"the deviation bound must be a non-negative length, got {max_deviation_m!r} m")
    path = _distinct(unwrap_waypoints(_waypoints(waypoints)))
    if workspace is not None:
        workspace.check(path, "waypoint")
    solver = SegmentSolver(limits)
    if len(path) == 1:
        segment = solver.between((path[0], np.zeros(4), np.zeros(4)), (path[0], np.zeros(4), np.zeros(4)))
        return Trajectory([segment], path, 0.0, limits)
    segments, deviation = _chain(solver, path, limits, max_deviation_m, stop_at_waypoints)
    trajectory = Trajectory(segments, path, deviation, limits)
    if workspace is not None:
        low, high = trajectory.position_bounds()
        workspace.check(low, "lowest point of the planned motion")
        workspace.check(high, "highest point of the planned motion")
    return trajectory


def _chain(
    solver: SegmentSolver,
    path: np.ndarray,
    limits: MotionLimits,
    bound: float,
    stop_at_waypoints: bool,
) -> tuple[list[ruckig.Trajectory], float]:
    """Compute every segment and lower pass-through speeds until each keeps the bound.

    A segment also fails when it takes longer than the same segment from rest to rest: ruckig
    then had to go round a blocked interval (states it cannot join in the profile's time), and
    slower pass-through states join sooner. So no segment is slower than stopping would be.
    The profile's duration is only asked as a minimum up to a lower bound of the rest-to-rest
    time, so the minimum alone never makes a segment fail; the exact rest-to-rest time is
    computed only for a segment that lasts longer than that bound.

    A failing segment's end speeds are halved. A segment that fails again with its deviation
    (or its excess over the rest-to-rest time) down by less than a quarter does not owe the
    failure to its speeds, e.g. a long time-synchronised move from rest whose axes curve away
    from the line: its ends are stopped at once.
    """
    count = len(path) - 1
    geometry = PassThrough(path, limits, bound)
    cap = np.zeros(count + 1) if stop_at_waypoints else np.full(count + 1, np.inf)
    speed = geometry.speeds(cap)
    velocity, acceleration = geometry.states(speed)
    durations = geometry.durations(speed)
    rest_floor = _rest_duration_lower_bounds(path, limits)
    rest_duration: dict[int, float] = {}
    sag_accel = float(np.linalg.norm(limits.max_acceleration[:3]))
    segments: list[ruckig.Trajectory] = [None] * count  # type: ignore[list-item]
    deviation = np.zeros(count)
    excess = np.zeros(count)  # how far past its bound (m) or its rest-to-rest time (s) a segment is
    dirty = set(range(count))
    tolerance = bound + 1e-9
    for _ in range(_MAX_ROUNDS):
        failing = []
        for k in sorted(dirty):
            moving = speed[k] > 0 and speed[k + 1] > 0
            segments[k] = solver.between(
                (path[k], velocity[k], acceleration[k]),
                (path[k + 1], velocity[k + 1], acceleration[k + 1]),
                min(durations[k], rest_floor[k]) if moving else None,
            )
            deviation[k] = _segment_deviation(segments[k], path, k, sag_accel)
            late = 0.0
            if segments[k].duration > rest_floor[k] + 1e-9:
                if k not in rest_duration:
                    rest_duration[k] = solver.straight(path[k], path[k + 1]).duration
                late = segments[k].duration - rest_duration[k]
            if deviation[k] > tolerance or late > 1e-9:
                previous = excess[k]
                excess[k] = max(deviation[k] - bound, late)
                failing.append((k, previous > 0 and excess[k] > 0.75 * previous, deviation[k] > tolerance))
            else:
                excess[k] = 0.0
        if not failing:
            return segments, float(deviation.max())
        for k, stubborn, deviates in failing:
            if speed[k] <= 0 and speed[k + 1] <= 0:
                raise MotionError(
                    f"segment {k} from waypoint {k} to {k + 1} leaves the path by "
                    f"{deviation[k] * 1e3:.2f} mm even at rest at both ends (bound {bound * 1e3:.2f} mm)"
                )
            factor = 0.5 if deviates else _LATE_FACTOR
            for i in (k, k + 1):
                cap[i] = 0.0 if stubborn or speed[i] * factor < _MIN_PASS_SPEED else speed[i] * factor
        speed = geometry.speeds(cap)
        durations = geometry.durations(speed)
        new_velocity, new_acceleration = geometry.states(speed)
        changed = np.flatnonzero((new_velocity != velocity).any(axis=1) | (new_acceleration != acceleration).any(axis=1))
        dirty = {j for i in changed for j in (i - 1, i) if 0 <= j < count}
        velocity, acceleration = new_velocity, new_acceleration
    raise MotionError(f"the chaining could not keep the path within {bound * 1e3:.2f} mm after {_MAX_ROUNDS} rounds")


def _rest_duration_lower_bounds(path: np.ndarray, limits: MotionLimits) -> np.ndarray:
    """For each segment, a lower bound (s) of its rest-to-rest straight move: the move along
    the line s ∈ [0, 1] takes at least 1/v, 2/√a (bang-bang acceleration) and (32/j)^(1/3)
    (bang-bang jerk), with each limit the tightest axis's limit divided by its share of Δ."""
    share = np.abs(np.diff(path, axis=0))
    with np.errstate(divide="ignore"):
        line = [np.min(np.where(share > 1e-12, limit / share, np.inf), axis=1) for limit in (limits.max_velocity, limits.max_acceleration, limits.max_jerk)]
    velocity, acceleration, jerk = line
    return np.maximum.reduce([1 / velocity, 2 / np.sqrt(acceleration), np.cbrt(32 / jerk)])


def _segment_deviation(segment: ruckig.Trajectory | StraightSegment, path: np.ndarray, k: int, sag_accel: float) -> float:
    """An upper bound (m) of segment k's distance from its piece of the polyline and the two
    neighbouring pieces (a pass-through corner may cut across from one to the next).

    The segment is sampled every h = √(8·sag/A), A the largest acceleration norm the limits
    allow. Between two samples the motion is within A·h²/8 (the sag) of their chord, and each
    piece's distance is convex along the chord, so on that interval the distance is at most
    the smallest, over the pieces, of the larger of the two samples' distances, plus the sag.
    A straight rest-to-rest segment lies on its own piece: 0.
    """
    duration = float(segment.duration)
    if duration <= 0 or isinstance(segment, StraightSegment):
        return 0.0
    steps = max(4, math.ceil(duration / math.sqrt(8 * DEVIATION_SAG_M / sag_accel)))
    step = duration / steps
    points = np.array([segment.at_time(t)[0][:3] for t in np.linspace(0.0, duration, steps + 1)])
    first, last = max(k - 1, 0), min(k + 2, len(path) - 1)
    distances = distances_to_pieces(points, path[first:last, :3], path[first + 1 : last + 1, :3])
    interval = np.maximum(distances[:-1], distances[1:]).min(axis=1)
    return float(interval.max()) + sag_accel * step**2 / 8


def _pose(value: np.ndarray, what: str) -> np.ndarray:
    pose = np.array(value, dtype=float).reshape(-1)
    if pose.shape != (4,) or not np.isfinite(pose).all():
        raise MotionError(f"{what} must be a finite pose [x, y, z, θ], got {value!r}")
    return pose


def _waypoints(value: np.ndarray) -> np.ndarray:
    path = np.array(value, dtype=float)
    if path.ndim != 2 or path.shape[1] != 4 or len(path) == 0:
        raise MotionError(f"waypoints must be an (N, 4) array of poses [x, y, z, θ], got shape {path.shape}")
    bad = np.argwhere(~np.isfinite(path))
    if len(bad):
        raise MotionError(f"waypoint {bad[0][0]} is not finite: {path[bad[0][0]].tolist()}")
    return path


def _distinct(path: np.ndarray) -> np.ndarray:
    """The path without consecutive repeats (a zero-length segment carries no motion)."""
    keep = np.ones(len(path), dtype=bool)
    keep[1:] = np.linalg.norm(np.diff(path, axis=0), axis=1) > 1e-9
    return path[keep]
