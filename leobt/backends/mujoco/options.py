"""The MuJoCo backend's engine options, read from a scenario's ``mujoco:`` section.

Defaults are the measured working point (docs/mujoco.md): the ``discrete`` integrator treats
the rod's joint springs implicitly, so the light foam chain needs neither tiny steps nor
inertia scaling; contacts and grasp welds use the stiff soft-constraint settings that held a
rod in the gripper within ~1.6 mm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

from leobt.backends.sim.stepping import ControlStepping
from leobt.errors import LeobtError, did_you_mean


class MuJoCoOptionError(LeobtError):
    """A ``mujoco:`` scenario option with an unknown name or a bad value."""


@dataclass(frozen=True)
class MuJoCoOptions(ControlStepping):
    """Engine settings (SI units); the names shared with PyBulletOptions mean the same.

    ``damping_time_s`` τ gives each rod joint a damping τ·k; ``linear_damping`` c (1/s) drags
    every segment with −c·m·v, as PyBullet's option of that name: air and the foam's internal
    friction, which keep a light rod's free end from whipping and limit its free fall to ~1 m/s;
    ``gripper_stroke_s`` is how long the fingers take from fully open to closed;
    ``grasp_friction_torque_nm`` is the moment above which a held rod turns in the jaws about
    their closing axis: the torsional friction of the two pads, 2·μ·N·(2/3)·a ≈ 0.027 N·m for
    μ 0.8, a 5 N squeeze (gentle on foam) and 5 mm contact patches; a rod's own weight over a
    lever (PEF-400 held at 20 %: ~9 mN·m) does not turn it, its bending moments (E·I/R ≈ 1 N·m
    for PEF bent to R 0.1 m over a rim) do.

    ``rod_contact`` is the shape a round rod's segments collide with (the camera always sees
    them round): ``box``, a square of side d_O, stands for the foam flattening where it touches
    its neighbours, the walls and the floor; ``round`` collides with the capsules themselves,
    which touch at points and roll over one another. A PEF-972 laid on its Spiral in
    270x207x80 springs out of the box within 0.5 s as capsules and rests for 10-15 s as boxes
    (``bench/fidelity.py``, "packed Spiral at rest"; docs/mujoco.md, round 12).
    ``segments`` is 30: 20 cannot lie on the tight 270x207x80 Spiral (docs/mujoco.md, round
    16). ``finger_friction`` is the fingers' μ against everything they touch (their geoms take
    priority over the other geom's ``friction``); the paper gives none. Plastics slide on steel
    at μ ≈ 0.3 and polyethylene on polished steel at 0.15-0.2 (public datasheet figures); 0.4
    is assumed for a finger on a foam's skin. At 0.8, every contact's μ, the finger that the
    released end springs against drags it up as the jaws leave (30 segments: PEF-972 in
    270x207x80 on 0 of 10 seeds, round 28); the grasp itself is a weld, not friction.
    ``finger_contact: round`` lets the fingers meet a box-contact rod's capsules instead of its
    boxes: a finger beside a packed turn then slides off its round top where it stands on a
    box's flat one (PEF-972 in 314x232x80 packs on 10 of 10 seeds, 5 with ``box``, but the
    matrix as a whole packs 154 of 250 runs against 158, and PEF-600 and SCF-600 lose: rounds
    12-13).
    """

    dt: float = 1.0 / 300
    control_hz: float = 30.0
    integrator: str = "discrete"
    segments: int = 30
    damping_time_s: float = 0.05
    linear_damping: float = 10.0
    contact_solref: tuple[float, float] = (0.004, 1.0)
    contact_solimp: tuple[float, float, float] = (0.99, 0.999, 0.001)
    friction: float = 0.8
    finger_friction: float = 0.4
    weld_solref: tuple[float, float] = (0.001, 1.0)
    grasp_friction_torque_nm: float = 0.03
    gripper_stroke_s: float = 0.25
    solver_iterations: int = 50
    rgb: bool = False
    rod_contact: str = "box"
    finger_contact: str = "box"

    def __post_init__(self) -> None:
        for name in ("dt", "control_hz", "damping_time_s", "friction", "finger_friction", "gripper_stroke_s"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise MuJoCoOptionError(f"mujoco option {name!r} must be positive, got {value!r}")
        for name in ("linear_damping", "grasp_friction_torque_nm"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise MuJoCoOptionError(f"mujoco option {name!r} must be >= 0, got {value!r}")
        if self.integrator not in INTEGRATORS:
            raise MuJoCoOptionError(
                f"mujoco option 'integrator' is {self.integrator!r}; accepted: {', '.join(INTEGRATORS)}"
            )
        if self.rod_contact not in ROD_CONTACTS:
            raise MuJoCoOptionError(
                f"mujoco option 'rod_contact' is {self.rod_contact!r}; accepted: {', '.join(ROD_CONTACTS)}"
            )
        if self.finger_contact not in FINGER_CONTACTS:
            raise MuJoCoOptionError(
                f"mujoco option 'finger_contact' is {self.finger_contact!r}; accepted: {', '.join(FINGER_CONTACTS)}"
            )
        if self.segments < 2 or self.solver_iterations < 1:
            raise MuJoCoOptionError("mujoco options 'segments' must be >= 2 and 'solver_iterations' >= 1")


INTEGRATORS = ("discrete", "implicitfast", "implicit", "Euler", "RK4")
ROD_CONTACTS = ("box", "round")
FINGER_CONTACTS = ("box", "round")


def options_from_mapping(data: dict[str, Any] | None, **overrides: Any) -> MuJoCoOptions:
    """Options from a scenario's ``mujoco:`` mapping, then keyword overrides (CLI, tests)."""
    merged = {**(data or {}), **overrides}
    known = {f.name: f for f in fields(MuJoCoOptions)}
    values: dict[str, Any] = {}
    for key, value in merged.items():
        if key not in known:
            raise MuJoCoOptionError(f"unknown mujoco option {key!r}{did_you_mean(str(key), known)}")
        default = getattr(MuJoCoOptions, key)
        try:
            if isinstance(default, tuple):
                values[key] = tuple(float(v) for v in value)
                if len(values[key]) != len(default):
                    raise ValueError
            elif isinstance(default, bool):
                if not isinstance(value, bool):
                    raise ValueError
                values[key] = value
            else:
                values[key] = type(default)(value)
        except (TypeError, ValueError):
            raise MuJoCoOptionError(f"mujoco option {key!r} must be like {default!r}, got {value!r}") from None
    return MuJoCoOptions(**values)
