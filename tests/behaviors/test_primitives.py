"""The primitives and the movement m(R, G, A), ticked against the ScriptedBackend.

Each motion is RUNNING exactly as many ticks as its trajectory needs control periods, then
SUCCESS (the paper's transition function T); a preempted motion halts its arm.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from py_trees.blackboard import Blackboard
from py_trees.common import Status
from scripted_backend import Outcome, ScriptedBackend
from ticking import run_ticks, run_until_done, tree_from_yaml

from leobt.arms import Arm
from leobt.catalog import parse_box, parse_object
from leobt.geometry.pose import Pose4
from leobt.geometry.reference_points import reference_points
from leobt.geometry.template import spiral_template
from leobt.perception.hybrid_model import HybridModel
from leobt.perception.pipeline import Perception

R, S, F, I = "RUNNING", "SUCCESS", "FAILURE", "INVALID"


def motion_steps(backend: ScriptedBackend, arm: Arm) -> int:
    """Control periods the arm's last trajectory lasts."""
    return math.ceil(backend.commands[arm].trajectory.duration / backend.control_period_s - 1e-9)


def test_movement_runs_gripper_then_motion_tick_by_tick(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    home = backend.home_pose(Arm.LEFT)
    backend.poses[Arm.LEFT] = home.with_z(0.05)
    tree = tree_from_yaml("root:\n  movement: {arm: left, gripper: close, primitive: leave}\n", tmp_path, backend)
    history = run_until_done(tree, backend)
    steps = motion_steps(backend, Arm.LEFT)
    # gripper: 2 steps; then the motion: `steps` ticks RUNNING and SUCCESS on the next one.
    assert [h["leave/close"] for h in history] == [R, R] + [S] * (steps + 1)
    assert [h["leave/leave"] for h in history] == [I, I] + [R] * steps + [S]
    assert [h["leave"] for h in history] == [R] * (steps + 2) + [S]
    assert backend.pose(Arm.LEFT).z == pytest.approx(home.z)
    assert backend.gripper_closed(Arm.LEFT)
    # a jerk-limited vertical move cannot be faster than at full speed all the way
    climb = home.z - 0.05
    assert backend.commands[Arm.LEFT].trajectory.duration > climb / backend.motion_limits.velocity[2]
    assert [call[0] for call in backend.calls] == ["start_gripper", "start_motion"]


def test_scripted_fault_is_a_failure_with_its_reason(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    backend.poses[Arm.RIGHT] = backend.home_pose(Arm.RIGHT).with_z(0.05)
    backend.then(Arm.RIGHT, Outcome(steps=3, fail="protective stop"))
    tree = tree_from_yaml("root:\n  movement: {arm: right, gripper: keep, primitive: leave}\n", tmp_path, backend)
    history = run_until_done(tree, backend)
    assert [h["leave/leave"] for h in history] == [R, R, R, F]
    motion = tree.root.children[0]
    assert motion.feedback_message == "right: protective stop"


def test_timeout_on_the_backend_clock_halts_the_running_motion(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    start = backend.home_pose(Arm.LEFT).with_z(0.02)
    backend.poses[Arm.LEFT] = start
    text = "root:\n  timeout:\n    seconds: 0.35\n    child: {leave: {arm: left}}\n"
    tree = tree_from_yaml(text, tmp_path, backend)
    history = run_ticks(tree, backend, 5)
    # ticks at t = 0, 0.1, 0.2, 0.3 run; at t = 0.4 ≥ 0.35 the timeout fails and halts
    assert [h["timeout"] for h in history] == [R, R, R, R, F]
    assert [h["timeout/leave"] for h in history] == [R, R, R, R, I]
    assert backend.calls[-1] == ("halt", Arm.LEFT, "")
    assert start.z < backend.pose(Arm.LEFT).z < backend.home_pose(Arm.LEFT).z


def test_a_higher_priority_condition_preempts_and_halts_the_motion(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    backend.poses[Arm.LEFT] = backend.home_pose(Arm.LEFT).with_z(0.02)
    Blackboard.set("/perception", Perception(True, "", skeleton=np.array([[0.3, -0.2, 0.019], [0.6, -0.2, 0.019]])))
    text = """
root:
  selector:
    name: guard
    memory: false
    children:
      - nothing_outside_box
      - leave: {arm: left}
"""
    tree = tree_from_yaml(text, tmp_path, backend)
    history = run_ticks(tree, backend, 2)
    assert [h["guard/leave"] for h in history] == [R, R]
    Blackboard.set("/perception", Perception(True, ""))  # now nothing is outside the box
    history = run_ticks(tree, backend, 1)
    assert history[0]["guard"] == S
    assert history[0]["guard/leave"] == I
    assert [call[0] for call in backend.calls] == ["start_motion", "halt"]


def test_stopping_the_tree_halts_the_running_arm(scenario, tmp_path):
    """What a runner does on Ctrl-C: stop the root with INVALID; no arm may keep moving."""
    backend = ScriptedBackend(scenario)
    backend.poses[Arm.RIGHT] = backend.home_pose(Arm.RIGHT).with_z(0.02)
    tree = tree_from_yaml("root:\n  movement: {arm: right, gripper: keep, primitive: leave}\n", tmp_path, backend)
    run_ticks(tree, backend, 2)
    tree.root.stop(Status.INVALID)
    assert backend.calls == [("start_motion", Arm.RIGHT, ""), ("halt", Arm.RIGHT, "")]
    assert tree.root.status.name == I


@pytest.mark.parametrize("above_rim_m", [-0.05, 0.09])
def test_leave_below_rim_lifts_only_a_grasp_below_the_rim(scenario, tmp_path, above_rim_m):
    """rise: below_rim: a grasp low beside the box goes up to z(t0); one on a tail already in
    the air above the rim stays where it is (lifting it would lever a stiff rod's packed part)."""
    backend = ScriptedBackend(scenario)
    home = backend.home_pose(Arm.LEFT)
    start = Pose4(-0.3, 0.02, scenario.box.height_m + above_rim_m, 0.2)
    backend.poses[Arm.LEFT] = start
    tree = tree_from_yaml("root:\n  leave: {arm: left, rise: below_rim}\n", tmp_path, backend)
    assert run_until_done(tree, backend)[-1]["leave"] == S
    end = backend.pose(Arm.LEFT)
    assert (end.x, end.y, end.theta) == pytest.approx((start.x, start.y, start.theta))
    assert end.z == pytest.approx(home.z if above_rim_m < 0 else start.z)


@pytest.fixture
def planned(scenario):
    """The blackboard after observing a straight rod beside the box and planning for Left."""
    template = spiral_template(scenario.box, scenario.leo)
    skeleton = scenario.start_centreline(60)
    refs = reference_points(template, 0, skeleton, Arm.LEFT)
    perception = Perception(True, "", skeleton=skeleton, outside_points=skeleton)
    Blackboard.set("/template", template)
    Blackboard.set("/perception", perception)
    Blackboard.set("/model", HybridModel.build(perception, template))
    Blackboard.set("/refs", refs)
    Blackboard.set("/active", Arm.LEFT)
    Blackboard.set("/assistant", Arm.RIGHT)
    return refs


@pytest.mark.parametrize(
    ("node", "height"),
    [("approach: {arm: active, target: place}", 0.0), ("fix: {arm: active, target: place, delta_f_m: 0.012}", 0.012)],
)
def test_approach_and_fix_go_down_to_the_reference_height_in_place(scenario, tmp_path, planned, node, height):
    backend = ScriptedBackend(scenario)
    start = Pose4(0.02, 0.01, 0.2, 0.3)
    backend.poses[Arm.LEFT] = start
    run_until_done(tree_from_yaml(f"root:\n  {node}\n", tmp_path, backend), backend)
    end = backend.pose(Arm.LEFT)
    assert (end.x, end.y, end.theta) == pytest.approx((start.x, start.y, start.theta))
    assert end.z == pytest.approx(planned.placing.z + height)  # z* (+ Δf)


def test_reset_goes_up_across_and_down_to_the_initial_pose(scenario, tmp_path, planned):
    backend = ScriptedBackend(scenario)
    backend.poses[Arm.RIGHT] = Pose4(-0.05, 0.03, 0.03, 0.0)  # low, inside the box
    run_until_done(tree_from_yaml("root:\n  reset: {arm: right}\n", tmp_path, backend), backend)
    home = backend.home_pose(Arm.RIGHT)
    assert backend.pose(Arm.RIGHT).as_array() == pytest.approx(home.as_array())
    path = backend.commands[Arm.RIGHT].trajectory.samples(100.0).position
    over_wall = np.abs(path[:, 0]) >= scenario.box.length_m / 2 - 1e-3
    assert path[over_wall, 2].min() > scenario.box.height_m  # never drags across the rim


def test_reset_with_empty_jaws_unwinds_the_wrist_to_its_home_turn(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    home = backend.home_pose(Arm.RIGHT)
    backend.poses[Arm.RIGHT] = Pose4(0.05, 0.03, 0.2, home.theta - math.radians(430.0))  # carries wound it
    run_until_done(tree_from_yaml("root:\n  reset: {arm: right}\n", tmp_path, backend), backend)
    assert backend.pose(Arm.RIGHT).theta == pytest.approx(home.theta)  # not −360°, the short way's home
    turns = backend.commands[Arm.RIGHT].trajectory.samples(100.0).position[:, 3]
    # one way round, 430° (the blends between waypoints overshoot by a few degrees)
    assert turns.min() > turns[0] - math.radians(5.0) and turns.max() < home.theta + math.radians(5.0)


def test_hover_with_empty_jaws_turns_them_the_half_turn_nearer_home(scenario, tmp_path, planned):
    backend = ScriptedBackend(scenario)
    home = backend.home_pose(Arm.LEFT)
    backend.poses[Arm.LEFT] = Pose4(home.x, home.y, 0.2, planned.grasping.theta - math.radians(300.0))
    text = "root:\n  hover: {arm: active, target: grasp, delta_h_m: 0.08}\n"
    run_until_done(tree_from_yaml(text, tmp_path, backend), backend)
    theta = backend.pose(Arm.LEFT).theta
    assert math.remainder(theta - planned.grasping.theta, math.pi) == pytest.approx(0.0, abs=1e-9)
    # of the two ways within a half turn (−60° and +120°), the one back towards home
    assert theta - (planned.grasping.theta - math.radians(300.0)) == pytest.approx(math.radians(120.0))


def test_hover_ends_delta_h_above_the_grasping_point(scenario, tmp_path, planned):
    backend = ScriptedBackend(scenario)
    text = "root:\n  hover: {arm: active, target: grasp, delta_h_m: 0.08}\n"
    run_until_done(tree_from_yaml(text, tmp_path, backend), backend)
    end = backend.pose(Arm.LEFT)
    p_g = planned.grasping
    assert (end.x, end.y) == pytest.approx((p_g.x, p_g.y), abs=1e-6)
    assert end.z == pytest.approx(p_g.z + 0.08, abs=1e-6)


def test_a_missing_input_fails_without_moving(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    tree = tree_from_yaml("root:\n  approach: {arm: left, target: grasp}\n", tmp_path, backend)
    history = run_ticks(tree, backend, 1)
    assert history[0]["approach-grasp"] == F
    assert tree.root.feedback_message == "blackboard key /refs is not set"
    assert backend.calls == []


def test_an_impossible_plan_is_a_failure_naming_the_motion_error(scenario, tmp_path, planned):
    backend = ScriptedBackend(scenario)
    Blackboard.set("/refs", type(planned)(**{**planned.__dict__, "placing": Pose4(0.0, 0.0, float("nan"), 0.0)}))
    tree = tree_from_yaml("root:\n  approach: {arm: active, target: place}\n", tmp_path, backend)
    run_ticks(tree, backend, 1)
    assert tree.root.status.name == F
    assert "finite" in tree.root.feedback_message
    assert backend.calls == []


def test_close_with_hold_is_a_grasp_that_fails_on_nothing(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    backend.object_between_jaws[Arm.LEFT] = False
    tree = tree_from_yaml("root:\n  movement: {arm: left, gripper: close, hold: true, primitive: leave}\n", tmp_path, backend)
    history = run_until_done(tree, backend)
    assert [h["leave/close"] for h in history] == [R, R, F]
    assert "closed on nothing" in tree.root.children[0].feedback_message
    assert not any(call[0] == "start_motion" for call in backend.calls)  # Leave never started


def test_close_without_hold_just_closes_on_nothing(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    backend.object_between_jaws[Arm.RIGHT] = False
    tree = tree_from_yaml("root:\n  close: {arm: right}\n", tmp_path, backend)
    history = run_until_done(tree, backend)
    assert [h["close"] for h in history] == [R, R, S]
    assert backend.gripper_closed(Arm.RIGHT) and not backend.holding(Arm.RIGHT)


def test_the_assistant_joins_the_template_beyond_p_f_never_over_the_active_arm():
    from leobt.behaviors.motion import fixing_entry

    template = spiral_template(parse_box("270x207x80"), parse_object("PEF-972")).points
    k, f = 28, 12  # p^F before p^L along the template (the Right arm assists the Left)
    right_home = np.array([0.195, 0.0])  # nearer to the right semicircle, far beyond p^L
    entry = fixing_entry(template, k, f, right_home)
    assert entry <= f
    assert entry == int(np.argmin(np.linalg.norm(template[: f + 1, :2] - right_home, axis=1)))
    # p^F after p^L: the entry is at or after p^F
    assert fixing_entry(template, 28, 60, right_home) >= 60


def test_the_carry_to_p_l_joins_the_template_past_the_packed_part():
    """PEF-972's end, grasped outside the −x wall: the nearest template point is on the packed
    outer loop (p*_45); the carry joins at p*_s … p^L instead, never winding round the loop."""
    from leobt.behaviors.motion import placing_entry

    template = spiral_template(parse_box("270x207x80"), parse_object("PEF-972")).points
    grasp = np.array([-0.148, -0.018])
    nearest = int(np.argmin(np.linalg.norm(template[:, :2] - grasp, axis=1)))
    assert nearest < 60
    entry = placing_entry(template, 142, 145, grasp)
    assert 142 <= entry <= 145
    assert entry == 142 + int(np.argmin(np.linalg.norm(template[142:146, :2] - grasp, axis=1)))


@pytest.mark.parametrize(
    ("grasping", "expected_z"),
    [
        (Pose4(-0.30, 0.0, 0.250, 0.0), 0.250 - 0.015),  # a tail in the air: 15 mm deeper
        (Pose4(0.02, 0.0, 0.030, 0.0), None),  # inside the box: not below a centre line on the floor
        (Pose4(-0.134, 0.0, 0.110, 0.0), None),  # over the rim: not below a centre line lying on it
    ],
)
def test_approach_with_a_depth_goes_deeper_only_where_the_object_is_in_the_air(
    scenario, tmp_path, planned, grasping, expected_z
):
    backend = ScriptedBackend(scenario)
    backend.poses[Arm.LEFT] = Pose4(grasping.x, grasping.y, 0.35, 0.0)
    Blackboard.set("/refs", type(planned)(**{**planned.__dict__, "grasping": grasping}))
    run_until_done(tree_from_yaml("root:\n  approach: {arm: active, target: grasp, depth_m: 0.015}\n", tmp_path, backend), backend)
    d_o, h_b = scenario.leo.width_m, scenario.box.height_m
    floor = d_o / 2 if abs(grasping.x) < scenario.box.length_m / 2 - d_o else h_b + d_o / 2
    lowest = max(grasping.z - 0.015, floor)
    assert backend.pose(Arm.LEFT).z == pytest.approx(expected_z if expected_z is not None else min(grasping.z, lowest))
    assert backend.pose(Arm.LEFT).z >= min(grasping.z, floor) - 1e-9


def test_carrying_round_the_box_end_turns_the_held_object_half_a_turn(scenario, tmp_path, planned):
    # Cycle 2 of PEF-972: the tail rises from the packed part over the −x rim; p^L = p*_64 lies
    # beyond the semicircle round the −x end, where the template heads +x: the held tangent
    # (towards −x at p^G) must turn by about −π, although the jaws' θ mod π barely changes.
    template = Blackboard.get("/model").template
    tail = np.linspace([-0.05, -0.07, 0.03], [-0.70, 0.05, 0.45], 60)
    refs = reference_points(template, 45, tail, Arm.LEFT, previous_k=28)
    assert refs.k == 63
    Blackboard.set("/refs", refs)
    backend = ScriptedBackend(scenario)
    backend.poses[Arm.LEFT] = refs.grasping.with_z(refs.grasping.z + 0.08)
    backend.closed[Arm.LEFT] = True
    run_until_done(tree_from_yaml("root:\n  hover: {arm: active, target: place, delta_h_m: 0.08}\n", tmp_path, backend), backend)
    turn = backend.pose(Arm.LEFT).theta - refs.grasping.theta
    assert turn == pytest.approx(-math.pi, abs=0.5)
    assert math.remainder(backend.pose(Arm.LEFT).theta - refs.placing.theta, math.pi) == pytest.approx(0.0, abs=1e-6)


def test_hover_over_rises_to_the_initial_height_crosses_and_descends_onto_the_reference(scenario, tmp_path, planned):
    # the assistant at a press low in the box goes to p^F over the box, not along the template
    backend = ScriptedBackend(scenario)
    backend.poses[Arm.RIGHT] = Pose4(-0.06, 0.06, 0.02, 0.0)
    run_until_done(tree_from_yaml("root:\n  hover: {arm: assistant, target: fix, route: over}\n", tmp_path, backend), backend)
    p_f = planned.fixing
    end = backend.pose(Arm.RIGHT)
    assert end.as_array() == pytest.approx([p_f.x, p_f.y, p_f.z + 0.08, p_f.theta], abs=1e-6)
    path = backend.commands[Arm.RIGHT].trajectory.samples(100.0).position
    z0 = backend.home_pose(Arm.RIGHT).z
    moving = np.linalg.norm(path[:, :2] - path[0, :2], axis=1) > 1e-3  # once it has left its start
    arrived = np.linalg.norm(path[:, :2] - [p_f.x, p_f.y], axis=1) < 1e-3
    assert path[moving & ~arrived, 2].min() >= z0 - 1e-3  # the whole crossing at z(t0)
