"""The discretization: masses, stiffnesses and inertias from the catalog's material and section."""

import math

import numpy as np
import pytest

from leobt.backends.sim.rod import RodDiscretization, centreline_from_segments, segment_centres
from leobt.catalog import parse_object


def test_segments_add_up_to_the_object():
    leo = parse_object("PEF-600")
    rod = RodDiscretization(leo, segments=20)
    assert rod.segment_length_m * 20 == pytest.approx(0.6)
    assert rod.segment_mass_kg * 20 == pytest.approx(leo.mass_kg)


@pytest.mark.parametrize("spec, second_moment", [
    ("PEF-600", math.pi * 0.038**4 / 64),
    ("PUF-600", 0.030**4 / 12),
    ("SCF-600", math.pi * (0.034**4 - 0.014**4) / 64),
])
def test_joint_stiffness_is_e_i_over_segment_length(spec, second_moment):
    leo = parse_object(spec)
    rod = RodDiscretization(leo, segments=12)
    assert rod.joint_stiffness_nm_per_rad == pytest.approx(leo.material.youngs_modulus_pa * second_moment / 0.05)


def test_a_clamped_first_joint_is_twice_as_stiff():
    rod = RodDiscretization(parse_object("PUF-600"), segments=10)
    stiffness = rod.joint_stiffnesses(clamped_first=True)
    assert stiffness.shape == (9,)
    assert stiffness[0] == pytest.approx(2 * stiffness[1])
    assert np.all(stiffness[1:] == stiffness[1])


def test_inertia_of_a_solid_cylinder_segment_and_its_scaling():
    leo = parse_object("PEF-600")
    rod = RodDiscretization(leo, segments=20, inertia_scale=100.0)
    m, r, length = rod.segment_mass_kg, 0.019, 0.03
    physical = rod.physical_inertia()
    assert physical.axial == pytest.approx(m * r**2 / 2)
    assert physical.transverse == pytest.approx(m * (3 * r**2 + length**2) / 12)
    assert rod.scaled_inertia().transverse == pytest.approx(100 * physical.transverse)
    assert rod.angular_damping(0.1) == pytest.approx(0.001)


def test_scaling_the_inertia_raises_the_stable_step_tenfold_per_hundred():
    leo = parse_object("PEF-600")
    # The segment's own rotational inertia dominates its inertia about the joint for short
    # segments, so Is = 100 gives nearly sqrt(100) = 10 times the step.
    ratio = RodDiscretization(leo, inertia_scale=100.0).stable_step_s / RodDiscretization(leo, inertia_scale=1.0).stable_step_s
    assert 5.0 < ratio <= 10.0


def test_nodes_follow_a_curved_centreline_with_exact_segment_lengths():
    rod = RodDiscretization(parse_object("PEF-600"), segments=20)
    angle = np.linspace(0.0, math.pi, 400)
    radius = 0.6 / math.pi
    arc = np.column_stack([radius * np.cos(angle), radius * np.sin(angle), np.full(400, 0.019)])
    nodes = rod.nodes_from_centreline(arc)
    assert nodes.shape == (21, 3)
    assert np.allclose(np.linalg.norm(np.diff(nodes, axis=0), axis=1), rod.segment_length_m)
    assert np.allclose(np.linalg.norm(nodes[:, :2], axis=1), radius, atol=2e-3)


def test_centreline_rebuilt_from_segment_centres_and_axes():
    nodes = np.array([[0.0, 0, 0], [0.1, 0, 0], [0.2, 0.0, 0], [0.2, 0.1, 0]])
    axes = np.diff(nodes, axis=0) / 0.1
    line = centreline_from_segments(segment_centres(nodes), axes, 0.1)
    assert np.allclose(line, nodes)


@pytest.mark.parametrize("spec", ["NL-600", "PEF-600", "SCF-558"])
def test_the_round_surface_ends_at_the_objects_ends_and_covers_it(spec):
    """Every segment's capsule (its axis from a to b, caps of radius r) stays within [0, L], and
    together they reach both ends: the 98 mm pillow in 30 mm segments, where the end segments'
    neighbours' caps reached 19 mm past the ends, and the thinner rods, whose inner capsules
    span their whole segments."""
    rod = RodDiscretization(parse_object(spec), segments=20)
    ell, r, n = rod.segment_length_m, rod.radius_m, rod.segments
    extents = []
    for k in range(n):
        a, b = rod.capsule_axis(k)
        assert 0.0 <= b - a <= ell
        extents.append((k * ell + a - r, k * ell + b + r))
    low, high = np.array(extents).T
    assert low.min() == pytest.approx(0.0, abs=1e-12) and high.max() == pytest.approx(rod.leo.length_m)
    assert np.all(low >= -1e-12) and np.all(high <= rod.leo.length_m + 1e-12)
    if r < ell:  # away from the ends, the cylinders join across every joint
        assert all(rod.capsule_axis(k) == (0.0, ell) for k in range(1, n - 1))
    with pytest.raises(ValueError):
        rod.capsule_axis(n)
