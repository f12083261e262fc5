"""Distances from points to a polyline: the deviation of a motion from its waypoint path."""

from __future__ import annotations

import numpy as np


def distances_to_pieces(points: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """For (n, 3) points, the distance (n, m) to each of the m straight pieces starts[k]→ends[k]."""
    points = np.atleast_2d(points)
    direction = ends - starts
    length2 = np.einsum("ij,ij->i", direction, direction)
    rel = points[:, None, :] - starts[None, :, :]
    t = np.einsum("nij,ij->ni", rel, direction) / np.where(length2 > 0, length2, 1.0)
    t = np.clip(t, 0.0, 1.0)
    nearest = starts[None, :, :] + t[:, :, None] * direction[None, :, :]
    return np.linalg.norm(points[:, None, :] - nearest, axis=2)


def distance_to_pieces(points: np.ndarray, starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """For (n, 3) points, the distance to the nearest of the straight pieces starts[k]→ends[k]."""
    return distances_to_pieces(points, starts, ends).min(axis=1)


def distance_to_polyline(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """For (n, 3) points, the distance to the polyline through (m, 3) vertices."""
    vertices = np.atleast_2d(vertices)
    if len(vertices) == 1:
        return np.linalg.norm(np.atleast_2d(points) - vertices[0], axis=1)
    return distance_to_pieces(points, vertices[:-1], vertices[1:])
