"""Specs as users type them, the paper's catalog, and one-line errors for bad specs."""

import math

import pytest

from leobt.catalog import MATERIALS, PAPER_OBJECTS, Shape, parse_box, parse_object
from leobt.errors import LeobtError, SpecError
from leobt.scenario import ScenarioError, scenario_from_mapping


def test_paper_materials_match_the_properties_table():
    assert MATERIALS["PEF"].density_kg_m3 == 16.17 and MATERIALS["PEF"].youngs_modulus_pa == 0.992e6
    assert MATERIALS["NL"].youngs_modulus_pa == 0.032e6
    shapes = {code: (m.section.shape, m.section.width_m) for code, m in MATERIALS.items()}
    assert shapes == {
        "PEF": (Shape.CIRCLE, 0.038),
        "PUF": (Shape.SQUARE, 0.030),
        "SCF": (Shape.RING, 0.034),
        "NL": (Shape.CIRCLE, 0.098),
    }
    assert len(PAPER_OBJECTS) == 13
    relaxing = {code: (m.relaxing_fraction, m.relaxation_time_s) for code, m in MATERIALS.items() if m.relaxing_fraction}
    assert relaxing == {"PEF": (0.6, 10.0), "PUF": (0.6, 10.0)}  # assumed, not in the table: docs/simulation.md, "Stress relaxation"


def test_object_specs_with_and_without_width():
    leo = parse_object("PEF-972")
    assert (leo.length_m, leo.width_m, leo.name) == (0.972, 0.038, "PEF-972-38")
    assert parse_object("PEF-972-40").width_m == pytest.approx(0.040)
    assert parse_object("pef-600").material.code == "PEF"


def test_second_moments_of_the_sections():
    assert parse_object("PEF-972").section.second_moment_m4 == pytest.approx(math.pi * 0.038**4 / 64)
    assert parse_object("PUF-972").section.second_moment_m4 == pytest.approx(0.030**4 / 12)
    ring = parse_object("SCF-972").section
    assert ring.second_moment_m4 == pytest.approx(math.pi * (0.034**4 - 0.014**4) / 64)


@pytest.mark.parametrize(
    "spec, words",
    [("PEF", "MATERIAL-LENGTH"), ("XYZ-100", "unknown material"), ("PEG-972", "did you mean 'PEF'"),
     ("PEF-0", "positive"), ("PEF-972-0", "positive")],
)
def test_bad_object_specs_say_what_is_accepted(spec, words):
    with pytest.raises(SpecError) as error:
        parse_object(spec)
    assert words in str(error.value) and "\n" not in str(error.value)


def test_box_specs():
    box = parse_box("270x207x80")
    assert (box.length_m, box.width_m, box.height_m) == (0.27, 0.207, 0.08)
    for bad in ("270x207", "270*207*80", "207x270x80", "0x0x0"):
        with pytest.raises(SpecError):
            parse_box(bad)


def test_how_far_points_lie_outside_a_box():
    box = parse_box("270x207x80")
    assert box.outside_m([[0.135, -0.1035, 0.08], [0.0, 0.0, 0.019]]) == 0.0  # on the inner faces and the rim
    assert box.outside_m([[0.145, 0.0, 0.02], [0.0, -0.1085, 0.02]]) == pytest.approx(0.010)
    assert box.outside_m([[0.138, 0.1075, 0.0]]) == pytest.approx(0.005)  # past a corner: the diagonal
    assert box.outside_m([[0.0, 0.0, 0.095]]) == pytest.approx(0.015)  # above the rim
    assert box.outside_m([]) == 0.0


def test_custom_material_from_a_scenario_mapping():
    scenario = scenario_from_mapping(
        {
            "object": "EVA-700",
            "box": "300x220x90",
            "materials": {"EVA": {"density_kg_m3": 30, "youngs_modulus_mpa": 0.5, "section": "square", "width_mm": 40}},
        }
    )
    assert scenario.leo.material.youngs_modulus_pa == 0.5e6
    assert scenario.leo.section.second_moment_m4 == pytest.approx(0.04**4 / 12)
    with pytest.raises(LeobtError, match="'hexagon'; accepted: circle, square, ring"):
        scenario_from_mapping(
            {"object": "EVA-700", "box": "300x220x90",
             "materials": {"EVA": {"density_kg_m3": 30, "youngs_modulus_mpa": 0.5, "section": "hexagon", "width_mm": 40}}}
        )
    relaxing = scenario_from_mapping(
        {"object": "EVA-700", "box": "300x220x90",
         "materials": {"EVA": {"density_kg_m3": 30, "youngs_modulus_mpa": 0.5, "section": "square", "width_mm": 40,
                               "relaxing_fraction": 0.3, "relaxation_time_s": 20}}}
    )
    assert (relaxing.leo.material.relaxing_fraction, relaxing.leo.material.relaxation_time_s) == (0.3, 20.0)
    assert scenario.leo.material.relaxing_fraction == 0.0
    for bad in ({"relaxing_fraction": 1.0}, {"relaxation_time_s": 0}):
        with pytest.raises(LeobtError, match="relaxing_fraction below 1 and a positive relaxation_time_s"):
            scenario_from_mapping(
                {"object": "EVA-700", "box": "300x220x90",
                 "materials": {"EVA": {"density_kg_m3": 30, "youngs_modulus_mpa": 0.5, "section": "square",
                                       "width_mm": 40, **bad}}}
            )
    with pytest.raises(ScenarioError, match="did you mean 'start'"):
        scenario_from_mapping({"object": "PEF-972", "box": "270x207x80", "strat": {}})
