"""The last cycle's hold: places_object_end reads /refs, hold_for_set waits 3τ of a relaxing
material on the backend's clock and nothing for one that does not relax."""

from __future__ import annotations

import dataclasses

import pytest
from py_trees.blackboard import Blackboard
from scripted_backend import ScriptedBackend
from ticking import run_until_done, tree_from_yaml

from leobt.arms import Arm
from leobt.catalog import parse_object
from leobt.geometry.reference_points import reference_points
from leobt.geometry.template import spiral_template


def planned(scenario, last: bool) -> None:
    """/refs of PEF-972's first cycle, or of its last (the object's end)."""
    template = spiral_template(scenario.box, scenario.leo)
    skeleton = scenario.start_centreline(60)
    refs = reference_points(template, 0, skeleton, Arm.LEFT)
    Blackboard.set("/refs", dataclasses.replace(refs, is_end=True) if last else refs)


@pytest.mark.parametrize("last", [False, True])
def test_places_object_end_succeeds_only_in_the_cycle_that_places_the_end(scenario, tmp_path, last):
    planned(scenario, last)
    backend = ScriptedBackend(scenario)
    history = run_until_done(tree_from_yaml("root:\n  places_object_end\n", tmp_path, backend), backend)
    assert history[-1]["places_object_end"] == ("SUCCESS" if last else "FAILURE")


def test_without_reference_points_places_object_end_fails_saying_so(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    tree = tree_from_yaml("root:\n  places_object_end\n", tmp_path, backend)
    run_until_done(tree, backend)
    assert "no reference points" in tree.root.feedback_message


def test_a_relaxing_foam_is_held_for_its_time_constants_on_the_backend_clock(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    tree = tree_from_yaml("root:\n  hold_for_set: {time_constants: 2}\n", tmp_path, backend)
    history = run_until_done(tree, backend)
    assert history[-1]["hold_for_set"] == "SUCCESS"
    assert backend.clock == pytest.approx(2 * scenario.leo.material.relaxation_time_s, abs=2 * backend.control_period_s)
    assert "held 20 s" in tree.root.feedback_message and "52%" in tree.root.feedback_message  # 0.6·(1 − e^−2)
    assert not any(call[0] in ("start_motion", "start_gripper") for call in backend.calls)


def test_a_material_that_does_not_relax_is_not_held(scenario, tmp_path):
    elastic = dataclasses.replace(scenario, leo=parse_object("SCF-972"))
    backend = ScriptedBackend(elastic)
    tree = tree_from_yaml("root:\n  hold_for_set: {time_constants: 3}\n", tmp_path, backend)
    history = run_until_done(tree, backend)
    assert history[-1]["hold_for_set"] == "SUCCESS" and backend.clock <= backend.control_period_s
    assert "does not relax" in tree.root.feedback_message
