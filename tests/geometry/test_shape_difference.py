"""e_in, e_out, e (w = s/M) and the similarity table, on clouds with known distances."""

import numpy as np
import pytest

from leobt.catalog import parse_box, parse_object
from leobt.geometry.correspondence import correspondences, split_index
from leobt.geometry.shape_difference import ideal_shape_difference, shape_difference, similarity
from leobt.geometry.template import spiral_template

BOX, PEF = parse_box("270x207x80"), parse_object("PEF-972")


def surface_cloud(centre_line: np.ndarray, radius: float, per_point: int = 24) -> np.ndarray:
    """Points on the surface of a tube of the given radius around a centre line."""
    tangent = np.gradient(centre_line, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    normal = np.cross(tangent, [0, 0, 1.0])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    binormal = np.cross(tangent, normal)
    angles = np.linspace(0, 2 * np.pi, per_point, endpoint=False)
    ring = np.cos(angles)[None, :, None] * normal[:, None] + np.sin(angles)[None, :, None] * binormal[:, None]
    return (centre_line[:, None, :] + radius * ring).reshape(-1, 3)


def test_perfect_match_gives_zero():
    template = spiral_template(BOX, PEF, points=300)
    s = 120
    result = shape_difference(template.points[:s], template.points, s, template.points)
    assert result.e_in == pytest.approx(0.0, abs=1e-12)
    assert result.e_out == pytest.approx(0.0, abs=1e-12)
    assert result.e == pytest.approx(0.0, abs=1e-12)
    assert result.w == pytest.approx(s / 300)


def test_surface_cloud_around_the_packed_centre_line_gives_half_width():
    template = spiral_template(BOX, PEF, points=600)
    radius = PEF.width_m / 2
    cloud = surface_cloud(template.points, radius)
    # the whole object packed: e = e_in = distance from the surface to the centre line = d_O/2
    result = shape_difference(cloud, template.points, template.count, template.points)
    assert result.e == pytest.approx(ideal_shape_difference(PEF.section), rel=0.01)


def test_outside_part_offset_by_a_known_distance():
    template = spiral_template(BOX, PEF, points=300)
    offset = np.array([0.0, -0.2, 0.0])
    s = 100
    outside = template.points[s - 1 :] + offset  # the rest lies 200 mm off, straight moved
    p_hat = correspondences(template.length_to_end, outside)
    assert split_index(template.length_to_end, template.length_to_end[s - 1]) == s - 1
    result = shape_difference(template.points[:s], template.points, s, p_hat)
    # chords of the arcs are shorter than the arc spacing: correspondences slide by < 1 µm
    assert result.e_out == pytest.approx(0.2, rel=1e-4)
    assert result.e == pytest.approx((1 - s / 300) * 0.2, rel=1e-4)


def test_nothing_packed_gives_e_in_zero_and_e_equal_to_e_out():
    template = spiral_template(BOX, PEF, points=100)
    line = np.column_stack([np.linspace(0.3, 0.3 + PEF.length_m, 100), np.full(100, -0.2), np.full(100, 0.019)])
    result = shape_difference(np.empty((0, 3)), template.points, 0, correspondences(template.length_to_end, line))
    assert result.e_in == 0.0
    assert result.e == result.e_out > 0


def test_similarity_of_a_surface_cloud_is_half_width_with_small_variance():
    template = spiral_template(BOX, PEF, points=600)
    cloud = surface_cloud(template.points, PEF.width_m / 2)
    result = similarity(cloud, template.points)
    assert result.mean == pytest.approx(PEF.width_m / 2, rel=0.02)
    assert result.variance < (0.001) ** 2
    assert result.within_3_sigma > 0.97


def test_a_square_rod_laid_on_the_template_reads_its_top_face_not_half_its_side():
    puf = parse_object("PUF-558")
    template = spiral_template(BOX, puf, points=600)
    half = puf.width_m / 2
    tangent = np.gradient(template.points[:, :2], axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    across = np.column_stack([-tangent[:, 1], tangent[:, 0]])
    # the top face seen from above: evenly across its width, a/2 above the centre line
    offsets = np.linspace(-half, half, 41)
    cloud = np.concatenate([np.column_stack([template.points[:, :2] + u * across, template.points[:, 2] + half]) for u in offsets])
    result = shape_difference(cloud, template.points, template.count, template.points)
    assert result.e == pytest.approx(ideal_shape_difference(puf.section), rel=0.01)
    assert ideal_shape_difference(puf.section) == pytest.approx(1.148 * half, rel=1e-3)
    assert result.e > 1.1 * half  # d_O/2, the paper's e*, would call it 15 % off
