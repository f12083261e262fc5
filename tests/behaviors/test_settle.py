"""The last press: object_lies_flat reads the packed points P against the template's layer, and
plan_press puts x* over the most raised place, down at the layer (not at the raised top)."""

from __future__ import annotations

import numpy as np
import pytest
from py_trees.blackboard import Blackboard
from scripted_backend import ScriptedBackend
from ticking import run_until_done, tree_from_yaml

from leobt.arms import Arm
from leobt.behaviors.motion import GRIPPER_CLEARANCE_M
from leobt.geometry.pose import Pose4
from leobt.catalog import parse_box, parse_object
from leobt.geometry.raised import most_raised
from leobt.geometry.reference_points import ReferenceParameters, inset_from_walls, reference_points
from leobt.geometry.template import spiral_template
from leobt.perception.hybrid_model import HybridModel
from leobt.perception.pipeline import Perception
from leobt.scenario import Scenario


def packed_top(template, width_m: float, bump_at: int | None = None, bump_m: float = 0.0) -> np.ndarray:
    """Top-surface points of the object laid on the template (a 5 mm grid across it), with
    the part within 30 mm of template point ``bump_at`` raised by ``bump_m``."""
    line = template.points
    across = np.linspace(-width_m / 3, width_m / 3, 5)
    tangent = np.gradient(line[:, :2], axis=0)
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]]) / np.linalg.norm(tangent, axis=1)[:, None]
    points = np.concatenate([np.column_stack([line[:, :2] + a * normal, line[:, 2] + width_m / 2]) for a in across])
    if bump_at is not None:
        near = np.linalg.norm(points[:, :2] - line[bump_at, :2], axis=1) < 0.03
        points[near, 2] += bump_m
    return points


def observed(scenario, inside: np.ndarray) -> None:
    template = spiral_template(scenario.box, scenario.leo)
    perception = Perception(True, "", inside_points=inside)
    Blackboard.set("/perception", perception)
    Blackboard.set("/model", HybridModel.build(perception, template))
    skeleton = scenario.start_centreline(60)
    Blackboard.set("/refs", reference_points(template, 0, skeleton, Arm.LEFT))
    Blackboard.set("/active", Arm.LEFT)
    Blackboard.set("/assistant", Arm.RIGHT)


def test_an_object_laid_on_the_template_lies_flat(scenario, tmp_path):
    template = spiral_template(scenario.box, scenario.leo)
    observed(scenario, packed_top(template, scenario.leo.width_m))
    backend = ScriptedBackend(scenario)
    tree = tree_from_yaml("root:\n  object_lies_flat: {tolerance_m: 0.012}\n", tmp_path, backend)
    assert run_until_done(tree, backend)[-1]["object_lies_flat"] == "SUCCESS"


def test_a_raised_bend_fails_the_check_and_the_press_goes_over_it_down_to_the_layer(scenario, tmp_path):
    template = spiral_template(scenario.box, scenario.leo)
    bend = int(np.argmin(template.points[:, 0]))  # the −x semicircle's apex, by the end wall
    observed(scenario, packed_top(template, scenario.leo.width_m, bump_at=bend, bump_m=0.04))
    backend = ScriptedBackend(scenario)
    tree = tree_from_yaml("root:\n  object_lies_flat: {tolerance_m: 0.012}\n", tmp_path, backend)
    history = run_until_done(tree, backend)
    assert history[-1]["object_lies_flat"] == "FAILURE"
    assert "40" in tree.root.feedback_message or "39" in tree.root.feedback_message  # mm above the layer
    run_until_done(tree_from_yaml("root:\n  plan_press\n", tmp_path, backend), backend)
    press = Blackboard.get("/refs").pressing
    apex = template.points[bend]
    assert np.linalg.norm(press.position[:2] - apex[:2]) < 0.02  # over the raised place (inset from the wall)
    assert -scenario.box.length_m / 2 < press.x - 0.015  # the closed jaws clear the end wall
    assert press.z == pytest.approx(apex[2])  # down to the layer's centre line, not the raised top
    # the jaws' length lies across the template: along i_B at the −x apex, where it runs along j_B
    assert abs(np.cos(press.theta)) > 0.98


@pytest.mark.parametrize("above_rim_m", [None, 0.009])
def test_where_the_assistant_still_presses_nothing_is_pressed_again(scenario, tmp_path, above_rim_m):
    # the object rises from under the assistant's press; a second gripper cannot press there,
    # also when the rod it presses on stands up and keeps its tool point above the rim
    template = spiral_template(scenario.box, scenario.leo)
    bend = int(np.argmin(template.points[:, 0]))
    observed(scenario, packed_top(template, scenario.leo.width_m, bump_at=bend, bump_m=0.04))
    backend = ScriptedBackend(scenario)
    apex = template.points[bend]
    z = 0.02 if above_rim_m is None else scenario.box.height_m + above_rim_m
    backend.poses[Arm.RIGHT] = Pose4(apex[0] + 0.02, apex[1], z, 0.0)
    tree = tree_from_yaml("root:\n  object_lies_flat: {tolerance_m: 0.012}\n", tmp_path, backend)
    assert run_until_done(tree, backend)[-1]["object_lies_flat"] == "SUCCESS"


def test_an_assistant_at_home_hides_nothing_below_it(scenario, tmp_path):
    """The look after both arms have left: the assistant's home is above the box's end, within
    a press's footprint of the −x apex, but it presses nothing there, so the raised bend counts."""
    template = spiral_template(scenario.box, scenario.leo)
    bend = int(np.argmin(template.points[:, 0]))
    observed(scenario, packed_top(template, scenario.leo.width_m, bump_at=bend, bump_m=0.04))
    backend = ScriptedBackend(scenario)
    apex = template.points[bend]
    backend.poses[Arm.RIGHT] = Pose4(apex[0] + 0.02, apex[1], scenario.box.height_m + 0.2, 0.0)
    tree = tree_from_yaml("root:\n  object_lies_flat: {tolerance_m: 0.012}\n", tmp_path, backend)
    assert run_until_done(tree, backend)[-1]["object_lies_flat"] == "FAILURE"


@pytest.mark.parametrize("from_palms_m", [-0.002, 0.005])
def test_a_press_that_the_wall_inset_would_bring_onto_the_assistant_goes_to_another_raised_place(scenario, tmp_path, from_palms_m):
    """A tail's end propped up in the −x, −y corner stands highest, beyond the assistant's
    reach; inset from both walls, its press would come down just closer than two gripper radii
    from the assistant (then another place is pressed), or just farther (then it is pressed:
    coming straight down, the palms need no path clearance)."""
    template = spiral_template(scenario.box, scenario.leo)
    top = packed_top(template, scenario.leo.width_m)
    corner = np.array([-scenario.box.length_m / 2 + 0.0005, -scenario.box.width_m / 2 + 0.0005])
    end = np.column_stack([corner + np.stack(np.meshgrid(*[np.linspace(0, 0.004, 4)] * 2), -1).reshape(-1, 2),
                           np.full(16, 0.09)])  # the end's top, 90 mm up in the corner
    observed(scenario, np.vstack([top, end]))
    backend = ScriptedBackend(scenario)
    run_until_done(tree_from_yaml("root:\n  plan_press\n", tmp_path, backend), backend)
    at_corner = Blackboard.get("/refs").pressing  # nothing pressed yet: the corner, inset from both walls
    assert np.linalg.norm(at_corner.position[:2] - corner) > 0.02
    palms = 2 * backend.gripper_size_m[0]
    away = (at_corner.position[:2] - corner) / np.linalg.norm(at_corner.position[:2] - corner)
    assistant = at_corner.position[:2] + (palms + from_palms_m) * away
    assert np.linalg.norm(end[:, :2] - assistant, axis=1).min() > palms + GRIPPER_CLEARANCE_M  # beyond its reach
    backend.poses[Arm.RIGHT] = Pose4(assistant[0], assistant[1], 0.02, 0.0)
    run_until_done(tree_from_yaml("root:\n  plan_press\n", tmp_path, backend), backend)
    press = Blackboard.get("/refs").pressing
    assert np.linalg.norm(press.position[:2] - assistant) > palms
    assert (press == at_corner) == (from_palms_m > 0)


def test_a_crest_the_wall_inset_takes_back_is_pressed_from_the_cell(tmp_path):
    """PUF-700 in 300x220x80 on MuJoCo: the crest of a bend at the −x apex lay more than d_O/4
    from its cell's centre, towards the wall; inset from the wall, the two presses came within
    1.7 mm, and the one moved pushed the object out of the box. Pressed from the cell, as
    before the crest rule, it packs (seed 12, e 18.3 mm)."""
    scenario = Scenario(leo=parse_object("PEF-600"), box=parse_box("270x207x80"))
    template = spiral_template(scenario.box, scenario.leo)
    bend = int(np.argmin(template.points[:, 0]))
    points = packed_top(template, scenario.leo.width_m, bump_at=bend, bump_m=0.04)
    near = np.linalg.norm(points[:, :2] - template.points[bend, :2], axis=1) < 0.03
    points[near, 0] -= 0.015  # the bend's top leans towards the −x wall
    observed(scenario, points)
    place = most_raised(points, template.points, scenario.leo.width_m)
    assert np.linalg.norm(place.xy - place.cell_xy) > scenario.leo.width_m / 4  # the crest, off the cell
    backend = ScriptedBackend(scenario)
    run_until_done(tree_from_yaml("root:\n  plan_press\n", tmp_path, backend), backend)
    press = Blackboard.get("/refs").pressing
    at_cell = inset_from_walls(np.array([*place.cell_xy, template.points[place.cell_index, 2]]),
                               press.theta, template, ReferenceParameters(), closed=True)
    assert press.position == pytest.approx(at_cell)
