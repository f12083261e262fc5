"""The PyBullet engine options a scenario may set under its ``pybullet:`` key, checked once.

Every numerical device is set here with its reason; none changes a static shape (see
leobt.backends.sim.rod and docs/simulation.md):

- ``dt`` 1/480 s with ``inertia_scale`` 100: the explicit bending springs of the stiffest rod
  (PEF) need dt ≲ 0.3·sqrt(Is·I/k); Is = 100 makes 1/480 s stable for 20 segments.
- ``control_hz`` 30: one tree tick is dt·(480/30) = 16 physics steps; trajectories are sampled
  at every step, so the arms move as smoothly as the physics.
- ``linear_damping`` 10 /s (Bullet's drag on the segments, force m·c·v·(1+|v|)): it damps the
  foam's pendulum swings the way air and internal friction do, limits free fall to ~1 m/s
  (the arms move at <= 0.25 m/s), and vanishes at rest.
- ``angular_damping`` 0.1 /s before inertia scaling, divided by Is so the drag torque is the
  same as without scaling.
- ``solver_iterations`` 50: fewer let a grasped chain sag at its constraints.
- ``grasp_friction_torque_nm`` 0.03: the moment above which a held rod turns in the jaws about
  their closing axis, the two pads' torsional friction 2·μ·N·(2/3)·a ≈ 0.027 N·m (μ 0.8, a 5 N
  squeeze, 5 mm patches), as the MuJoCo backend's: a short rod's weight over a lever does not
  turn it, a stiff rod's bending moments over a rim (~1 N·m) do; 0 is a free hinge.
- ``softbody_cells`` 2 cells across the section and ``softbody_dt`` 1/1000 s for the
  deformable model (finer meshes bend closer to theory but run several times slower).

``dt`` is an upper bound: the backend takes the largest step that divides the control period
and stays below the rod's stable step (leobt.backends.sim.rod), so stiff short rods get smaller
steps.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from leobt.backends.sim.stepping import ControlStepping
from leobt.errors import LeobtError, did_you_mean


class PyBulletOptionError(LeobtError):
    """A ``pybullet:`` option of a scenario that is unknown or out of range."""


@dataclass(frozen=True)
class PyBulletOptions(ControlStepping):
    """Engine settings; defaults measured to hold for every catalog material (bench/fidelity.py)."""

    segments: int = 20
    dt: float = 1.0 / 480
    control_hz: float = 30.0
    inertia_scale: float = 100.0
    linear_damping: float = 10.0
    angular_damping: float = 0.1
    solver_iterations: int = 50
    friction: float = 0.8
    grasp_friction_torque_nm: float = 0.03
    softbody_cells: int = 2
    softbody_dt: float = 1.0 / 1000


def options_from_mapping(data: dict[str, Any] | None, overrides: dict[str, Any] | None = None) -> PyBulletOptions:
    """Options from a scenario's ``pybullet:`` mapping (and keyword overrides), each one checked."""
    merged = {**(data or {}), **(overrides or {})}
    known = {f.name: f for f in fields(PyBulletOptions)}
    values: dict[str, Any] = {}
    for key, value in merged.items():
        if key not in known:
            raise PyBulletOptionError(f"pybullet: unknown option {key!r}{did_you_mean(key, known)}; known: {', '.join(known)}")
        kind = int if known[key].type in ("int", int) else float
        if isinstance(value, bool) or not isinstance(value, (int, float)) or (kind is int and int(value) != value):
            raise PyBulletOptionError(f"pybullet: option {key!r} must be {'an integer' if kind is int else 'a number'}, got {value!r}")
        if not value > 0 and key not in ("linear_damping", "angular_damping", "grasp_friction_torque_nm"):
            raise PyBulletOptionError(f"pybullet: option {key!r} must be positive, got {value!r}")
        values[key] = kind(value)
    if values.get("segments", 2) < 2:
        raise PyBulletOptionError("pybullet: option 'segments' must be at least 2")
    if values.get("inertia_scale", 1.0) < 1.0:
        raise PyBulletOptionError("pybullet: option 'inertia_scale' must be >= 1 (it only ever raises inertia)")
    return PyBulletOptions(**values)
