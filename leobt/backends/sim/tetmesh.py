"""A tetrahedral mesh of a LEO for volumetric (soft-body) models, generated for its cross-section.

The cross-section is a structured grid of quads: a square grid for a square, the same grid
mapped onto the disc (u·sqrt(1 − v²/2), v·sqrt(1 − u²/2)) for a circle, and a polar grid
between the inner and outer radii for a ring. It is extruded along the rod in layers about one
cell apart, following a centre line (the cross-section's horizontal axis stays horizontal), and
each hexahedron is split into 5 tetrahedra, alternating the split with the cell's parity so
neighbouring hexahedra share their face diagonals (a conforming mesh).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from leobt.catalog import LEO, Shape

_FIVE_TETS = (
    ((1, 2, 4, 7), (0, 1, 2, 4), (3, 1, 2, 7), (5, 1, 4, 7), (6, 2, 4, 7)),
    ((0, 3, 5, 6), (1, 0, 3, 5), (2, 0, 3, 6), (4, 0, 5, 6), (7, 3, 5, 6)),
)
"""Hex corners numbered dx + 2·dy + 4·dz; the two mirrored 5-tetrahedron splits."""


@dataclass(frozen=True)
class TetMesh:
    """Nodes (N, 3), tetrahedra (M, 4) with positive volume, and each node's layer along the rod."""

    nodes: np.ndarray
    tets: np.ndarray
    layer: np.ndarray

    @property
    def layers(self) -> int:
        return int(self.layer.max()) + 1

    def centreline(self, nodes: np.ndarray | None = None) -> np.ndarray:
        """(layers, 3) centre of each layer: the mean of its nodes (the centre of a ring too)."""
        nodes = self.nodes if nodes is None else np.asarray(nodes)
        sums = np.zeros((self.layers, 3))
        np.add.at(sums, self.layer, nodes)
        return sums / np.bincount(self.layer)[:, None]

    def volume_m3(self) -> float:
        a, b, c, d = (self.nodes[self.tets[:, i]] for i in range(4))
        return float(np.sum(np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a)) / 6)


def _section_grid(leo: LEO, cells: int) -> tuple[np.ndarray, int, int, bool]:
    """(rows, columns, 2) cross-section points, the grid's two cell counts and whether it wraps."""
    section = leo.section
    if section.shape is Shape.RING:
        radial = max(1, cells // 2)
        around = max(8, 4 * cells)
        radii = np.linspace(section.inner_m / 2, section.width_m / 2, radial + 1)
        angles = np.arange(around) * 2 * math.pi / around
        grid = np.stack([radii[:, None] * np.cos(angles), radii[:, None] * np.sin(angles)], axis=-1)
        return grid, radial, around, True
    u, v = np.meshgrid(np.linspace(-1.0, 1.0, cells + 1), np.linspace(-1.0, 1.0, cells + 1), indexing="ij")
    half = section.width_m / 2
    if section.shape is Shape.CIRCLE:
        u, v = u * np.sqrt(1 - v**2 / 2), v * np.sqrt(1 - u**2 / 2)
    return np.stack([u * half, v * half], axis=-1), cells, cells, False


def _frames(centre: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit horizontal normals and up vectors (each (K, 3)) of a centre line."""
    tangent = np.gradient(centre, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    side = np.cross([0.0, 0.0, 1.0], tangent)
    side /= np.linalg.norm(side, axis=1, keepdims=True)
    return side, np.cross(tangent, side)


def rod_tet_mesh(leo: LEO, centreline: np.ndarray, cells_across: int = 2) -> TetMesh:
    """The LEO's mesh along a centre line (N, 3) lying roughly horizontal, ~cubic cells."""
    grid, rows, columns, wraps = _section_grid(leo, cells_across)
    points = np.asarray(centreline, dtype=float)
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    count = max(2, round(along[-1] / (leo.width_m / cells_across))) + 1
    s = np.linspace(0.0, along[-1], count)
    centre = np.column_stack([np.interp(s, along, points[:, axis]) for axis in range(3)])
    side, up = _frames(centre)
    flat = grid.reshape(-1, 2)
    nodes = centre[:, None, :] + flat[None, :, 0, None] * side[:, None, :] + flat[None, :, 1, None] * up[:, None, :]
    per_layer = len(flat)
    column_count = grid.shape[1]

    def index(k: int, i: int, j: int) -> int:
        return k * per_layer + i * column_count + (j % column_count if wraps else j)

    tets = []
    for k in range(count - 1):
        for i in range(rows):
            for j in range(columns):
                corners = [index(k + dz, i + dx, j + dy) for dz in (0, 1) for dy in (0, 1) for dx in (0, 1)]
                for tet in _FIVE_TETS[(i + j + k) % 2]:
                    tets.append([corners[c] for c in tet])
    nodes = nodes.reshape(-1, 3)
    tets = np.array(tets)
    a, b, c, d = (nodes[tets[:, n]] for n in range(4))
    negative = np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) < 0
    tets[negative] = tets[negative][:, [0, 2, 1, 3]]
    layer = np.repeat(np.arange(count), per_layer)
    return TetMesh(nodes, tets, layer)
