"""Guards: the object's state checked every control period, so a wrong simulation never passes.

Each check reads the object's centre line (segment end points) and its velocities, as any
engine gives them, and returns a message saying what happened and where, or None:

- NaN or infinite positions or velocities;
- exploding speeds (the object moving faster than anything in the task can move it);
- the object into the table top (within the table's footprint) or into a box wall deeper than
  a tolerance (by default half the object's radius), measured from the centre line sampled
  finer than the radius, so a thin wall cannot slip between two samples. The object is taken
  as a capsule whose rounded ends end at the object's ends (PyBullet's rod is that shape): the
  union of spheres of radius r centred on the centre line from r after its start to r before
  its end. So a rod end standing square against a wall is read as touching it, not inside.

A gripper is checked by each engine against the same tolerance, ``GRIPPER_PENETRATION_M``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from leobt.catalog import Box
from leobt.scenario import TableSpec

GRIPPER_PENETRATION_M = 0.003
"""How far a gripper may be driven into the table, a wall or the other gripper before it counts
as a collision: a light touch (closed jaws pressing a rod on the floor graze it) is not one."""


@dataclass(frozen=True)
class GuardLimits:
    """Thresholds of the guards; ``penetration_m`` None means half the object's radius."""

    max_speed_m_s: float = 10.0
    max_angular_speed_rad_s: float = 200.0
    penetration_m: float | None = None


@dataclass(frozen=True)
class Slab:
    """An axis-aligned solid box of the cell (a wall), in the box frame."""

    name: str
    lower: np.ndarray
    upper: np.ndarray


def box_walls(box: Box, thickness_m: float) -> tuple[Slab, ...]:
    """The four walls of the box B as slabs outside its inner faces, from z = 0 to h_B."""
    return tuple(Slab(name, np.array(lower), np.array(upper)) for name, lower, upper in box.wall_slabs(thickness_m))


def mm_text(point) -> str:
    """A point in metres as the messages print it: ``[x, y, z] mm``."""
    return "[" + ", ".join(f"{v * 1e3:.0f}" for v in point) + "] mm"


def sample_centreline(nodes: np.ndarray, spacing_m: float) -> np.ndarray:
    """Points along the polyline through ``nodes``, no farther apart than ``spacing_m``."""
    nodes = np.asarray(nodes, dtype=float)
    lengths = np.linalg.norm(np.diff(nodes, axis=0), axis=1)
    per_edge = max(1, int(math.ceil(float(np.max(lengths, initial=0.0)) / spacing_m)))
    fractions = np.arange(per_edge) / per_edge
    inner = nodes[:-1, None, :] + fractions[None, :, None] * (nodes[1:] - nodes[:-1])[:, None, :]
    return np.vstack([inner.reshape(-1, 3), nodes[-1:]])


def capsule_spheres(nodes: np.ndarray, radius_m: float) -> tuple[np.ndarray, float]:
    """Sphere centres (every r/2 along the centre line, none nearer an end than r) and their
    radius r: the object as a capsule ending at its ends (an object shorter than 2r is one sphere)."""
    points = sample_centreline(nodes, radius_m / 2)
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    radius = min(radius_m, along[-1] / 2)
    inset = np.clip(along, radius, along[-1] - radius)
    return np.column_stack([np.interp(inset, along, points[:, axis]) for axis in range(3)]), radius


def check_finite(nodes: np.ndarray, velocities: np.ndarray, angular: np.ndarray | None = None) -> str | None:
    """A message when any position or velocity of the object is NaN or infinite."""
    for what, values in (("position", nodes), ("velocity", velocities), ("angular velocity", angular)):
        if values is None:
            continue
        bad = ~np.isfinite(np.asarray(values, dtype=float)).all(axis=-1)
        if bad.any():
            return f"the object's {what} is not finite (NaN or infinite) at point {int(np.flatnonzero(bad)[0])}"
    return None


def check_speed(velocities: np.ndarray, limits: GuardLimits, angular: np.ndarray | None = None) -> str | None:
    """A message when the object moves (or spins) faster than the limits: the simulation exploded."""
    speeds = np.linalg.norm(np.asarray(velocities, dtype=float), axis=1)
    worst = int(np.argmax(speeds))
    if speeds[worst] > limits.max_speed_m_s:
        return (
            f"the object exploded: segment {worst} moves at {speeds[worst]:.1f} m/s "
            f"(limit {limits.max_speed_m_s:g} m/s)"
        )
    if angular is not None:
        spins = np.linalg.norm(np.asarray(angular, dtype=float), axis=1)
        worst = int(np.argmax(spins))
        if spins[worst] > limits.max_angular_speed_rad_s:
            return (
                f"the object exploded: segment {worst} spins at {spins[worst]:.0f} rad/s "
                f"(limit {limits.max_angular_speed_rad_s:g} rad/s)"
            )
    return None


def _tolerance(radius_m: float, limits: GuardLimits) -> float:
    """How deep the object's surface may go into the table or a wall: half its radius by default."""
    return radius_m / 2 if limits.penetration_m is None else limits.penetration_m


def check_table(nodes: np.ndarray, radius_m: float, table: TableSpec, limits: GuardLimits) -> str | None:
    """A message when the object's surface is deeper than the tolerance into the table top z = 0."""
    tolerance = _tolerance(radius_m, limits)
    points, radius = capsule_spheres(nodes, radius_m)
    c, s = math.cos(table.yaw_rad), math.sin(table.yaw_rad)
    relative = points[:, :2] - np.asarray(table.center_xy_m)
    local = np.column_stack([c * relative[:, 0] + s * relative[:, 1], -s * relative[:, 0] + c * relative[:, 1]])
    over = (np.abs(local) <= np.asarray(table.size_xy_m) / 2).all(axis=1)
    depth = np.where(over & (points[:, 2] > -table.thickness_m), radius - points[:, 2], -np.inf)
    worst = int(np.argmax(depth))
    if depth[worst] > tolerance:
        return (
            f"the object went {depth[worst] * 1e3:.1f} mm into the table at {mm_text(points[worst])} "
            f"(tolerance {tolerance * 1e3:.1f} mm)"
        )
    return None


def check_walls(nodes: np.ndarray, radius_m: float, walls: tuple[Slab, ...], limits: GuardLimits) -> str | None:
    """A message when the object's surface is deeper than the tolerance into a box wall."""
    tolerance = _tolerance(radius_m, limits)
    points, radius = capsule_spheres(nodes, radius_m)
    for wall in walls:
        outside = np.maximum(np.maximum(wall.lower - points, points - wall.upper), 0.0)
        depth = radius - np.linalg.norm(outside, axis=1)
        worst = int(np.argmax(depth))
        if depth[worst] > tolerance:
            return (
                f"the object went {depth[worst] * 1e3:.1f} mm into the box's {wall.name} at "
                f"{mm_text(points[worst])} (tolerance {tolerance * 1e3:.1f} mm)"
            )
    return None
