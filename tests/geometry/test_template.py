"""The Spiral (Algorithm 1) and its capacity, checked against facts derived by hand."""

import math

import numpy as np
import pytest

from leobt.catalog import PAPER_BOXES, parse_box, parse_object
from leobt.errors import CapacityError
from leobt.geometry.template import capacity_m, semicircle_count, spiral_template

BOX = parse_box("270x207x80")
PEF = parse_object("PEF-972")


def test_points_are_evenly_spaced_and_the_length_is_l_o():
    template = spiral_template(BOX, PEF, points=400)
    steps = np.linalg.norm(np.diff(template.points, axis=0), axis=1)
    # chords of the arcs are a little shorter than the arc spacing, never longer
    assert steps.max() <= template.spacing_m + 1e-12
    assert steps.min() >= template.spacing_m * 0.999
    assert steps.sum() == pytest.approx(PEF.length_m, rel=0.005)
    assert template.length_m == pytest.approx(PEF.length_m)


def test_template_is_continuous():
    template = spiral_template(BOX, PEF, points=2000)
    steps = np.linalg.norm(np.diff(template.points, axis=0), axis=1)
    assert steps.max() < 1.0001 * template.spacing_m  # no jump between pieces


@pytest.mark.parametrize("box_spec", PAPER_BOXES)
@pytest.mark.parametrize("object_spec", ["PEF-972", "PUF-972", "SCF-972", "PEF-558"])
def test_template_stays_inside_the_box_with_a_half_width_margin(box_spec, object_spec):
    box, leo = parse_box(box_spec), parse_object(object_spec)
    template = spiral_template(box, leo, points=1000)
    half = leo.width_m / 2
    x, y = template.points[:, 0], template.points[:, 1]
    assert np.all(np.abs(y) <= box.width_m / 2 - half + 1e-9)
    # only the object's first end touches the +x wall (its end face, not its side)
    assert np.all(x <= box.length_m / 2 + 1e-9)
    assert np.all(x[1:] >= -box.length_m / 2 + half - 1e-9)
    bent = template.piece_index > 0
    assert np.all(np.abs(x[bent]) <= box.length_m / 2 - half + 1e-9)
    assert np.allclose(template.points[:, 2], half)


def test_first_point_is_the_corner_and_the_first_segment_runs_towards_minus_x():
    template = spiral_template(BOX, PEF)
    d = PEF.width_m
    assert template.points[0, :2] == pytest.approx([BOX.length_m / 2, -(BOX.width_m - d) / 2])
    first = template.points[template.piece_index == 0]
    assert np.all(np.diff(first[:, 0]) < 0)
    assert first[-1, 0] >= -BOX.length_m / 2 + BOX.width_m / 2 - 1e-9  # ends at or before C_od


def test_adjacent_passes_are_one_width_apart():
    d = PEF.width_m
    template = spiral_template(BOX, PEF, points=4000, length_m=capacity_m(BOX, d))
    # the straight passes cross x = 0 at y = ∓(w_B − d)/2 ± j·d, one width apart on each side
    crossing = np.abs(template.points[:, 0]) < template.spacing_m
    ys = np.unique(np.round(template.points[crossing, 1], 4))
    for side in (ys[ys < 0], -ys[ys > 0][::-1]):
        assert side[0] == pytest.approx(-(BOX.width_m - d) / 2, abs=1e-3)
        assert np.allclose(np.diff(side), d, atol=1e-3)
    assert len(ys) == semicircle_count(BOX, d) + 1  # the first segment and one pass per semicircle


@pytest.mark.parametrize("box_spec", PAPER_BOXES)
@pytest.mark.parametrize("width_mm", [38.0, 30.0, 34.0, 98.0])
def test_capacity_matches_the_formula(box_spec, width_mm):
    box = parse_box(box_spec)
    l_b, w_b, d = box.length_m * 1e3, box.width_m * 1e3, width_mm
    n = math.floor(w_b / d)
    expected = l_b - w_b / 2 + sum(l_b - w_b + d / 2 + math.pi * (w_b - d * j) / 2 for j in range(1, n + 1))
    assert capacity_m(box, d / 1e3) * 1e3 == pytest.approx(expected)
    assert semicircle_count(box, d / 1e3) == n


def test_a_template_at_capacity_fills_every_semicircle():
    cap = capacity_m(BOX, PEF.width_m)
    template = spiral_template(BOX, PEF, points=500, length_m=cap)
    assert template.semicircles == semicircle_count(BOX, PEF.width_m)


def test_object_longer_than_capacity_is_refused_with_both_lengths():
    nl = parse_object("NL-600")
    with pytest.raises(CapacityError) as error:
        spiral_template(BOX, nl)
    message = str(error.value)
    assert "600 mm" in message
    assert f"{capacity_m(BOX, nl.width_m) * 1e3:.0f} mm" in message


def test_paper_object_reaches_the_expected_semicircles():
    # PEF-972 in 270x207x80: first segment 166.5 mm, semicircles of π·84.5, π·65.5, π·46.5 mm
    # with 82 mm straights: 166.5 + 265.5 + 82 + 205.8 + 82 = 801.8 < 972 < 801.8 + 146.1
    assert spiral_template(BOX, PEF).semicircles == 3
