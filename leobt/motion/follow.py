"""The paper's Hover-follow path, and the straight moves of the other primitives.

Hover (paper, "Path planning for robots following the object"): the skeleton P^O may stand
higher than the box, so a move at constant height can hit the object. The arm instead goes
to the nearest point above the object, then follows the object's curve at Δh above it until
it is above the target p^G. Placing uses the same follow mode along the template P*.

Collisions are avoided by construction:

- along the curve, each waypoint is Δh above the highest curve point between its neighbours,
  so the straight piece between two waypoints is at least Δh above the curve it spans (the
  last waypoint is exactly the paper's target z* + Δh);
- where the tool passes within ``tool_radius_m + wall_clearance_m`` (horizontally) of a wall,
  both ends of that piece are raised to the rim h_B plus ``wall_clearance_m``;
- the transit from the current pose to the entry point goes straight when it stays Δh/2
  above every curve point within Δh of it (and clears the walls), else it rises first, goes
  across at that height, then descends onto the entry point.

``hover_follow`` plans the trajectory and checks its clearance from the object and the walls.
"""

from __future__ import annotations

import math

import numpy as np

from leobt.catalog import WALL_THICKNESS_M, Box
from leobt.motion.clearance import check_clearance, distance_to_walls
from leobt.motion.errors import MotionError
from leobt.motion.limits import MotionLimits
from leobt.motion.planning import DEFAULT_MAX_DEVIATION_M, point_to_point, through_waypoints
from leobt.motion.trajectory import Trajectory
from leobt.motion.workspace import Workspace

DEFAULT_WALL_CLEARANCE_M = 0.01
DEFAULT_SPACING_M = 0.02
"""Arc-length spacing (m) of the follow waypoints along the curve."""

_TRANSIT_STEP_M = 0.005


def hover_follow_waypoints(
    current: np.ndarray,
    curve: np.ndarray,
    target_index: int,
    hover_height_m: float,
    box: Box,
    yaw: float | np.ndarray,
    *,
    wall_clearance_m: float = DEFAULT_WALL_CLEARANCE_M,
    wall_thickness_m: float = WALL_THICKNESS_M,
    tool_radius_m: float = 0.0,
    spacing_m: float = DEFAULT_SPACING_M,
    entry_index: int | None = None,
    obstacles: np.ndarray | None = None,
) -> np.ndarray:
    """Waypoints (N, 4) from ``current`` [x, y, z, θ] to Δh above ``curve[target_index]``.

    ``curve`` (K, 3) is the skeleton's centre line or the template, in the box frame, in
    order; ``yaw`` is one θ for the whole follow or one per curve point (K,). The follow
    starts above the curve point nearest (horizontally) to the current position, or above
    ``entry_index`` when given. ``obstacles`` (k, 4) are x, y, radius and the least tool height
    within that radius (the other arm's gripper): pieces passing within it go over it, but for
    the target itself, which the Hover must reach.
    """
    pose = np.asarray(current, dtype=float).reshape(-1)
    points = np.atleast_2d(np.asarray(curve, dtype=float))
    if pose.shape != (4,) or not np.isfinite(pose).all():
        raise MotionError(f"the current pose must be a finite [x, y, z, θ], got {current!r}")
    if points.ndim != 2 or points.shape[1] != 3 or len(points) == 0 or not np.isfinite(points).all():
        raise MotionError(f"the curve must be a finite (K, 3) array of points, got shape {points.shape}")
    count = len(points)
    for name, index in (("target", target_index), ("entry", entry_index)):
        if index is not None and not -count <= index < count:
            raise MotionError(f"the {name} index {index} is outside the curve's {count} points")
    if not (math.isfinite(hover_height_m) and hover_height_m > 0):
        raise MotionError(f"the hover height Δh must be positive, got {hover_height_m!r} m")
    if not spacing_m > 0:
        raise MotionError(f"the waypoint spacing must be positive, got {spacing_m!r} m")
    yaws = _curve_yaw(yaw, count)
    target = target_index % count
    entry = _nearest(points, pose) if entry_index is None else entry_index % count
    rim = box.height_m + wall_clearance_m
    band = tool_radius_m + wall_clearance_m
    blocked = np.empty((0, 4)) if obstacles is None else np.asarray(obstacles, dtype=float).reshape(-1, 4)
    follow = _lift_over_walls(_follow(points, yaws, entry, target, hover_height_m, spacing_m), box, rim, band, wall_thickness_m)
    follow = _lift_over_obstacles(follow, blocked)
    transit = _transit(pose, follow[0], points, hover_height_m, box, rim, band, wall_thickness_m, blocked)
    return np.vstack([transit[:-1], follow])


def hover_follow(
    current: np.ndarray,
    curve: np.ndarray,
    target_index: int,
    hover_height_m: float,
    box: Box,
    yaw: float | np.ndarray,
    limits: MotionLimits | None = None,
    *,
    max_deviation_m: float = DEFAULT_MAX_DEVIATION_M,
    workspace: Workspace | None = None,
    wall_clearance_m: float = DEFAULT_WALL_CLEARANCE_M,
    wall_thickness_m: float = WALL_THICKNESS_M,
    tool_radius_m: float = 0.0,
    spacing_m: float = DEFAULT_SPACING_M,
    entry_index: int | None = None,
    obstacles: np.ndarray | None = None,
) -> Trajectory:
    """The Hover primitive's trajectory along ``hover_follow_waypoints``, checked before it
    is returned: it keeps Δh/2 from the curve and ``wall_clearance_m`` from the walls (less
    the deviation bound), or, when the arm starts closer (an assistant pressing the object),
    as much as its rise straight up by Δh keeps: lifting off a press passes the centre line."""
    path = hover_follow_waypoints(
        current,
        curve,
        target_index,
        hover_height_m,
        box,
        yaw,
        wall_clearance_m=wall_clearance_m,
        wall_thickness_m=wall_thickness_m,
        tool_radius_m=tool_radius_m,
        spacing_m=spacing_m,
        entry_index=entry_index,
        obstacles=obstacles,
    )
    trajectory = through_waypoints(path, limits, max_deviation_m, workspace)
    report = check_clearance(trajectory, curve, box, wall_thickness_m)
    lift_off = path[0, :3] + np.outer(np.linspace(0.0, hover_height_m, 17), [0.0, 0.0, 1.0])
    start = check_clearance(lift_off, curve, box, wall_thickness_m)
    report.require(
        min(hover_height_m / 2, start.object_m) - max_deviation_m - 1e-6,
        min(wall_clearance_m, start.wall_m) - max_deviation_m - 1e-6,
    )
    return trajectory


def vertical_move(
    pose: np.ndarray,
    z: float,
    limits: MotionLimits | None = None,
    workspace: Workspace | None = None,
) -> Trajectory:
    """Approach, Fix and Leave: a straight move to height ``z`` keeping x, y and θ."""
    start = np.asarray(pose, dtype=float).reshape(-1)
    goal = start.copy()
    goal[2] = z
    return point_to_point(start, goal, limits, workspace)


def reset_waypoints(
    current: np.ndarray,
    initial: np.ndarray,
    box: Box,
    wall_clearance_m: float = DEFAULT_WALL_CLEARANCE_M,
    travel_height_m: float = 0.0,
    obstacles: np.ndarray | None = None,
) -> np.ndarray:
    """Reset: up first, across, then down to the initial pose x(t0) (or any goal), so the tool
    passes above the rims (h_B + clearance), both poses' heights and ``travel_height_m``
    whatever the walls in between, and over the ``obstacles`` (as in hover_follow_waypoints)
    its crossing passes."""
    start = np.asarray(current, dtype=float).reshape(-1)
    goal = np.asarray(initial, dtype=float).reshape(-1)
    blocked = np.empty((0, 4)) if obstacles is None else np.asarray(obstacles, dtype=float).reshape(-1, 4)
    crossing = start[:2] + np.linspace(0.0, 1.0, 33)[:, None] * (goal[:2] - start[:2])
    safe = max(start[2], goal[2], box.height_m + wall_clearance_m, travel_height_m,
               float(_obstacle_height(crossing, blocked).max(initial=-np.inf)))
    path = [start, [*start[:2], safe, start[3]], [*goal[:2], safe, goal[3]], goal]
    return _distinct(np.array(path, dtype=float))


def _curve_yaw(yaw: float | np.ndarray, count: int) -> np.ndarray:
    values = np.asarray(yaw, dtype=float)
    if values.ndim == 0:
        return np.full(count, float(values))
    if values.shape != (count,) or not np.isfinite(values).all():
        raise MotionError(f"yaw must be one angle or one per curve point ({count}), got shape {values.shape}")
    return np.unwrap(values)


def _nearest(points: np.ndarray, pose: np.ndarray) -> int:
    """The curve point nearest to the pose in the horizontal plane: the paper's entry point."""
    return int(np.argmin(np.linalg.norm(points[:, :2] - pose[:2], axis=1)))


def _follow(points: np.ndarray, yaws: np.ndarray, entry: int, target: int, hover: float, spacing: float) -> np.ndarray:
    """Waypoints along the curve from above ``entry`` to above ``target``, ``spacing`` apart
    in arc length; each Δh above the highest curve point between its neighbours."""
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    s_from, s_to = arc[entry], arc[target]
    steps = max(1, math.ceil(abs(s_to - s_from) / spacing))
    s = np.linspace(s_from, s_to, steps + 1) if entry != target else np.array([s_from])
    xy = np.column_stack([np.interp(s, arc, points[:, 0]), np.interp(s, arc, points[:, 1])])
    z_curve = np.interp(s, arc, points[:, 2])
    heights = np.empty(len(s))
    for k in range(len(s)):
        low, high = sorted((s[max(k - 1, 0)], s[min(k + 1, len(s) - 1)]))
        inside = points[(arc >= low) & (arc <= high), 2]
        neighbours = z_curve[max(k - 1, 0) : k + 2]
        heights[k] = max(neighbours.max(), inside.max(initial=-np.inf)) + hover
    heights[-1] = z_curve[-1] + hover  # the Hover target itself: u = [x*, y*, z* + Δh, θ*]
    return np.column_stack([xy, heights, np.interp(s, arc, yaws)])


def _transit(
    pose: np.ndarray,
    entry: np.ndarray,
    points: np.ndarray,
    hover: float,
    box: Box,
    rim: float,
    band: float,
    wall_thickness: float,
    obstacles: np.ndarray,
) -> np.ndarray:
    """Waypoints from the current pose to the entry waypoint: straight when that is clear,
    else up, across at the height that clears everything below, and down."""
    length = float(np.linalg.norm(entry[:3] - pose[:3]))
    fractions = np.linspace(0.0, 1.0, max(2, math.ceil(length / _TRANSIT_STEP_M) + 1))
    leg = pose[:3] + fractions[:, None] * (entry[:3] - pose[:3])
    required = np.maximum(_required_height(leg[:, :2], points, hover, box, rim, band, wall_thickness),
                          _obstacle_height(leg[:, :2], obstacles))
    if (leg[:, 2] >= required - 1e-9).all():
        return np.array([pose, entry])
    level = max(pose[2], entry[2], float(required.max()))
    path = [pose, [*pose[:2], level, pose[3]], [*entry[:2], level, entry[3]], entry]
    return _distinct(np.array(path, dtype=float))


def _required_height(
    xy: np.ndarray, points: np.ndarray, hover: float, box: Box, rim: float, band: float, wall_thickness: float
) -> np.ndarray:
    """Lowest safe tool height over each (n, 2) position: Δh/2 above any curve point within
    Δh horizontally, and above the rim near a wall."""
    horizontal = np.linalg.norm(xy[:, None, :] - points[None, :, :2], axis=2)
    near = np.where(horizontal <= hover, points[None, :, 2] + hover / 2, -np.inf).max(axis=1)
    over_wall = _near_wall(xy, box, band, wall_thickness)
    return np.maximum(near, np.where(over_wall, rim, -np.inf))


def _obstacle_height(xy: np.ndarray, obstacles: np.ndarray) -> np.ndarray:
    """The least tool height over each (n, 2) position that clears the obstacles (−inf: none near)."""
    if len(obstacles) == 0:
        return np.full(len(xy), -np.inf)
    horizontal = np.linalg.norm(xy[:, None, :] - obstacles[None, :, :2], axis=2)
    return np.where(horizontal <= obstacles[None, :, 2], obstacles[None, :, 3], -np.inf).max(axis=1)


def _near_wall(xy: np.ndarray, box: Box, band: float, wall_thickness: float) -> np.ndarray:
    """Whether each (n, 2) position is within ``band`` of a wall's footprint."""
    flat = np.column_stack([xy, np.full(len(xy), box.height_m / 2)])
    return distance_to_walls(flat, box, wall_thickness) <= band


def _lift_pieces(path: np.ndarray, least_height, keep_target: bool) -> np.ndarray:
    """Raise both ends of every piece to the ``least_height`` (a function of (n, 2) positions
    giving one height, −inf where nothing is near) of the positions it passes; with
    ``keep_target`` the last waypoint, the Hover's target, is left where it is."""
    out = path.copy()
    fractions = np.linspace(0.0, 1.0, 9)
    for k in range(len(out) - 1):
        xy = out[k, :2] + fractions[:, None] * (out[k + 1, :2] - out[k, :2])
        ends = slice(k, k + 1) if keep_target and k + 2 == len(out) else slice(k, k + 2)
        out[ends, 2] = np.maximum(out[ends, 2], least_height(xy))
    return out


def _lift_over_obstacles(path: np.ndarray, obstacles: np.ndarray) -> np.ndarray:
    """Raise the pieces passing within an obstacle's radius to its height, all but the target
    (a target within an obstacle cannot be helped)."""
    if len(obstacles) == 0:
        return path
    return _lift_pieces(path, lambda xy: float(_obstacle_height(xy, obstacles).max()), keep_target=True)


def _lift_over_walls(path: np.ndarray, box: Box, rim: float, band: float, wall_thickness: float) -> np.ndarray:
    """Raise both ends of every piece that passes near a wall to the rim height."""
    return _lift_pieces(path, lambda xy: rim if _near_wall(xy, box, band, wall_thickness).any() else -np.inf, keep_target=False)


def _distinct(path: np.ndarray) -> np.ndarray:
    keep = np.ones(len(path), dtype=bool)
    keep[1:] = np.linalg.norm(np.diff(path, axis=0), axis=1) > 1e-9
    return path[keep]
