"""most_raised: the cell of the packed points standing highest above the template's layer."""

import numpy as np
import pytest

from leobt.catalog import parse_box, parse_object
from leobt.geometry.raised import most_raised
from leobt.geometry.template import spiral_template

TEMPLATE = spiral_template(parse_box("270x207x80"), parse_object("PUF-558"))
WIDTH = 0.030


def on_template(step: int = 1) -> np.ndarray:
    """Top points of the object lying on the template: d_O/2 above its centre line."""
    points = TEMPLATE.points[::step].copy()
    points[:, 2] += WIDTH / 2
    return np.repeat(points, 6, axis=0) + np.random.default_rng(0).normal(0, [0.004, 0.004, 0.0005], (len(points) * 6, 3))


def test_an_object_on_the_template_stands_no_higher_than_the_noise():
    place = most_raised(on_template(), TEMPLATE.points, WIDTH)
    assert place is not None and abs(place.excess_m) < 0.003


def test_a_bend_propped_up_a_wall_is_found_with_its_height():
    points = on_template()
    apex = TEMPLATE.points[np.argmin(TEMPLATE.points[:, 0])]
    near = np.linalg.norm(points[:, :2] - apex[:2], axis=1) < 0.04
    points[near, 2] += 0.035
    place = most_raised(points, TEMPLATE.points, WIDTH)
    assert np.linalg.norm(place.xy - apex[:2]) < 0.03
    assert place.excess_m == pytest.approx(0.035, abs=0.003)
    assert np.linalg.norm(TEMPLATE.points[place.template_index, :2] - place.xy) < 0.02


def test_no_packed_points_is_no_place():
    assert most_raised(np.empty((0, 3)), TEMPLATE.points, WIDTH) is None
    assert most_raised(on_template()[:3], TEMPLATE.points, WIDTH) is None  # a few stray points are no place
