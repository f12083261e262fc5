"""The report's top view takes the shape of what it draws."""

import numpy as np
import pytest

from leobt.catalog import parse_box, parse_object
from leobt.geometry.template import spiral_template
from leobt.report.plots import top_view_size, plot_final

TEMPLATE = spiral_template(parse_box("270x207x80"), parse_object("PEF-972"), points=150)


def test_a_rod_lying_far_outside_makes_a_wide_low_figure_and_the_packed_box_a_tall_one():
    x = np.linspace(-0.9, 0.0, 50)
    far = np.column_stack([x, 0.1 * x, np.full_like(x, 0.019)])
    packed = TEMPLATE.points
    width_far, height_far = top_view_size(TEMPLATE, [far], None)
    width_in, height_in = top_view_size(TEMPLATE, [packed], None)
    assert width_far == width_in == 7.5
    # The box is 270 x 207 mm: its plot is 6·207/270 = 4.6 in tall; the far rod's span is
    # 1.035 m x 0.207 m, whose plot would be 1.2 in, clamped to 2 in.
    assert height_in == pytest.approx(6.0 * 0.207 / 0.270 + 1.8)
    assert height_far == pytest.approx(2.0 + 1.8)


def test_the_true_centre_line_counts_in_the_extent(tmp_path):
    line = np.array([[0.0, -0.1, 0.02], [0.0, 0.5, 0.02]])
    assert top_view_size(TEMPLATE, [], line)[1] == pytest.approx(6.5 + 1.8)  # 0.6 m tall: clamped
    plot_final(TEMPLATE, TEMPLATE.points, np.zeros((0, 3)), tmp_path / "final.png", "packed", line)
    assert (tmp_path / "final.png").read_bytes()[:4] == b"\x89PNG"
