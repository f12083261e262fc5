"""most_raised: the cell of the packed points standing highest above the template's layer."""

import numpy as np
import pytest

from leobt.catalog import parse_box, parse_object
from leobt.geometry.raised import crest_xy, most_raised
from leobt.geometry.template import spiral_template
from leobt.perception.pipeline import perceive
from leobt.perception.synthetic import Rod, render, top_view_camera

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


def round_top(x: np.ndarray, y_axis: float, z_axis: np.ndarray, radius: float, step: float = 0.002) -> np.ndarray:
    """The top surface of a round rod along x, as a top-view camera samples it: a grid in xy."""
    offsets = np.arange(-radius + step / 2, radius, step)
    xs, ys = np.meshgrid(x, offsets, indexing="ij")
    zs = np.asarray(z_axis)[:, None] + np.sqrt(radius**2 - ys**2)
    return np.column_stack([xs.ravel(), (ys + y_axis).ravel(), zs.ravel()])


def raised_end_beside_a_straight(width: float, layer_z: float, axis_y: float) -> tuple[np.ndarray, np.ndarray]:
    """SCF-972 in 314x232x80: the end raised 50 mm beside the first straight (axis y = -99
    mm) along the inner one (axis ``axis_y``); the top points and the two straights' template."""
    x = np.arange(-0.10, 0.15, 0.002)
    template = np.vstack([np.column_stack([x, np.full_like(x, y), np.full_like(x, layer_z)]) for y in (-0.099, -0.065)])
    first_straight = round_top(x, -0.099, np.full_like(x, layer_z), width / 2)
    end_x = np.arange(-0.07, 0.03, 0.002)
    end = round_top(end_x, axis_y, layer_z + np.interp(end_x, [-0.07, 0.03], [0.05, 0.0]), width / 2)
    return np.vstack([first_straight, end]), template


def test_the_crest_is_found_from_a_point_on_the_flank():
    width = 0.034
    points, _ = raised_end_beside_a_straight(width, 0.017, -0.063)
    crest = crest_xy(points, np.array([-0.05, -0.053]), width)  # the first press, seen 10 mm off the axis
    assert abs(crest[1] - (-0.063)) < 0.0015
    assert crest[0] < -0.05  # towards the raised end, where the top is highest


def test_a_raised_cell_near_the_crest_is_pressed_where_it_is():
    """The cell's centre 7 mm off the crest (less than d_O/4): the closed jaws across the rod
    meet the crest from there, and the press stays on the cell (moving it by a few mm reshuffled
    which runs packed: SCF-830 in 270x207x80 lost 5 of 10 when presses moved by 0.6-2.4 mm)."""
    width = 0.034
    points, template = raised_end_beside_a_straight(width, 0.017, -0.063)
    place = most_raised(points, template, width)
    assert place is not None and place.excess_m > 0.03
    assert place.xy[1] == pytest.approx(-0.070, abs=0.001)  # the cell [-80, -60] mm: its centre
    assert place.xy[0] < -0.04  # at the raised end


def test_a_raised_end_seen_by_the_camera_is_pressed_on_its_crest():
    """The rendered frame of SCF-972 in 314x232x80's raised end (axis y = -63 mm, 50 mm up at
    its tip): the most raised cell's centre lies 6.5 mm off the axis and 8 mm back from the
    tip; the press goes onto the crest (on MuJoCo, pressed 9 mm off, the end rolled on top of
    the first straight: e 28 mm on 4 of 10 seeds)."""
    box, leo = parse_box("314x232x80"), parse_object("SCF-972")
    template = spiral_template(box, leo)
    x = np.arange(-0.12, 0.15, 0.003)
    first_straight = np.column_stack([x, np.full_like(x, -0.099), np.full_like(x, 0.017)])
    end_x = np.arange(0.03, -0.0701, -0.003)
    end = np.column_stack([end_x, np.full_like(end_x, -0.063), 0.017 + np.interp(end_x, [-0.07, 0.03], [0.05, 0.0])])
    K, T = top_view_camera()
    frame = render(K, T, (480, 640), [Rod(first_straight, leo.section), Rod(end, leo.section)], box, seed=0)
    place = most_raised(np.asarray(perceive(frame, box).inside_points), template.points, leo.width_m)
    assert place is not None and place.excess_m > 0.035
    assert place.xy[1] == pytest.approx(-0.063, abs=0.0015)
    assert place.xy[0] < -0.055
