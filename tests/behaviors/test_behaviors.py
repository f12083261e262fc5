"""The paper's four high-level behaviors and the whole pack loop, ticked against the
ScriptedBackend: the movements come in the paper's order (section "High-Level Behaviors")."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from py_trees.blackboard import Blackboard
from scripted_backend import Outcome, ScriptedBackend
from ticking import run_until_done, tree_from_yaml

from leobt.arms import Arm
from leobt.geometry.pose import Pose4
from leobt.geometry.reference_points import reference_points
from leobt.geometry.template import spiral_template
from leobt.perception.hybrid_model import HybridModel
from leobt.perception.pipeline import Perception
from leobt.perception.synthetic import Rod, drape_over_rim, render

TREES = Path(__file__).resolve().parents[2] / "trees"
L, R = Arm.LEFT, Arm.RIGHT


def gripper(arm: Arm, action: str) -> tuple:
    return ("start_gripper", arm, action)


def motion(arm: Arm) -> tuple:
    return ("start_motion", arm, "")


GRASP = [gripper(L, "open"), motion(L), gripper(L, "open"), motion(L), gripper(L, "close"), motion(L)]
PLACE = [gripper(L, "close"), motion(L), gripper(L, "close"), motion(L)]
RELEASE = [gripper(R, "close"), motion(R), gripper(R, "close"), motion(R), gripper(R, "close"), motion(R),
           gripper(L, "open"), motion(L)]
CHANGE = [gripper(L, "close"), motion(L), gripper(R, "close"), motion(R), gripper(R, "open"), motion(R)]


@pytest.fixture
def planned(scenario):
    """Observed: a straight rod beside the box; planned for Left as the active arm."""
    template = spiral_template(scenario.box, scenario.leo)
    skeleton = scenario.start_centreline(60)
    refs = reference_points(template, 0, skeleton, L)
    perception = Perception(True, "", skeleton=skeleton, outside_points=skeleton)
    for key, value in {
        "/template": template, "/perception": perception, "/model": HybridModel.build(perception, template),
        "/refs": refs, "/active": L, "/assistant": R,
    }.items():
        Blackboard.set(key, value)
    return refs


def cycle_tree(*files: str) -> str:
    children = "".join(f"      - subtree: {{file: {TREES / name}}}\n" for name in files)
    return f"root:\n  sequence:\n    name: cycle\n    children:\n{children}"


def test_grasp_place_release_are_the_papers_movements_in_order(scenario, tmp_path, planned):
    backend = ScriptedBackend(scenario)
    tree = tree_from_yaml(cycle_tree("grasp.yaml", "place.yaml", "release.yaml"), tmp_path, backend)
    history = run_until_done(tree, backend)
    assert history[-1]["cycle"] == "SUCCESS"
    assert backend.calls == GRASP + PLACE + RELEASE
    # Left placed the object at p^L and left to z(t0); Right presses at p^F, 6 mm below the
    # centre line z* (release.yaml's Fix)
    left, right = backend.pose(L), backend.pose(R)
    assert (left.x, left.y, left.z) == pytest.approx((planned.placing.x, planned.placing.y, backend.home_pose(L).z))
    assert right.as_array()[:3] == pytest.approx(planned.fixing.position - [0.0, 0.0, 0.006])
    assert backend.gripper_closed(R) and not backend.gripper_closed(L)


@pytest.mark.parametrize("is_end, carry_m", [(False, 0.13), (True, 0.08)])
def test_place_carries_a_tail_higher_than_the_end(scenario, tmp_path, planned, is_end, carry_m):
    """place.yaml's Hover to p^L: 0.13 m above the template while a tail hangs beyond the
    jaws (it droops below them), the trees' 0.08 m when the cycle places the object's end."""
    Blackboard.set("/refs", dataclasses.replace(planned, is_end=is_end))
    backend = ScriptedBackend(scenario)
    ends = []
    start_motion = backend.start_motion

    def recording(arm, trajectory):
        ends.append(trajectory.sample(trajectory.duration).position)
        start_motion(arm, trajectory)

    backend.start_motion = recording
    history = run_until_done(tree_from_yaml(cycle_tree("place.yaml"), tmp_path, backend), backend)
    assert history[-1]["cycle"] == "SUCCESS"
    assert backend.calls == PLACE
    hover, approach = ends
    assert hover[:2] == pytest.approx(approach[:2]) and approach[2] == pytest.approx(planned.placing.z)
    assert hover[2] - approach[2] == pytest.approx(carry_m)


@pytest.mark.parametrize("is_end", [False, True])
def test_a_carry_that_fails_fails_the_place_without_trying_the_other_height(scenario, tmp_path, planned, is_end):
    """place.yaml's carry is an if-then-else, not a fallback: the Hover's failure (a protective
    stop) ends the place; the other branch's Hover never starts."""
    Blackboard.set("/refs", dataclasses.replace(planned, is_end=is_end))
    backend = ScriptedBackend(scenario)
    backend.then(L, Outcome())  # the Close
    backend.then(L, Outcome(steps=3, fail="protective stop"))  # the Hover
    history = run_until_done(tree_from_yaml(cycle_tree("place.yaml"), tmp_path, backend), backend)
    assert history[-1]["cycle"] == "FAILURE"
    assert backend.calls == [gripper(L, "close"), motion(L)]


@pytest.mark.parametrize("offset_m, makes_room", [(0.0, True), (0.05, True), (0.12, False)])
def test_an_assistant_pressing_at_p_l_moves_to_p_f_before_the_carry(scenario, tmp_path, planned, offset_m, makes_room):
    """place.yaml: an assistant still pressing where p^L is (it fixed the last p^L before a
    change of roles) first moves its press to p^F (Leave, Hover over, Approach, Fix), so the
    Approach does not come down onto it; pressing far from p^L it stays where it is."""
    backend = ScriptedBackend(scenario)
    p_l = planned.placing
    pressing = Pose4(p_l.x + offset_m, p_l.y, p_l.z - 0.006, 0.0)
    backend.poses[R] = pressing
    history = run_until_done(tree_from_yaml(cycle_tree("place.yaml"), tmp_path, backend), backend)
    assert history[-1]["cycle"] == "SUCCESS"
    assert backend.calls == [gripper(R, "close"), motion(R)] * (4 if makes_room else 0) + PLACE
    at_p_f = planned.fixing.position - [0.0, 0.0, 0.006]
    assert backend.pose(R).as_array()[:3] == pytest.approx(at_p_f if makes_room else pressing.position)


def test_grasp_ends_holding_the_object_at_the_initial_height(scenario, tmp_path, planned):
    backend = ScriptedBackend(scenario)
    history = run_until_done(tree_from_yaml(cycle_tree("grasp.yaml"), tmp_path, backend), backend)
    # hover, approach, leave: each RUNNING for a while, then SUCCESS, one after the other
    order = [next(k for k, h in enumerate(history) if h[f"cycle/grasp/{name}"] == "SUCCESS") for name in ("hover-grasp", "approach-grasp", "leave")]
    assert order == sorted(order) and len(set(order)) == 3
    pose = backend.pose(L)
    assert (pose.x, pose.y) == pytest.approx((planned.grasping.x, planned.grasping.y), abs=1e-6)
    assert pose.z == pytest.approx(backend.home_pose(L).z)
    assert backend.gripper_closed(L)


def test_change_fixes_with_the_active_arm_resets_the_assistant_swaps_roles_and_looks_again(scenario, tmp_path, planned):
    beside = render(scenario.camera.K, scenario.camera.T_box_camera, (scenario.camera.height, scenario.camera.width),
                    [Rod(scenario.start_centreline(100), scenario.leo.section)], box=scenario.box, seed=1)
    backend = ScriptedBackend(scenario, frames=[beside])
    Blackboard.set("/history", ["the cycle's look"])
    run_until_done(tree_from_yaml(cycle_tree("change.yaml"), tmp_path, backend), backend)
    assert [call for call in backend.calls if call[0] != "capture"] == CHANGE
    assert (Blackboard.get("/active"), Blackboard.get("/assistant")) == (R, L)
    assert backend.pose(R).as_array() == pytest.approx(backend.home_pose(R).as_array())
    assert backend.pose(L).z == pytest.approx(planned.placing.z + 0.012)  # Fix: z* + Δf
    # once the roles are swapped, the object is seen again at rest (two frames, then the
    # observation), and that look replaces the cycle's last one in the history
    assert backend.calls[-3:] == [("capture", None, "")] * 3
    history = Blackboard.get("/history")
    assert len(history) == 1 and history[0].s == 0


def frames(scenario) -> list:
    """Top views of: the rod straight beside the box; half packed along the Spiral, the rest
    leaving over the +x wall towards the Right arm (seen after cycle 1, and again after the
    change); fully packed along the Spiral (e = e*). Each look sees its view three times
    (object_at_rest's two frames, then observe's), each with its own noise."""
    template = spiral_template(scenario.box, scenario.leo)
    camera, section, d = scenario.camera, scenario.leo.section, scenario.leo.width_m
    half = template.points[template.arclength <= 0.5]
    tail = np.column_stack([np.linspace(half[-1, 0], 0.5, 40), np.full(40, half[-1, 1])])
    leaving = drape_over_rim(np.vstack([half[:, :2], tail[1:]]), scenario.box, d)
    rods = [scenario.start_centreline(100)] + [leaving] * 6 + [template.points] * 3
    shape = (camera.height, camera.width)
    return [render(camera.K, camera.T_box_camera, shape, [Rod(r, section)], box=scenario.box, seed=k) for k, r in enumerate(rods)]


def test_pack_loops_the_four_behaviors_until_nothing_is_outside_and_e_converges(scenario, tmp_path):
    backend = ScriptedBackend(scenario, frames=frames(scenario))
    tree = tree_from_yaml(f"root:\n  subtree: {{file: {TREES / 'pack.yaml'}}}\n", tmp_path, backend)
    history = run_until_done(tree, backend)
    assert history[-1]["pack"] == "SUCCESS", tree.root.tip().feedback_message
    calls = [call for call in backend.calls if call[0] != "capture"]
    # cycle 1 by Left; then Right is nearer to what is left: change; cycle 2 by Right
    swapped = [(name, {L: R, R: L}.get(arm, arm), detail) for name, arm, detail in GRASP + PLACE + RELEASE]
    # the packed object lies flat (no last press); then both arms leave the view (Right, active,
    # resets; Left, pressing, leaves, opens, resets)
    clear_view = [motion(R), motion(L), gripper(L, "open"), motion(L)]
    assert calls == GRASP + PLACE + RELEASE + CHANGE + swapped + clear_view
    # before each cycle, after each cycle and again after the change (each look: two at-rest
    # frames and the observation), and with the view clear
    assert backend.captures == 1 + 3 + 3 + 3 + 1
    assert Blackboard.get("/cycle") == 2
    history_e = Blackboard.get("/history")
    assert [round(d.s / d.m, 1) for d in history_e][0] == 0.0 and history_e[-1].s == history_e[-1].m
    assert abs(history_e[-1].e - scenario.leo.width_m / 2) <= 0.25 * scenario.leo.width_m / 2


@pytest.mark.parametrize("presses", [1, 2])
def test_pack_presses_again_while_the_free_object_stands_up(scenario, tmp_path, presses):
    """The looks of the cycles see the packed object flat (the assistant still presses); once
    both arms have left, the final look sees part of it 40 mm up (a tail that bowed up against
    a wall): the active arm presses there and goes home, and presses again while the look
    after its press still finds it raised; the look after the last press, flat again, gives
    the final e."""
    template = spiral_template(scenario.box, scenario.leo)
    packed, bowed = template.points, template.points.copy()
    bowed[-30:-10, 2] += 0.04 * np.sin(np.linspace(0.0, np.pi, 20))  # a bow, no steeper than 45°
    shape = (scenario.camera.height, scenario.camera.width)
    # frames() up to the cycles' last look; then the final look's view, and three for each look after a press
    rods = [bowed] + [bowed] * 3 * (presses - 1) + [packed] * 3
    views = frames(scenario) + [render(scenario.camera.K, scenario.camera.T_box_camera, shape,
                                       [Rod(rod, scenario.leo.section)], box=scenario.box, seed=20 + k)
                                for k, rod in enumerate(rods)]
    backend = ScriptedBackend(scenario, frames=views)
    tree = tree_from_yaml(f"root:\n  subtree: {{file: {TREES / 'pack.yaml'}}}\n", tmp_path, backend)
    history = run_until_done(tree, backend)
    assert history[-1]["pack"] == "SUCCESS", tree.root.tip().feedback_message
    pressing = [tick.get("pack/rounds/round/finish-if-inside/finish/flat-when-free/flat-free-loop/press-when-free")
                for tick in history]
    assert sum(now == "SUCCESS" != before for before, now in zip(pressing, pressing[1:])) == presses
    calls = [call for call in backend.calls if call[0] != "capture"]
    clear_view = [motion(R), motion(L), gripper(L, "open"), motion(L)]
    end = len(GRASP + PLACE + RELEASE + CHANGE) * 2 - len(CHANGE) + len(clear_view)
    # press.yaml by Right (hover, approach, fix; Left leaves and resets again from home; Right
    # holds, leaves), then Right back home; as often as the object stands up
    press = [gripper(R, "close"), motion(R), gripper(R, "close"), motion(R), gripper(R, "close"), motion(R),
             motion(L), gripper(L, "open"), motion(L), motion(R), motion(R)]
    assert calls[end:] == press * presses
    assert backend.captures == 1 + 3 + 3 + 3 + 1 + 3 * presses
    final = Blackboard.get("/history")[-1]
    assert abs(final.e - scenario.leo.width_m / 2) <= 0.25 * scenario.leo.width_m / 2


def test_pack_runs_another_round_of_cycles_when_a_press_pushes_part_of_the_object_out(scenario, tmp_path):
    """The look after cycle 2 sees nothing outside but part of the object 40 mm up: the active
    arm (Right) presses it; the look after the press sees the tail pushed out over the −x wall
    (PUF-972 in 270x207x80 on MuJoCo). The presses stop, Left, nearer to it and free, takes the
    active role without a handover, and cycle 3 lays the tail; then the object lies flat."""
    template = spiral_template(scenario.box, scenario.leo)
    camera, d = scenario.camera, scenario.leo.width_m
    bowed = template.points.copy()
    bowed[85:105, 2] += 0.04 * np.sin(np.linspace(0.0, np.pi, 20))  # round the +x end, away from the press
    packed = template.points[template.arclength <= 0.75]
    tail = np.column_stack([np.linspace(packed[-1, 0], -0.45, 40), np.full(40, packed[-1, 1])])
    pushed_out = drape_over_rim(np.vstack([packed[:, :2], tail[1:]]), scenario.box, d)
    shape = (camera.height, camera.width)
    rods = [bowed] * 3 + [pushed_out] * 3 + [template.points] * 4
    views = frames(scenario)[:-3] + [render(camera.K, camera.T_box_camera, shape, [Rod(rod, scenario.leo.section)],
                                            box=scenario.box, seed=30 + k) for k, rod in enumerate(rods)]
    backend = ScriptedBackend(scenario, frames=views)
    tree = tree_from_yaml(f"root:\n  subtree: {{file: {TREES / 'pack.yaml'}}}\n", tmp_path, backend)
    history = run_until_done(tree, backend)
    assert history[-1]["pack"] == "SUCCESS", tree.root.tip().feedback_message
    assert history[-1]["pack/rounds"] == "SUCCESS" and Blackboard.get("/cycle") == 3
    calls = [call for call in backend.calls if call[0] != "capture"]
    swapped = [(name, {L: R, R: L}.get(arm, arm), detail) for name, arm, detail in GRASP + PLACE + RELEASE]
    # press.yaml by Right (hover, approach, fix; Left leaves and resets; Right holds, leaves)
    press = [gripper(R, "close"), motion(R), gripper(R, "close"), motion(R), gripper(R, "close"), motion(R),
             motion(L), gripper(L, "open"), motion(L), motion(R)]
    clear_view = [motion(L), motion(R), gripper(R, "open"), motion(R)]  # Left active now
    assert calls == GRASP + PLACE + RELEASE + CHANGE + swapped + press + GRASP + PLACE + RELEASE + clear_view
    assert backend.captures == 1 + 3 + 3 + 3 + 3 + 3 + 1
    assert Blackboard.get("/active") == L


def test_pack_runs_another_round_when_the_final_look_sees_part_of_the_object_out(scenario, tmp_path):
    """The look after cycle 2 sees the object packed and flat, the assistant still pressing;
    once both arms have left, the final look sees its tail sprung out over the −x wall
    (PEF-700 in 300x220x80 on MuJoCo: its end over the +x, +y corner's rim). No press when
    free: Left, nearer to the tail, takes the active role, cycle 3 lays it, and the view is
    cleared and the last look taken again."""
    template = spiral_template(scenario.box, scenario.leo)
    camera, d = scenario.camera, scenario.leo.width_m
    packed = template.points[template.arclength <= 0.75]
    tail = np.column_stack([np.linspace(packed[-1, 0], -0.45, 40), np.full(40, packed[-1, 1])])
    sprung_out = drape_over_rim(np.vstack([packed[:, :2], tail[1:]]), scenario.box, d)
    shape = (camera.height, camera.width)
    rods = [sprung_out] + [template.points] * 4
    views = frames(scenario) + [render(camera.K, camera.T_box_camera, shape, [Rod(rod, scenario.leo.section)],
                                       box=scenario.box, seed=40 + k) for k, rod in enumerate(rods)]
    backend = ScriptedBackend(scenario, frames=views)
    tree = tree_from_yaml(f"root:\n  subtree: {{file: {TREES / 'pack.yaml'}}}\n", tmp_path, backend)
    history = run_until_done(tree, backend)
    assert history[-1]["pack"] == "SUCCESS", tree.root.tip().feedback_message
    assert Blackboard.get("/cycle") == 3 and Blackboard.get("/active") == L
    calls = [call for call in backend.calls if call[0] != "capture"]
    swapped = [(name, {L: R, R: L}.get(arm, arm), detail) for name, arm, detail in GRASP + PLACE + RELEASE]
    clear_view_right = [motion(R), motion(L), gripper(L, "open"), motion(L)]  # Right active in cycle 2
    clear_view_left = [motion(L), motion(R), gripper(R, "open"), motion(R)]  # Left active in cycle 3
    assert calls == (GRASP + PLACE + RELEASE + CHANGE + swapped + clear_view_right
                     + GRASP + PLACE + RELEASE + clear_view_left)
    # the cycles' looks, the final look (tail out), cycle 3's look, the final look again
    assert backend.captures == 1 + 3 + 3 + 3 + 1 + 3 + 1
    final = Blackboard.get("/history")[-1]
    assert abs(final.e - d / 2) <= 0.25 * d / 2


class MissesFirstGrasp(ScriptedBackend):
    """The first Close of the left gripper catches nothing (the object moved since the look)."""

    def start_gripper(self, arm: Arm, close: bool) -> None:
        closes = sum(1 for name, a, detail in self.calls if name == "start_gripper" and a is L and detail == "close")
        self.object_between_jaws[L] = not (arm is L and close and closes == 0)
        super().start_gripper(arm, close)


def test_pack_resets_looks_again_and_grasps_again_after_a_missed_grasp(scenario, tmp_path):
    views = frames(scenario)
    views = views[:1] + views[:1] * 3 + views[1:]  # the look after the miss sees the rod where it was
    backend = MissesFirstGrasp(scenario, frames=views)
    tree = tree_from_yaml(f"root:\n  subtree: {{file: {TREES / 'pack.yaml'}}}\n", tmp_path, backend)
    history = run_until_done(tree, backend)
    assert history[-1]["pack"] == "SUCCESS", tree.root.tip().feedback_message
    calls = [call for call in backend.calls if call[0] != "capture"]
    missed = GRASP[:-1]  # the Close catches nothing: no Leave
    reset = [gripper(L, "open"), motion(L)]
    assert calls[:len(missed + reset + GRASP + PLACE)] == missed + reset + GRASP + PLACE
    assert backend.captures == 1 + 3 + 3 + 3 + 3 + 1  # the look again: two at-rest frames and the observation
    assert Blackboard.get("/cycle") == 2  # a try again is not a cycle
    tries = [tick.get("pack/rounds/round/cycles/cycle/grasp-tries/plan-and-grasp") for tick in history]
    assert sum(now == "FAILURE" != before for before, now in zip(tries, tries[1:])) == 1  # one missed try, no more
