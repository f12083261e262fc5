"""Synthetic top-view frames of known rods, rendered once per test session."""

from __future__ import annotations

import numpy as np
import pytest

from leobt.catalog import parse_box, parse_object
from leobt.perception.synthetic import Rod, arc_centreline, drape_over_rim, render, s_centreline, straight_centreline, top_view_camera

BOX = parse_box("270x207x80")
SHAPE = (480, 640)


def frame_of(centreline: np.ndarray, spec: str, seed: int = 0, camera: dict | None = None):
    """A noisy L515-like frame of one rod beside (or in) the paper's small box."""
    K, T = top_view_camera(**(camera or {}))
    return render(K, T, SHAPE, [Rod(centreline, parse_object(spec).section)], BOX, seed=seed)


@pytest.fixture(scope="session")
def box():
    return BOX


@pytest.fixture(scope="session")
def arc_scene():
    """PEF-972 in an arc of radius 0.27 m about the box centre, open towards +y."""
    leo = parse_object("PEF-972")
    radius = 0.25 + leo.width_m / 2
    line = arc_centreline(leo.length_m, radius, -np.pi / 2 - leo.length_m / radius / 2, leo.width_m / 2)
    return leo, line, frame_of(line, "PEF-972", seed=1)


@pytest.fixture(scope="session")
def straight_scene():
    leo = parse_object("SCF-600")
    line = straight_centreline(leo.length_m, (-0.3, -0.22), 0.0, leo.width_m / 2)
    return leo, line, frame_of(line, "SCF-600", seed=2)


@pytest.fixture(scope="session")
def s_scene():
    leo = parse_object("PUF-830")
    line = s_centreline(leo.length_m, 0.05, (0.0, -0.25), 0.0, leo.width_m / 2)
    return leo, line, frame_of(line, "PUF-830", seed=3)


@pytest.fixture(scope="session")
def packed_scene():
    """PEF-972: its first end inside the box along the −y wall, leaving over the +x wall."""
    leo = parse_object("PEF-972")
    y = -(BOX.width_m - leo.width_m) / 2 + 0.01  # 10 mm off the -y wall
    path = np.array([[-0.10, y], [0.60, y]])
    line = drape_over_rim(path, BOX, leo.width_m)
    return leo, line, frame_of(line, "PEF-972", seed=4)
