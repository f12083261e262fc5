"""The paper's objects and boxes, and the specs users type for them.

Materials come from the paper's table "properties of the objects in experiments" (density,
Young's modulus); cross-sections from its figure of materials (PEF circle 38 mm, PUF square
30 mm, SCF ring 34 mm, NL circle 98 mm). Specs follow the paper's naming in millimetres:
``PEF-972`` (diameter from the catalog), ``PEF-972-38``, box ``270x207x80``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, replace
from enum import Enum

import numpy as np

from leobt.errors import SpecError, did_you_mean


class Shape(str, Enum):
    """Cross-section shapes of the paper's materials figure."""

    CIRCLE = "circle"
    SQUARE = "square"
    RING = "ring"


@dataclass(frozen=True)
class CrossSection:
    """A rod cross-section: ``width_m`` is d_O (diameter or side); ``inner_m`` only for rings."""

    shape: Shape
    width_m: float
    inner_m: float = 0.0

    def __post_init__(self) -> None:
        if not self.width_m > 0:
            raise SpecError(f"cross-section width must be positive, got {self.width_m * 1e3:g} mm")
        if self.shape is Shape.RING and not 0 < self.inner_m < self.width_m:
            raise SpecError(
                f"ring inner diameter must be between 0 and the outer diameter "
                f"{self.width_m * 1e3:g} mm, got {self.inner_m * 1e3:g} mm"
            )

    @property
    def area_m2(self) -> float:
        """Area of the section (m²), for the mass per length ρ·A."""
        if self.shape is Shape.SQUARE:
            return self.width_m**2
        outer = math.pi * self.width_m**2 / 4
        return outer - math.pi * self.inner_m**2 / 4 if self.shape is Shape.RING else outer

    @property
    def second_moment_m4(self) -> float:
        """Area moment of inertia I (m⁴) for bending: circle πd⁴/64, square a⁴/12, ring π(d⁴−d_i⁴)/64."""
        if self.shape is Shape.SQUARE:
            return self.width_m**4 / 12
        inner = self.inner_m**4 if self.shape is Shape.RING else 0.0
        return math.pi * (self.width_m**4 - inner) / 64

    def with_width(self, width_m: float) -> CrossSection:
        """The same shape at another width; a ring keeps its wall ratio."""
        ratio = self.inner_m / self.width_m
        return replace(self, width_m=width_m, inner_m=ratio * width_m)


@dataclass(frozen=True)
class Material:
    """A foam or latex of the paper's properties table, with its catalog cross-section.

    ``poisson`` is not in the paper; 0.3 is assumed (only the soft-body model uses it).

    ``relaxing_fraction`` f and ``relaxation_time_s`` τ are not in the paper either: the share
    of the bending stiffness that relaxes while a bend is held, and how fast
    (leobt.backends.sim.relaxation). The paper's E is the foam's at once and at small strain;
    bent round a box's inner turn a PEF rod's surface is strained ~40 %, far past the few per
    cent where a foam is linear, and there it creeps and yields. A linear-elastic PEF-972 laid
    on its Spiral in 270x207x80 springs out of the box within 30 s, where the paper's packed
    rod stays: f = 0.6 over τ = 10 s is the least (of 0.3, 0.45, 0.6) that keeps it in the box
    for 60 s (docs/simulation.md, "Stress relaxation"). PUF, the other polymer foam, is given
    the same f and τ: flexible polyurethane foams are markedly viscoelastic (their hysteresis
    loss in compression is tens of per cent), and its Spirals rest either way, but its long
    rods are packed only if a held bend takes a set (PUF-830 in 270x207x80 on MuJoCo: 1 of 10
    seeds linear-elastic, 10 of 10 relaxing; docs/mujoco.md, round 15). The silicone foam and
    the latex (SCF, NL) are elastomers that spring back: f = 0.
    """

    code: str
    name: str
    density_kg_m3: float
    youngs_modulus_pa: float
    section: CrossSection
    poisson: float = 0.3
    relaxing_fraction: float = 0.0
    relaxation_time_s: float = 10.0

    @property
    def relaxes(self) -> bool:
        """Whether part of the bending stress relaxes while a bend is held (f > 0)."""
        return self.relaxing_fraction > 0.0


@dataclass(frozen=True)
class LEO:
    """A long linear elastic object O(η, l_O, d_O)."""

    material: Material
    length_m: float
    section: CrossSection

    @property
    def width_m(self) -> float:
        """d_O, the rod diameter or side."""
        return self.section.width_m

    @property
    def name(self) -> str:
        """The paper's spec, e.g. ``PEF-972-38``."""
        return f"{self.material.code}-{_mm(self.length_m)}-{_mm(self.width_m)}"

    @property
    def mass_kg(self) -> float:
        return self.material.density_kg_m3 * self.section.area_m2 * self.length_m

    @property
    def bending_stiffness_nm2(self) -> float:
        """E·I (N·m²)."""
        return self.material.youngs_modulus_pa * self.section.second_moment_m4


WALL_THICKNESS_M = 0.005
"""The box's walls when a scenario does not say: 5 mm, a corrugated cardboard box's."""


@dataclass(frozen=True)
class Box:
    """A cuboid container B(l_B, w_B, h_B); its frame {F_B} has the origin at the bottom centre."""

    length_m: float
    width_m: float
    height_m: float

    def __post_init__(self) -> None:
        if not (self.length_m > 0 and self.width_m > 0 and self.height_m > 0):
            raise SpecError(f"box dimensions must be positive, got {self.name}")
        if self.width_m > self.length_m:
            raise SpecError(
                f"box {self.name}: the width ({_mm(self.width_m)} mm) is larger than the length "
                f"({_mm(self.length_m)} mm); give the box as LENGTHxWIDTHxHEIGHT"
            )

    @property
    def name(self) -> str:
        return f"{_mm(self.length_m)}x{_mm(self.width_m)}x{_mm(self.height_m)}"

    def outside_m(self, points: np.ndarray) -> float:
        """How far the farthest of the points (n, 3), in {F_B}, lies outside the inner walls or
        above the rim (0 if all are inside)."""
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        beyond = np.clip(np.abs(points[:, :2]) - [self.length_m / 2, self.width_m / 2], 0.0, None)
        over_rim = np.clip(points[:, 2] - self.height_m, 0.0, None)
        return float(max(np.linalg.norm(beyond, axis=1).max(initial=0.0), over_rim.max(initial=0.0)))

    def wall_slabs(self, thickness_m: float) -> tuple[tuple[str, tuple[float, float, float], tuple[float, float, float]], ...]:
        """The four walls as solids ``thickness_m`` thick outside the inner faces, from the
        floor to the rim: (name, lower corner, upper corner) in {F_B}; the end walls span the corners."""
        hl, hw, h, t = self.length_m / 2, self.width_m / 2, self.height_m, thickness_m
        return (
            ("−x wall", (-hl - t, -hw - t, 0.0), (-hl, hw + t, h)),
            ("+x wall", (hl, -hw - t, 0.0), (hl + t, hw + t, h)),
            ("−y wall", (-hl, -hw - t, 0.0), (hl, -hw, h)),
            ("+y wall", (-hl, hw, 0.0), (hl, hw + t, h)),
        )


def _mm(value_m: float) -> str:
    return f"{value_m * 1e3:g}"


# The SCF ring's inner diameter is not given in the paper; 14 mm is assumed (wall 10 mm).
MATERIALS: dict[str, Material] = {
    m.code: m
    for m in (
        Material("NL", "natural latex", 67.23, 0.032e6, CrossSection(Shape.CIRCLE, 0.098)),
        Material("PUF", "polyurethane foam", 38.76, 0.185e6, CrossSection(Shape.SQUARE, 0.030), relaxing_fraction=0.6),
        Material("SCF", "silicone foam", 62.50, 0.325e6, CrossSection(Shape.RING, 0.034, 0.014)),
        Material("PEF", "polyethylene foam", 16.17, 0.992e6, CrossSection(Shape.CIRCLE, 0.038), relaxing_fraction=0.6),
    )
}

PAPER_LENGTHS_MM = (558, 600, 830, 972)
"""The four lengths of the PEF, PUF and SCF objects; NL is a 600 mm pillow."""

PAPER_OBJECTS: tuple[str, ...] = tuple(
    f"{code}-{length}" for code in ("PEF", "PUF", "SCF") for length in PAPER_LENGTHS_MM
) + ("NL-600",)
"""The paper's 13 objects, in the order of its tables."""

PAPER_BOXES: tuple[str, ...] = ("270x207x80", "314x232x80")

_NUMBER = r"(\d+(?:\.\d+)?)"
_OBJECT_RE = re.compile(rf"^([A-Za-z][A-Za-z0-9_]*)-{_NUMBER}(?:-{_NUMBER})?$")
_BOX_RE = re.compile(rf"^{_NUMBER}[xX]{_NUMBER}[xX]{_NUMBER}$")


def parse_object(spec: str, materials: dict[str, Material] | None = None) -> LEO:
    """Read ``MAT-LENGTH[-WIDTH]`` (mm) into a LEO; the width defaults to the catalog's."""
    materials = MATERIALS if materials is None else materials
    match = _OBJECT_RE.match(spec.strip())
    if not match:
        raise SpecError(
            f"object spec {spec!r} is not MATERIAL-LENGTH_MM[-WIDTH_MM] "
            f"(e.g. PEF-972 or PEF-972-38; materials: {', '.join(materials)})"
        )
    code, length_mm, width_mm = match.group(1), float(match.group(2)), match.group(3)
    material = materials.get(code) or materials.get(code.upper())
    if material is None:
        raise SpecError(
            f"unknown material {code!r} in object spec {spec!r}{did_you_mean(code.upper(), materials)}; "
            f"known: {', '.join(materials)}"
        )
    if length_mm <= 0:
        raise SpecError(f"object length must be positive in {spec!r}")
    section = material.section
    if width_mm is not None:
        if float(width_mm) <= 0:
            raise SpecError(f"object width must be positive in {spec!r}")
        section = section.with_width(float(width_mm) / 1e3)
    return LEO(material=material, length_m=length_mm / 1e3, section=section)


def parse_box(spec: str) -> Box:
    """Read ``LENGTHxWIDTHxHEIGHT`` (mm) into a Box."""
    match = _BOX_RE.match(spec.strip())
    if not match:
        raise SpecError(
            f"box spec {spec!r} is not LENGTHxWIDTHxHEIGHT in mm (e.g. 270x207x80; "
            f"the paper's boxes: {', '.join(PAPER_BOXES)})"
        )
    length, width, height = (float(g) / 1e3 for g in match.groups())
    return Box(length, width, height)


def material_from_mapping(code: str, data: dict, where: str) -> Material:
    """A custom material from a scenario file's ``materials:`` entry (values in the paper's units)."""
    required = {"density_kg_m3", "youngs_modulus_mpa", "section", "width_mm"}
    allowed = required | {"inner_mm", "name", "poisson", "relaxing_fraction", "relaxation_time_s"}
    if not isinstance(data, dict):
        raise SpecError(f"{where}: material {code!r} must be a mapping of {', '.join(sorted(required))}")
    for key in data:
        if key not in allowed:
            raise SpecError(f"{where}: unknown key {key!r} in material {code!r}{did_you_mean(key, allowed)}")
    missing = sorted(required - set(data))
    if missing:
        raise SpecError(f"{where}: material {code!r} lacks {', '.join(missing)}")
    try:
        shape = Shape(str(data["section"]))
    except ValueError:
        raise SpecError(
            f"{where}: material {code!r} has section {data['section']!r}; "
            f"accepted: {', '.join(s.value for s in Shape)}"
        ) from None
    numbers = {}
    for key in ("density_kg_m3", "youngs_modulus_mpa", "width_mm", "inner_mm", "poisson", "relaxing_fraction",
                "relaxation_time_s"):
        if key in data:
            value = data[key]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or value < 0:
                raise SpecError(f"{where}: material {code!r} key {key!r} must be a non-negative number, got {value!r}")
            numbers[key] = float(value)
    if numbers["density_kg_m3"] <= 0 or numbers["youngs_modulus_mpa"] <= 0:
        raise SpecError(f"{where}: material {code!r} needs a positive density and Young's modulus")
    section = CrossSection(shape, numbers["width_mm"] / 1e3, numbers.get("inner_mm", 0.0) / 1e3)
    material = Material(
        code=code,
        name=str(data.get("name", code)),
        density_kg_m3=numbers["density_kg_m3"],
        youngs_modulus_pa=numbers["youngs_modulus_mpa"] * 1e6,
        section=section,
        **{key: numbers[key] for key in ("poisson", "relaxing_fraction", "relaxation_time_s") if key in numbers},
    )
    if not material.relaxing_fraction < 1.0 or material.relaxation_time_s <= 0:
        raise SpecError(f"{where}: material {code!r} needs relaxing_fraction below 1 and a positive relaxation_time_s")
    return material
