"""Top-view cells: the occupied squares of a grid over the xy plane and their 8-neighbours.

Shared by the ceiling (cells of the raw cloud, joined where the object climbs smoothly) and the
object's connected pieces (cells of the downsampled cloud); sparse, so a stray point far away
costs one cell and not a grid reaching it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components


@dataclass(frozen=True)
class Cells:
    """The occupied cells, as sorted flat keys (column-major: key = i·span + j), and each point's cell."""

    keys: np.ndarray
    of_point: np.ndarray
    span: int

    @classmethod
    def of(cls, xy: np.ndarray, size_m: float) -> Cells:
        """The cells of side ``size_m`` holding the points xy (n, 2), n ≥ 1."""
        index = np.floor(xy / size_m).astype(np.int64)
        index -= index.min(axis=0)
        span = int(index[:, 1].max()) + 2  # a free row, so that shifted keys never wrap
        keys, of_point = np.unique(index[:, 0] * span + index[:, 1], return_inverse=True)
        return cls(keys, of_point, span)

    def __len__(self) -> int:
        return len(self.keys)

    def neighbour_pairs(self) -> tuple[np.ndarray, np.ndarray]:
        """(a, b): the indices of every two 8-neighbouring occupied cells, each pair once."""
        first, second = [], []
        for offset in (self.span, 1, self.span + 1, self.span - 1):
            neighbour = np.searchsorted(self.keys, self.keys + offset)
            found = neighbour < len(self.keys)
            found[found] = self.keys[neighbour[found]] == self.keys[found] + offset
            first.append(np.nonzero(found)[0])
            second.append(neighbour[found])
        return np.concatenate(first), np.concatenate(second)

    def labels(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Connected-component label of each cell, the cells joined by the pairs (a, b)."""
        graph = coo_matrix((np.ones(len(a)), (a, b)), shape=(len(self), len(self)))
        return connected_components(graph, directed=False)[1]
