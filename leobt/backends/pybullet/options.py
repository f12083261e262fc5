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
- ``rolling_friction_m`` 1.5 mm on a round rod's segments: the torque that resists a capsule
  rolling, per newton pressing it (Bullet combines it with the other body's friction). A foam
  rod meets the floor, the walls and its own turns over a flattened patch, not at a line, and
  rolling it drags that patch round; a capsule rolls free, and a turn pressed sideways against
  the next one rolls up onto it. 1.5 mm is the patch's half-width where packed turns press each
  other (Hertz, a ≈ sqrt(4·q·R/(π·E*)), for PEF at q ≈ 100 N/m: a turn's relaxed bending
  moment, ~1 N·m, over ~0.1 m of contact; 3.8 mm under a 20 N press of the 30 mm jaws, 0.06 mm
  under the rod's own weight). MuJoCo's box contacts (docs/mujoco.md) stand for the same patch
  and resist a roll up to a half-width of 19 mm. A square section (a box) has its patch.
  Measured on the PyBullet matrix (2 seeds, session 14): 27 → 31 of 50, SCF-830's three runs
  that ended at e 27-29 mm now 17.9-18.8; one run lost (PEF-558 in 270x207x80, seed 1); the
  real-time factor 3.4 → 2.7.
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
    rolling_friction_m: float = 0.0015
    softbody_cells: int = 2
    softbody_dt: float = 1.0 / 1000


NON_NEGATIVE = ("linear_damping", "angular_damping", "grasp_friction_torque_nm", "rolling_friction_m")
"""Options that may be 0 (no drag, a free hinge, no rolling resistance), never negative."""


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
        if key in NON_NEGATIVE:
            if not value >= 0:
                raise PyBulletOptionError(f"pybullet: option {key!r} must be >= 0, got {value!r}")
        elif not value > 0:
            raise PyBulletOptionError(f"pybullet: option {key!r} must be positive, got {value!r}")
        values[key] = kind(value)
    if values.get("segments", 2) < 2:
        raise PyBulletOptionError("pybullet: option 'segments' must be at least 2")
    if values.get("inertia_scale", 1.0) < 1.0:
        raise PyBulletOptionError("pybullet: option 'inertia_scale' must be >= 1 (it only ever raises inertia)")
    return PyBulletOptions(**values)
