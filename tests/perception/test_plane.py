"""ransac_plane: the dominant plane of a cloud with outliers, the same on every call."""

import numpy as np

from leobt.perception.plane import ransac_plane


def _tilted_table(rng: np.random.Generator, noise_m: float) -> tuple[np.ndarray, np.ndarray]:
    """(points, unit normal): 800 points on a plane tilted 3° about x, 0.01 m up, plus 200 above it."""
    tilt = np.radians(3.0)
    normal = np.array([0.0, -np.sin(tilt), np.cos(tilt)])
    xy = rng.uniform(-0.5, 0.5, (800, 2))
    z = 0.01 + xy[:, 1] * np.tan(tilt) + rng.normal(0, noise_m, 800) / np.cos(tilt)
    table = np.column_stack([xy, z])
    clutter = np.column_stack([rng.uniform(-0.5, 0.5, (200, 2)), rng.uniform(0.03, 0.3, 200)])
    return np.vstack([table, clutter]), normal


def test_finds_the_plane_through_most_points():
    points, normal = _tilted_table(np.random.default_rng(7), noise_m=0.0005)
    plane, inliers = ransac_plane(points, 0.003, 40)
    plane *= np.sign(plane[2])
    assert np.isclose(np.linalg.norm(plane[:3]), 1.0)
    # 800 samples of σ 0.5 mm: the least-squares normal is within a few hundredths of a degree.
    assert np.degrees(np.arccos(plane[:3] @ normal)) < 0.1
    assert abs(-plane[3] - 0.01 * normal[2]) < 0.0002  # distance of the plane from the origin
    assert inliers[:800].mean() > 0.99 and not inliers[800:].any()  # 3 mm = 6 σ; clutter ≥ 20 mm up


def test_the_same_points_give_the_same_plane_and_the_seed_only_picks_the_triples():
    points, _ = _tilted_table(np.random.default_rng(8), noise_m=0.0012)
    first, again = ransac_plane(points, 0.003, 40), ransac_plane(points, 0.003, 40)
    assert np.array_equal(first[0], again[0]) and np.array_equal(first[1], again[1])
    other = ransac_plane(points, 0.003, 40, seed=1)[0]
    assert np.degrees(np.arccos(abs(other[:3] @ first[0][:3]))) < 0.2


def test_points_spanning_no_plane_give_none():
    line = np.column_stack([np.linspace(0, 1, 60), np.zeros(60), np.zeros(60)])
    assert ransac_plane(line, 0.003, 40) is None
