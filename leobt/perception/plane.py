"""A plane fitted by RANSAC to a point cloud, reproducibly: the same points give the same plane.

open3d's ``segment_plane`` was used before; it draws its samples from one global generator on
all of TBB's worker threads (OMP_NUM_THREADS does not limit them), so which triple each
iteration tests, and when its early stop cuts in, depends on the threads' timing: the same
cloud gave one of three planes (about one call in five on 2 cores), and runs with the same seed
diverged. Here the triples come from a generator seeded per call and are all scored at once.
"""

from __future__ import annotations

import numpy as np


def ransac_plane(points: np.ndarray, threshold_m: float, iterations: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray] | None:
    """((a, b, c, d) with unit (a, b, c), inlier mask (n,)) of the plane through the most points;
    None when no sampled triple spans a plane.

    Each iteration's candidate is the plane through 3 random points; the one with the most
    points closer than ``threshold_m`` wins (ties: the smaller summed distance of those points,
    then the earlier candidate), and the plane returned is the least-squares plane of its
    inliers (normal along the smallest principal axis). The mask is the winner's inliers. On
    the ~2000 table points of a frame: 0.33 ms, against 0.37 ms for open3d's on one thread.
    """
    rng = np.random.default_rng(seed)
    p0, p1, p2 = points[rng.integers(0, len(points), size=(3, iterations))]
    normal = np.cross(p1 - p0, p2 - p0)
    norm = np.linalg.norm(normal, axis=1)
    usable = norm > 0  # a triple with a repeated or collinear point spans no plane
    if not usable.any():
        return None
    normal = normal[usable] / norm[usable, None]
    offset = -np.einsum("ij,ij->i", normal, p0[usable])
    columns = np.ascontiguousarray(points.T)  # (3, n): the distances' rows and the inliers' gathers run along memory
    distance = normal @ columns
    distance += offset[:, None]
    np.abs(distance, out=distance)
    inside = distance < threshold_m
    count = np.count_nonzero(inside, axis=1)
    tied = np.nonzero(count == count.max())[0]
    best = tied[int(np.argmin([distance[k][inside[k]].sum() for k in tied]))]
    inliers = inside[best]
    chosen = columns[:, inliers]
    centroid = chosen.mean(axis=1)
    chosen -= centroid[:, None]
    fitted = np.linalg.eigh(chosen @ chosen.T)[1][:, 0]  # the scatter's smallest axis (an SVD of the points: 2x slower)
    return np.append(fitted, -fitted @ centroid), inliers
