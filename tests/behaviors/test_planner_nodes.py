"""The loop's steps: choosing the active arm, swapping roles, planning references, counting
cycles, and the two tests that end the loop."""

from __future__ import annotations

import numpy as np
import pytest
from py_trees.blackboard import Blackboard
from scripted_backend import ScriptedBackend
from ticking import run_ticks, tree_from_yaml

from leobt.arms import Arm
from leobt.catalog import parse_object
from leobt.geometry.shape_difference import ShapeDifference
from leobt.geometry.template import spiral_template
from leobt.perception.config import PerceptionConfig
from leobt.perception.hybrid_model import HybridModel
from leobt.perception.pipeline import Perception


def line(x0: float, x1: float, y: float = -0.2) -> np.ndarray:
    return np.column_stack([np.linspace(x0, x1, 30), np.full(30, y), np.full(30, 0.019)])


def tick_once(text: str, tmp_path, backend) -> tuple[str, str]:
    tree = tree_from_yaml(f"root:\n  {text}\n", tmp_path, backend)
    run_ticks(tree, backend, 1)
    return tree.root.status.name, tree.root.feedback_message


@pytest.mark.parametrize(("x0", "x1", "nearest"), [(-0.9, -0.3, Arm.LEFT), (0.3, 0.9, Arm.RIGHT)])
def test_the_active_arm_is_the_one_nearer_to_the_skeleton(scenario, tmp_path, x0, x1, nearest):
    Blackboard.set("/perception", Perception(True, "", skeleton=line(x0, x1)))
    status, _ = tick_once("choose_active_arm", tmp_path, ScriptedBackend(scenario))
    assert status == "SUCCESS"
    assert (Blackboard.get("/active"), Blackboard.get("/assistant"), Blackboard.get("/nearest")) == (nearest, nearest.other, nearest)


def test_choosing_again_keeps_the_roles_and_the_condition_sees_the_difference(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    Blackboard.set("/active", Arm.LEFT)
    Blackboard.set("/assistant", Arm.RIGHT)
    Blackboard.set("/perception", Perception(True, "", skeleton=line(0.3, 0.9)))
    assert tick_once("choose_active_arm", tmp_path, backend)[0] == "SUCCESS"
    assert Blackboard.get("/active") is Arm.LEFT and Blackboard.get("/nearest") is Arm.RIGHT
    status, message = tick_once("active_is_nearest", tmp_path, backend)
    assert status == "FAILURE" and message == "right is nearer to P^O but left is active"
    assert tick_once("swap_roles", tmp_path, backend)[0] == "SUCCESS"
    assert (Blackboard.get("/active"), Blackboard.get("/assistant")) == (Arm.RIGHT, Arm.LEFT)
    assert tick_once("active_is_nearest", tmp_path, backend)[0] == "SUCCESS"


def test_with_nothing_outside_the_active_arm_stays(scenario, tmp_path):
    Blackboard.set("/active", Arm.RIGHT)
    Blackboard.set("/perception", Perception(True, ""))
    assert tick_once("choose_active_arm", tmp_path, ScriptedBackend(scenario))[0] == "SUCCESS"
    assert Blackboard.get("/nearest") is Arm.RIGHT


def observe_the_start(scenario, active: Arm):
    """/model from the rod straight beside the box (its start), /active; the template."""
    template = spiral_template(scenario.box, scenario.leo)
    skeleton = scenario.start_centreline(60)
    perception = Perception(True, "", skeleton=skeleton, outside_points=skeleton)
    Blackboard.set("/model", HybridModel.build(perception, template))
    Blackboard.set("/active", active)
    return template


@pytest.mark.parametrize("active", [Arm.LEFT, Arm.RIGHT])
def test_placing_point_is_delta_l_from_the_j_axis_on_the_active_side(scenario, tmp_path, active):
    template = observe_the_start(scenario, active)
    status, _ = tick_once("plan_references: {placing_offset_m: 0.05}", tmp_path, ScriptedBackend(scenario))
    assert status == "SUCCESS"
    refs = Blackboard.get("/refs")
    assert refs.placing.x * active.side == pytest.approx(0.05, abs=template.spacing_m)
    # p^F lies about δ_f = 100 mm from p^L
    assert np.linalg.norm(refs.fixing.position[:2] - refs.placing.position[:2]) >= 0.1


def test_wide_grippers_get_at_least_two_radii_between_p_l_and_p_f(scenario, tmp_path):
    """NL-600's palms are 82 mm in radius: the paper's δ_f = 100 mm would put them together."""
    template = observe_the_start(scenario, Arm.LEFT)
    backend = ScriptedBackend(scenario)
    backend.gripper_size_m = (0.082, 0.17)
    status, _ = tick_once("plan_references: {fixing_distance_m: 0.10}", tmp_path, backend)
    assert status == "SUCCESS"
    refs = Blackboard.get("/refs")
    assert np.linalg.norm(refs.fixing.position[:2] - refs.placing.position[:2]) >= 0.164 - template.spacing_m


def test_the_cycle_guard_stops_a_loop_that_does_not_end(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    tree = tree_from_yaml("root:\n  next_cycle: {max_cycles: 2}\n", tmp_path, backend)
    history = run_ticks(tree, backend, 3)
    assert [h["next_cycle"] for h in history] == ["SUCCESS", "SUCCESS", "FAILURE"]
    assert Blackboard.get("/cycle") == 2
    assert "max_cycles = 2" in tree.root.feedback_message


@pytest.mark.parametrize(("e_mm", "status"), [(19.0, "SUCCESS"), (23.5, "SUCCESS"), (24.0, "FAILURE"), (14.0, "FAILURE")])
def test_e_converges_within_a_quarter_of_e_star(scenario, tmp_path, e_mm, status):
    # PEF-972: d_O = 38 mm, e* = 19 mm; 25 % of e* is 4.75 mm
    Blackboard.set("/history", [ShapeDifference(0.0, 0.4, 0.4, 0, 150), ShapeDifference(e_mm / 1e3, 0.0, e_mm / 1e3, 150, 150)])
    assert tick_once("e_converged: {tolerance: 0.25}", tmp_path, ScriptedBackend(scenario))[0] == status


@pytest.mark.parametrize(("skeleton", "status"), [(line(0.3, 0.305), "SUCCESS"), (line(0.3, 0.4), "FAILURE"), (np.empty((0, 3)), "SUCCESS")])
def test_nothing_outside_allows_a_few_millimetres(scenario, tmp_path, skeleton, status):
    Blackboard.set("/perception", Perception(True, "", skeleton=skeleton))
    assert tick_once("nothing_outside_box: {max_outside_m: 0.01}", tmp_path, ScriptedBackend(scenario))[0] == status


def test_a_failed_perception_is_retried_then_fails_with_its_reason(scenario, tmp_path):
    from leobt.perception.frame import DepthFrame

    camera = scenario.camera
    empty = DepthFrame(np.zeros((camera.height, camera.width)), camera.K, camera.T_box_camera)
    backend = ScriptedBackend(scenario, frames=[empty])
    Blackboard.set("/template", spiral_template(scenario.box, scenario.leo))
    tree = tree_from_yaml("root:\n  retry: {attempts: 2, child: observe}\n", tmp_path, backend)
    history = run_ticks(tree, backend, 2)
    assert [h["retry"] for h in history] == ["RUNNING", "FAILURE"]
    assert backend.captures == 2
    assert tree.root.children[0].feedback_message.startswith("perception: no valid depth")


def rod_frames(scenario, shifts_y_m: list[float]) -> list:
    """Top views of a straight rod beside the box, moved by each shift across its axis (own noise each)."""
    from leobt.perception.synthetic import Rod, render

    camera, shape = scenario.camera, (scenario.camera.height, scenario.camera.width)
    rod = np.column_stack([np.linspace(-0.15, -0.55, 60), np.full(60, -0.2), np.full(60, scenario.leo.width_m / 2)])
    return [render(camera.K, camera.T_box_camera, shape, [Rod(rod + [0.0, dy, 0.0], scenario.leo.section)],
                   box=scenario.box, seed=k) for k, dy in enumerate(shifts_y_m)]


@pytest.mark.parametrize(("shift_m", "status"), [(0.0, "SUCCESS"), (0.02, "FAILURE")])
def test_object_at_rest_compares_two_frames_an_interval_apart(scenario, tmp_path, shift_m, status):
    backend = ScriptedBackend(scenario, frames=rod_frames(scenario, [0.0, shift_m]))
    tree = tree_from_yaml("root:\n  object_at_rest: {interval_s: 0.5, tolerance_m: 0.005}\n", tmp_path, backend)
    history = run_ticks(tree, backend, 6)  # 0.1 s a tick: the second frame at t = 0.5 s
    assert [h["object_at_rest"] for h in history[:5]] == ["RUNNING"] * 5
    assert history[5]["object_at_rest"] == status
    assert backend.captures == 2
    if status == "FAILURE":  # the mean shift is the rod's move across its axis
        moved_mm = float(tree.root.feedback_message.split("moved ")[1].split(" mm")[0])
        assert moved_mm == pytest.approx(shift_m * 1e3, abs=3.0)


def sliver_frames(scenario, outward_m: float) -> list:
    """Two top views (noise seeds 2 and 8) of a PUF-700 end climbing along the +x wall onto its
    rim, a sliver beyond the wall; in the second it has moved ``outward_m`` outward (+x)."""
    from leobt.perception.synthetic import Rod, climb_along_wall, render, top_view_camera

    (K, T), box, leo = top_view_camera(), scenario.box, parse_object("PUF-700")  # 1.1 m up, 640 x 480
    line = climb_along_wall(box, leo.width_m)
    return [render(K, T, (480, 640), [Rod(line + [dx, 0.0, 0.0], leo.section)], box=box, seed=seed)
            for seed, dx in ((2, 0.0), (8, outward_m))]


@pytest.mark.parametrize(("outward_m", "status"), [(0.0, "SUCCESS"), (0.005, "FAILURE")])
@pytest.mark.parametrize("method", ["auto", "graph"])
def test_a_short_part_outside_is_at_rest_when_its_points_stay_though_its_skeleton_swings(scenario, tmp_path, outward_m, status, method):
    """Still, the sliver is at rest: as a stub sliced along the rod (the default) its skeleton
    stays within the 3 mm tolerance; through the geodesic graph it swings by more between the
    two frames' noise, while its points' centroid stays within half of it. Moved 5 mm outward,
    both move by more: moving."""
    backend = ScriptedBackend(scenario, frames=sliver_frames(scenario, outward_m))
    tree = tree_from_yaml("root:\n  object_at_rest: {interval_s: 0.5, tolerance_m: 0.003}\n", tmp_path, backend,
                          perception_config=PerceptionConfig(method=method))
    history = run_ticks(tree, backend, 6)
    assert history[5]["object_at_rest"] == status
    message = tree.root.feedback_message
    assert ("the short part outside moved" in message) == (status == "SUCCESS" and method == "graph"), message


def test_the_skeleton_shift_is_the_move_of_the_whole_line_not_of_its_ends():
    from leobt.behaviors.observe import skeleton_shift

    line = np.column_stack([np.linspace(0.0, 0.04, 5), np.zeros(5), np.full(5, 0.019)])  # a 40 mm stub
    assert skeleton_shift(line, line + [0.0, 0.004, 0.0]) == pytest.approx(0.004, abs=1e-4)
    longer = np.vstack([line, [[0.06, 0.0, 0.019]]])  # the second frame sees 20 mm more of its end
    assert skeleton_shift(line, longer) < 0.001  # the mean distance would read 3.3 mm
    assert skeleton_shift(line[:0], line[:0]) == 0.0 and skeleton_shift(line, line[:1]) == float("inf")


def test_planning_again_in_the_same_cycle_advances_from_the_same_earlier_cycle(scenario, tmp_path):
    """A grasp retried after a new look plans again: p^L must not advance past this cycle's
    own first plan (PEF-972's first cycle would go from p*_29 to p*_64)."""
    observe_the_start(scenario, Arm.LEFT)
    backend = ScriptedBackend(scenario)
    tree = tree_from_yaml("root:\n  plan_references: {placing_offset_m: 0.05}\n", tmp_path, backend)
    placed = []
    for cycle in (1, 1, 2):
        Blackboard.set("/cycle", cycle)
        run_ticks(tree, backend, 1)
        assert tree.root.status.name == "SUCCESS"
        placed.append(Blackboard.get("/refs").k)
    assert placed[0] == placed[1]
    assert placed[2] > placed[1] + 20  # the next cycle advances from this one's p^L
