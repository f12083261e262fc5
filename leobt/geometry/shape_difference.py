"""The shape difference e between the observed object and the template (paper eq. e).

- e_in: mean nearest distance from the points P inside the box to the first s template points;
- e_out: mean distance between the other M−s template points and their correspondences p̂_i;
- e = w·e_in + (1−w)·e_out with w = s/M, and its ideal value e* = d_O/2 (P lies on the
  object's surface, the template on its centre line; 1.148·d_O/2 for a square section, whose
  top face lies farther from its centre line: ``ideal_shape_difference``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from leobt.catalog import CrossSection, Shape


@dataclass(frozen=True)
class ShapeDifference:
    """e_in, e_out, e (m) with the split s of the M template points."""

    e_in: float
    e_out: float
    e: float
    s: int
    m: int

    @property
    def w(self) -> float:
        return self.s / self.m


def shape_difference(
    inside_points: np.ndarray, template_points: np.ndarray, s: int, corresponding: np.ndarray
) -> ShapeDifference:
    """e for a split s; ``corresponding`` (M, 3) holds p̂_i (rows i ≤ s are ignored, and so
    are NaN rows past s: template points whose part of the object is not in view).

    With s = 0 (nothing packed yet) e_in is 0, as in the paper's figure; with points packed but
    none seen inside the box e_in is NaN, and so is e: the caller decides what that means.
    """
    template_points = np.asarray(template_points, dtype=float)
    m = len(template_points)
    if not 0 <= s <= m:
        raise ValueError(f"split s = {s} outside 0 … {m}")
    inside_points = np.asarray(inside_points, dtype=float).reshape(-1, 3)
    if s == 0:
        e_in = 0.0
    elif len(inside_points) == 0:
        e_in = float("nan")
    else:
        e_in = float(np.mean(cKDTree(template_points[:s]).query(inside_points)[0]))
    if s == m:
        e_out = 0.0
    else:
        gaps = np.linalg.norm(template_points[s:] - np.asarray(corresponding, dtype=float)[s:], axis=1)
        seen = gaps[np.isfinite(gaps)]  # p*_i past p*_s with no p̂_i: that part of the object is out of view
        e_out = float(np.mean(seen)) if len(seen) else float("nan")
    w = s / m
    return ShapeDifference(e_in=e_in, e_out=e_out, e=w * e_in + (1 - w) * e_out, s=s, m=m)


SQUARE_TOP_MEAN = (math.sqrt(2.0) + math.asinh(1.0)) / 2
"""The mean of √(1 + t²) over t in [0, 1]: a square's top face, seen from above, lies on average
this many half-sides from its centre line."""


def ideal_shape_difference(section: CrossSection) -> float:
    """e*: the e of the object lying exactly on the template, its top surface seen from above.

    The paper gives e* = d_O/2: every point of a round section's upper half is d_O/2 from its
    centre line (rods, tubes, the pillow). A square section's top face is not: its points lie
    between a/2 and a/√2 from the centre line, on average 1.148·a/2 (PUF, a = 30 mm: 17.2 mm,
    and PUF laid on the template in a synthetic frame reads 16.9-17.1 mm), so d_O/2 would
    call a perfectly packed PUF rod 13 % off.
    """
    half = section.width_m / 2
    return half * SQUARE_TOP_MEAN if section.shape is Shape.SQUARE else half


@dataclass(frozen=True)
class Similarity:
    """The paper's similarity table: D = {min_j ‖p_i − p*_j‖ : p_i ∈ P} as N(μ, σ²).

    ``within_3_sigma`` is the fraction of D inside μ ± 3σ (the table's 3-σ column, in %/100).
    """

    mean: float
    variance: float
    within_3_sigma: float
    count: int


def similarity(inside_points: np.ndarray, template_points: np.ndarray) -> Similarity:
    """Statistics of the nearest distances from the packed points P to the whole template."""
    inside_points = np.asarray(inside_points, dtype=float).reshape(-1, 3)
    if len(inside_points) == 0:
        raise ValueError("similarity needs at least one point inside the box")
    distances = cKDTree(np.asarray(template_points, dtype=float)).query(inside_points)[0]
    mean, std = float(distances.mean()), float(distances.std())
    within = float(np.mean(np.abs(distances - mean) <= 3 * std)) if std > 0 else 1.0
    return Similarity(mean=mean, variance=std**2, within_3_sigma=within, count=len(distances))
