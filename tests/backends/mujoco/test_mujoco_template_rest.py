"""The packed Spiral as a resting shape of the MuJoCo rod: laid on its template, it stays."""

from __future__ import annotations

import pytest

from leobt.backends.sim.template_rest import rest_on_template, template_scenario
from leobt.catalog import parse_box, parse_object
from leobt.geometry.template import spiral_template


def test_a_rod_laid_on_its_spiral_starts_on_it_inside_the_box():
    leo, box = parse_object("PEF-972"), parse_box("270x207x80")
    start = template_scenario(leo, box, "mujoco").start_centreline(151)
    assert box.outside_m(start) < 1e-9
    template = spiral_template(box, leo).points
    assert abs(start[-1, 0] - template[-1, 0]) < 0.002 and abs(start[-1, 1] - template[-1, 1]) < 0.002


def test_pef_972_laid_on_its_spiral_rests_there_with_box_contacts():
    """The rod colliding as boxes (the foam's flat contacts) stays on the template for 3 s:
    MuJoCo's capsules, touching at points, roll over one another and spring out in 0.5 s."""
    early, rest = rest_on_template("mujoco", parse_object("PEF-972"), parse_box("270x207x80"), [0.5, 3.0],
                                   {"rod_contact": "box"})
    assert rest.fault == "" == early.fault
    assert early.simulated_s == pytest.approx(0.5, abs=0.04) and rest.simulated_s == pytest.approx(3.0, abs=0.04)
    assert rest.mean_m < 0.015 and rest.max_m < 0.03  # the 20 chords of a 46-85 mm turn stand ~5 mm off it
    assert rest.outside_m < 0.005 and rest.top_m < 0.045


def test_times_out_of_order_are_refused():
    with pytest.raises(ValueError, match="must not decrease"):
        rest_on_template("mujoco", parse_object("PEF-600"), parse_box("270x207x80"), [3.0, 0.5])
