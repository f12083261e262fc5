"""A discrete elastic rod: the LEO as a chain of rigid segments joined by bending springs.

The object of length L is cut into n equal segments of length ℓ = L/n and mass ρ·A·ℓ. Each
joint between two segments bends about the two axes across the rod; torsion is rigid (the
task never twists the rod measurably). A joint stands for the rod's bending over one segment
length, so its spring stiffness is k = E·I/ℓ (N·m/rad) for the section's real second moment I
(circle, square or ring). A joint at a clamp stands for only half a segment and gets 2·k: the
chain then matches the elastica of the full free length.

Numerical devices, each leaving static shapes unchanged (statics depend only on k, the masses
and gravity; checked by the cantilever in bench/fidelity.py):

- Inertia scaling: the segments' rotational inertia is multiplied by ``inertia_scale`` (Is).
  Explicit springs are stable only for dt ≲ 0.3·sqrt(I_joint/k); the rod is so light (a 972 mm
  PEF rod weighs 18 g) that without scaling this needs ~1e-4 s steps. Its motion in the task is
  quasi-static, so scaling I by ~100 raises the stable step tenfold and changes what matters
  (the rod's shape under the grippers) by ~2 mm; the equilibrium is independent of I.
- Angular damping divided by Is, so the rotational drag force stays what it was before scaling.
- Spring damping c = 2·ζ·sqrt(k·I_joint), 0 by default: applied explicitly, as the springs
  are, it destabilised PyBullet's chain at steps the undamped springs hold (PEF-600, 1/480 s:
  ζ = 0.5 froze the cantilever at 3.3 times its droop, ζ = 0 gave 1.02); the engine's drag on
  the segments damps the bending modes instead. Any damping torque −c·ω vanishes at rest.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from leobt.catalog import LEO, Shape

GRAVITY_M_S2 = 9.81


@dataclass(frozen=True)
class SegmentInertia:
    """Principal moments of inertia of one segment about its centre (kg·m²), rod along local x."""

    axial: float
    transverse: float

    @property
    def diagonal(self) -> tuple[float, float, float]:
        return (self.axial, self.transverse, self.transverse)

    @property
    def smallest(self) -> float:
        return min(self.axial, self.transverse)


@dataclass(frozen=True)
class RodDiscretization:
    """How a LEO becomes a chain: segment count, inertia scale, damping ratio of the springs."""

    leo: LEO
    segments: int = 20
    inertia_scale: float = 100.0
    spring_damping_ratio: float = 0.0

    def __post_init__(self) -> None:
        if self.segments < 2:
            raise ValueError(f"a rod needs at least 2 segments, got {self.segments}")
        if not self.inertia_scale >= 1.0:
            raise ValueError(f"inertia scale must be >= 1, got {self.inertia_scale}")

    @property
    def segment_length_m(self) -> float:
        """ℓ = L / n."""
        return self.leo.length_m / self.segments

    @property
    def segment_mass_kg(self) -> float:
        """ρ·A·ℓ."""
        return self.leo.material.density_kg_m3 * self.leo.section.area_m2 * self.segment_length_m

    @property
    def radius_m(self) -> float:
        """Half the width d_O: the distance from the centre line to the surface."""
        return self.leo.width_m / 2

    @property
    def joint_stiffness_nm_per_rad(self) -> float:
        """k = E·I/ℓ of a joint between two free segments."""
        return self.leo.bending_stiffness_nm2 / self.segment_length_m

    def joint_stiffnesses(self, clamped_first: bool = False) -> np.ndarray:
        """(n−1,) stiffness of each joint; the first doubled when segment 0 is clamped."""
        stiffness = np.full(self.segments - 1, self.joint_stiffness_nm_per_rad)
        if clamped_first:
            stiffness[0] *= 2.0
        return stiffness

    def physical_inertia(self) -> SegmentInertia:
        """The unscaled inertia of a solid segment of the real section (cylinder, box, tube)."""
        m, length = self.segment_mass_kg, self.segment_length_m
        section = self.leo.section
        if section.shape is Shape.SQUARE:
            a2 = section.width_m**2
            return SegmentInertia(axial=m * a2 / 6, transverse=m * (a2 + length**2) / 12)
        outer2 = (section.width_m / 2) ** 2
        inner2 = (section.inner_m / 2) ** 2 if section.shape is Shape.RING else 0.0
        return SegmentInertia(
            axial=m * (outer2 + inner2) / 2,
            transverse=m * (3 * (outer2 + inner2) + length**2) / 12,
        )

    def scaled_inertia(self) -> SegmentInertia:
        """The inertia given to the engine: the physical one times Is (see the module docstring)."""
        inertia = self.physical_inertia()
        return SegmentInertia(inertia.axial * self.inertia_scale, inertia.transverse * self.inertia_scale)

    @property
    def joint_inertia_kgm2(self) -> float:
        """The scaled inertia of a segment about a joint at its end: the spring's load."""
        return self.scaled_inertia().transverse + self.segment_mass_kg * (self.segment_length_m / 2) ** 2

    @property
    def spring_damping_nms(self) -> float:
        """c = 2·ζ·sqrt(k·I_joint) (N·m·s/rad)."""
        return 2 * self.spring_damping_ratio * math.sqrt(self.joint_stiffness_nm_per_rad * self.joint_inertia_kgm2)

    @property
    def stable_step_s(self) -> float:
        """A step at which the explicit springs stay stable: 1.5·sqrt(I_joint / 2k).

        Measured in PyBullet (cantilever, clamped first joint 2k, Is 100, no spring damping):
        PEF-600 in 20 segments keeps its static shape up to 2.1e-3 s and freezes wrong at
        2.5e-3 s; PEF-300 in 20 segments keeps it at 8e-4 s, not at 1.2e-3 s. That is
        1.8 to 2.1 times sqrt(I_joint / 2k); 1.5 leaves a margin of ~1.2.
        """
        return 1.5 * math.sqrt(self.joint_inertia_kgm2 / (2 * self.joint_stiffness_nm_per_rad))

    def capsule_axis(self, k: int) -> tuple[float, float]:
        """Where segment k's round surface has its capsule axis, from a to b along the segment
        (0 at its first joint, ℓ at its second; a == b is a ball). The capsule's caps reach r
        beyond a and b, so near an end the axis is shortened until the cap ends at the object's
        end: with r > ℓ (the 98 mm pillow in 30 mm segments) the capsules of the end segments'
        neighbours reached 19 mm past the ends, and the object looked and collided 6 % long."""
        if not 0 <= k < self.segments:
            raise ValueError(f"segment {k} is not in 0..{self.segments - 1}")
        length, radius = self.segment_length_m, self.radius_m
        lowest, highest = radius - k * length, (self.segments - k) * length - radius
        start, stop = max(0.0, lowest), min(length, highest)
        if start <= stop:
            return start, stop
        centre = min(max(length / 2, lowest), highest) if lowest <= highest else (lowest + highest) / 2
        return centre, centre

    def angular_damping(self, unscaled: float) -> float:
        """Angular damping for the scaled inertia: the unscaled coefficient / Is (same drag)."""
        return unscaled / self.inertia_scale

    def nodes_from_centreline(self, centreline: np.ndarray) -> np.ndarray:
        """(n+1, 3) segment end points along a centre line, each segment exactly ℓ long.

        The line is resampled at equal arc length, then every chord is rescaled to ℓ, so the
        chain keeps its length on curved starts (the far end moves by ~κ²ℓ²L/24).
        """
        points = np.asarray(centreline, dtype=float)
        along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
        s = np.linspace(0.0, along[-1], self.segments + 1)
        sampled = np.column_stack([np.interp(s, along, points[:, axis]) for axis in range(3)])
        chords = np.diff(sampled, axis=0)
        chords *= self.segment_length_m / np.linalg.norm(chords, axis=1, keepdims=True)
        return np.vstack([sampled[:1], sampled[0] + np.cumsum(chords, axis=0)])


def segment_centres(nodes: np.ndarray) -> np.ndarray:
    """(n, 3) midpoints of consecutive nodes."""
    return (nodes[1:] + nodes[:-1]) / 2


def centreline_from_segments(centres: np.ndarray, axes: np.ndarray, segment_length_m: float) -> np.ndarray:
    """(n+1, 3) centre line from segment centres and their unit axes: both ends and the joints.

    The joint between two segments is taken halfway between their facing ends, so a chain
    with a small gap or overlap at a joint still gives one continuous line.
    """
    half = axes * (segment_length_m / 2)
    starts, ends = centres - half, centres + half
    joints = (ends[:-1] + starts[1:]) / 2
    return np.vstack([starts[:1], joints, ends[-1:]])
