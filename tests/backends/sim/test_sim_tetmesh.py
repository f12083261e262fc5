"""The soft body's tetrahedral mesh: conforming, positively oriented, the object's volume."""

from collections import Counter

import numpy as np
import pytest

from leobt.backends.sim.tetmesh import rod_tet_mesh
from leobt.catalog import parse_object


def _line(leo, count=40):
    return np.column_stack([np.linspace(0.0, leo.length_m, count), np.zeros(count), np.full(count, leo.width_m / 2)])


@pytest.mark.parametrize("spec", ["PUF-300", "PEF-300", "SCF-300", "NL-600"])
def test_the_mesh_is_conforming_and_positively_oriented(spec):
    leo = parse_object(spec)
    mesh = rod_tet_mesh(leo, _line(leo))
    a, b, c, d = (mesh.nodes[mesh.tets[:, i]] for i in range(4))
    assert np.all(np.einsum("ij,ij->i", np.cross(b - a, c - a), d - a) > 0)
    # Every triangular face is shared by at most two tetrahedra, and the faces used once form
    # a closed surface (Euler: V − E + F = 2 for a solid, 0 for the ring's torus-like tube).
    faces = Counter(tuple(sorted(t[list(f)])) for t in mesh.tets for f in ((0, 1, 2), (0, 1, 3), (0, 2, 3), (1, 2, 3)))
    assert max(faces.values()) == 2
    boundary = [f for f, n in faces.items() if n == 1]
    edges = {tuple(sorted(e)) for f in boundary for e in ((f[0], f[1]), (f[0], f[2]), (f[1], f[2]))}
    vertices = {v for f in boundary for v in f}
    euler = len(vertices) - len(edges) + len(boundary)
    assert euler == (0 if spec.startswith("SCF") else 2)


def test_a_square_section_mesh_has_the_object_volume_and_centre_line():
    leo = parse_object("PUF-300")
    mesh = rod_tet_mesh(leo, _line(leo), cells_across=3)
    assert mesh.volume_m3() == pytest.approx(leo.section.area_m2 * leo.length_m, rel=1e-9)
    line = mesh.centreline()
    assert np.allclose(line[:, 1:], [0.0, leo.width_m / 2], atol=1e-12)
    assert line[-1, 0] == pytest.approx(0.3)


def test_a_circle_section_approaches_its_area_with_finer_cells():
    leo = parse_object("PEF-300")
    coarse = rod_tet_mesh(leo, _line(leo), cells_across=2).volume_m3()
    fine = rod_tet_mesh(leo, _line(leo), cells_across=6).volume_m3()
    exact = leo.section.area_m2 * leo.length_m
    assert abs(fine - exact) < abs(coarse - exact) and fine == pytest.approx(exact, rel=0.03)
