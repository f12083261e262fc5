"""The offline reference template P*: the paper's Spiral (Algorithm 1) and its capacity.

The Spiral is a first straight segment along one long wall, then semicircles of radius
r_j = w_B/2 − j·d_O/2 alternately about C_od (the −x end) and C_ev (the +x end), each followed
by a straight segment of l_line = l_B − w_B + d_O/2. All in the box frame {F_B}: origin at the
box bottom centre, x along the box length, z up; the centre line lies at z = d_O/2.

As printed, Algorithm 1 adds +λ·l_O to x = l_B/2 for the first segment, which leaves the box;
the geometry only closes if that segment runs towards −x and ends below C_od. leobt takes that
as the intended reading: the first segment starts at the corner (l_B/2, −(w_B−d_O)/2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from leobt.catalog import LEO, Box
from leobt.errors import CapacityError


def semicircle_count(box: Box, width_m: float) -> int:
    """⌊w_B/d_O⌋: how many semicircles the full Spiral of a box holds."""
    return math.floor(box.width_m / width_m + 1e-9)


def capacity_m(box: Box, width_m: float) -> float:
    """The longest object the Spiral holds (paper eq. capacity)."""
    l_b, w_b, d = box.length_m, box.width_m, width_m
    line = l_b - w_b + d / 2
    return l_b - w_b / 2 + sum(line + math.pi * (w_b - d * j) / 2 for j in range(1, semicircle_count(box, d) + 1))


@dataclass(frozen=True)
class _Piece:
    """One piece of the Spiral: a straight line or a semicircle, with its arc length."""

    start_s: float
    length: float
    kind: str  # "line" or "arc"
    origin: np.ndarray  # line start, or arc centre (2,)
    direction: np.ndarray  # line unit direction (2,); unused for arcs
    radius: float = 0.0
    sign: float = 1.0  # arcs: −1 about C_od, +1 about C_ev (Algorithm 1's two cases)
    semicircle: int = 0  # j, the semicircle index (0 for the first segment)

    def at(self, s: np.ndarray) -> np.ndarray:
        """XY points at arc lengths s measured from the piece's start."""
        if self.kind == "line":
            return self.origin + s[:, None] * self.direction
        phi = s / self.radius
        return self.origin + self.sign * self.radius * np.stack([np.sin(phi), np.cos(phi)], axis=1)


def _pieces(box: Box, width_m: float) -> list[_Piece]:
    """The Spiral's pieces in order, up to its capacity."""
    l_b, w_b, d = box.length_m, box.width_m, width_m
    c_od = np.array([-l_b / 2 + w_b / 2, 0.0])
    c_ev = np.array([l_b / 2 - w_b / 2 + d / 2, d / 2])
    first = l_b - w_b / 2
    pieces = [_Piece(0.0, first, "line", np.array([l_b / 2, (-w_b + d) / 2]), np.array([-1.0, 0.0]))]
    s = first
    line = l_b - w_b + d / 2
    for j in range(1, semicircle_count(box, d) + 1):
        radius = w_b / 2 - d * j / 2
        odd = j % 2 == 1
        centre = c_od if odd else c_ev
        if radius > 1e-12:
            pieces.append(_Piece(s, math.pi * radius, "arc", centre, np.zeros(2), radius, -1.0 if odd else 1.0, j))
            s += math.pi * radius
        start = centre + (np.array([0.0, radius]) if odd else -np.array([0.0, radius]))
        direction = np.array([1.0, 0.0]) if odd else np.array([-1.0, 0.0])
        pieces.append(_Piece(s, line, "line", start, direction, semicircle=j))
        s += line
    return pieces


@dataclass(frozen=True)
class Template:
    """P* = [p*_1 … p*_M]: M points evenly spaced in arc length along the Spiral's centre line.

    ``points`` (M, 3) are in the box frame (m); p*_1 is at the box corner where the object's
    first end goes, p*_M where its last end goes. ``arclength`` (M,) is measured from p*_1.
    """

    points: np.ndarray
    arclength: np.ndarray
    piece_index: np.ndarray  # (M,) semicircle index j of each point's piece (0: first segment)
    box: Box
    leo: LEO
    capacity_m: float

    @property
    def count(self) -> int:
        return len(self.points)

    @property
    def length_m(self) -> float:
        return float(self.arclength[-1])

    @property
    def spacing_m(self) -> float:
        return float(self.arclength[1] - self.arclength[0])

    @property
    def semicircles(self) -> int:
        """How many semicircles the object reaches (a partly filled one counts)."""
        return int(self.piece_index.max())

    @property
    def length_to_end(self) -> np.ndarray:
        """Arc length from each p*_i to p*_M: what p̂_i must have to the object's end."""
        return self.arclength[-1] - self.arclength


def spiral_template(box: Box, leo: LEO, points: int = 150, length_m: float | None = None) -> Template:
    """Algorithm 1: the Spiral for ``leo`` in ``box`` as ``points`` evenly spaced points.

    ``length_m`` overrides l_O (e.g. with the length estimated by perception); an object
    longer than the capacity is refused before anything moves.
    """
    if points < 2:
        raise ValueError(f"a template needs at least 2 points, got {points}")
    d = leo.width_m
    length = leo.length_m if length_m is None else length_m
    if d >= box.width_m:
        raise CapacityError(
            f"object {leo.name} is {d * 1e3:g} mm wide and does not fit box {box.name} "
            f"({box.width_m * 1e3:g} mm wide)"
        )
    cap = capacity_m(box, d)
    if length > cap + 1e-9:
        raise CapacityError(
            f"object {leo.name} is {length * 1e3:.0f} mm long but box {box.name} holds at most "
            f"{cap * 1e3:.0f} mm in the Spiral"
        )
    s = np.linspace(0.0, length, points)
    xy = np.empty((points, 2))
    index = np.empty(points, dtype=int)
    pieces = _pieces(box, d)
    starts = np.array([p.start_s for p in pieces])
    which = np.clip(np.searchsorted(starts, s, side="right") - 1, 0, len(pieces) - 1)
    for k, piece in enumerate(pieces):
        mask = which == k
        if mask.any():
            xy[mask] = piece.at(s[mask] - piece.start_s)
            index[mask] = piece.semicircle
    pts = np.column_stack([xy, np.full(points, d / 2)])
    return Template(points=pts, arclength=s, piece_index=index, box=box, leo=leo, capacity_m=cap)
