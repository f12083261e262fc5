"""Grasp, follow, release, press-and-hold, spring-back and halt on MuJoCo, run for real."""

from __future__ import annotations

import math

import numpy as np
import pytest
from mujoco_scenes import grip, move, off_clamped_line, rod_point, short_scenario, swing

from leobt.arms import Arm
from leobt.backends.base import CommandState
from leobt.backends.mujoco.backend import MuJoCoBackend
from leobt.backends.mujoco.gripper import HORIZONTAL_DRIVE, LINEAR_DRIVE, YAW_DRIVE
from leobt.backends.mujoco.mjcf import gripper_body
from leobt.motion import MotionLimits, point_to_point


def grasp(sim: MuJoCoBackend, arm: Arm, fraction: float) -> np.ndarray:
    """Hover over the rod point, approach it at the centre-line height z*, close: the grasp point."""
    point = rod_point(sim, fraction)
    assert move(sim, arm, [point[0], point[1], 0.15, 0.0]).state is CommandState.SUCCEEDED
    assert move(sim, arm, [point[0], point[1], point[2], 0.0]).state is CommandState.SUCCEEDED
    assert grip(sim, arm, True).state is CommandState.SUCCEEDED
    return point


def test_a_closed_gripper_holds_the_rod_and_it_follows_the_tool(backend):
    grasp(backend, Arm.RIGHT, 0.2)
    assert backend.holding(Arm.RIGHT) and backend.gripper_closed(Arm.RIGHT)
    tool = backend.pose(Arm.RIGHT).position
    held = rod_point(backend, 0.2) - tool
    assert move(backend, Arm.RIGHT, [*(tool + [0.0, 0.0, 0.12]), 0.0]).state is CommandState.SUCCEEDED
    goal = [0.05, -0.05, 0.2, 0.6]
    backend.start_motion(Arm.RIGHT, point_to_point(backend.pose(Arm.RIGHT).as_array(), np.array(goal), backend.motion_limits))
    worst = 0.0
    while backend.command_status(Arm.RIGHT).state is CommandState.RUNNING:
        backend.step()
        pose = backend.pose(Arm.RIGHT)
        c, s = math.cos(pose.theta), math.sin(pose.theta)
        rotated = np.array([c * held[0] - s * held[1], s * held[0] + c * held[1], held[2]])
        worst = max(worst, float(np.linalg.norm(rod_point(backend, 0.2) - pose.position - rotated)))
    assert backend.command_status(Arm.RIGHT).state is CommandState.SUCCEEDED
    assert backend.pose(Arm.RIGHT).as_array() == pytest.approx(goal, abs=1e-4)  # the drive settles on the goal
    assert worst < 0.003  # the held point rides with the tool within 3 mm while it turns and moves
    assert backend.fault() is None


def test_closing_on_nothing_closes_but_holds_nothing(backend):
    home = backend.pose(Arm.LEFT)
    status = grip(backend, Arm.LEFT, True)
    assert status.state is CommandState.SUCCEEDED  # a grasp (Close with hold) fails on holding() instead
    assert backend.gripper_closed(Arm.LEFT) and not backend.holding(Arm.LEFT)
    assert backend.pose(Arm.LEFT) == home


def test_opening_releases_the_rod_where_it_was_put(backend):
    grasp(backend, Arm.RIGHT, 0.2)
    tool = backend.pose(Arm.RIGHT).position
    assert move(backend, Arm.RIGHT, [tool[0], tool[1] + 0.06, tool[2], 0.0]).state is CommandState.SUCCEEDED
    placed = rod_point(backend, 0.2)
    assert grip(backend, Arm.RIGHT, False).state is CommandState.SUCCEEDED
    assert not backend.holding(Arm.RIGHT) and not backend.gripper_closed(Arm.RIGHT)
    assert move(backend, Arm.RIGHT, [*(backend.pose(Arm.RIGHT).position + [0.0, 0.0, 0.1]), 0.0]).state is CommandState.SUCCEEDED
    # The rod does not come up with the open gripper, and friction on the table keeps the drag.
    assert np.linalg.norm(rod_point(backend, 0.2) - placed) < 0.01
    assert rod_point(backend, 0.2)[2] == pytest.approx(backend.scenario.leo.width_m / 2, abs=1e-3)


def press(sim: MuJoCoBackend, arm: Arm, fraction: float) -> np.ndarray:
    """Close on nothing, then Fix: send the closed fingertips 4 mm below the rod's top surface."""
    assert grip(sim, arm, True).state is CommandState.SUCCEEDED and not sim.holding(arm)  # closed, ready to press
    point = rod_point(sim, fraction)
    surface = point[2] + sim.scenario.leo.width_m / 2
    assert move(sim, arm, [point[0], point[1], 0.12, 0.0]).state is CommandState.SUCCEEDED
    target = surface + sim.gripper.reach_below_m - 0.004
    assert move(sim, arm, [point[0], point[1], target, 0.0]).state is CommandState.SUCCEEDED
    return point


def test_a_pressing_gripper_holds_the_rod_while_the_other_releases_it(backend):
    """Fix: the active arm has dragged its end aside; the closed assistant presses the rod onto
    the table, stopping on its surface; the active arm opens and leaves."""
    grasp(backend, Arm.RIGHT, 0.1)
    tool = backend.pose(Arm.RIGHT).position
    assert move(backend, Arm.RIGHT, [tool[0], tool[1] + 0.03, tool[2], 0.0]).state is CommandState.SUCCEEDED
    pressed = press(backend, Arm.LEFT, 0.6)
    drive_force = -backend.data.actuator_force[backend._drive_actuators[Arm.LEFT][2]]
    assert 0.0 < drive_force <= 60.0  # the force-limited drive presses on the rod ...
    assert backend.pose(Arm.LEFT).z > backend._arms[Arm.LEFT].pose[2] + 0.003  # ... and stops on its surface
    assert grip(backend, Arm.RIGHT, False).state is CommandState.SUCCEEDED
    assert move(backend, Arm.RIGHT, [*(backend.pose(Arm.RIGHT).position + [0.0, 0.0, 0.1]), 0.0]).state is CommandState.SUCCEEDED
    for _ in range(15):
        backend.step()
    assert backend.fault() is None
    held = rod_point(backend, 0.6)
    assert np.linalg.norm(held[:2] - pressed[:2]) < 0.003
    assert held[2] == pytest.approx(pressed[2], abs=0.003)  # pressed onto the table, not through it
    assert rod_point(backend, 0.1)[2] == pytest.approx(pressed[2], abs=0.003)  # the released end lies on the table


@pytest.mark.parametrize("backend", [{"rod_contact": "round"}], indirect=True)
def test_closing_a_pressing_gripper_again_does_not_take_hold_of_the_rod(backend):
    """The assistant's next movement starts with Close while it still presses: pushing on the
    flank of a rod held in place (here by the other gripper), its shut fingers have the centre
    line in the open jaws' space, but they close on nothing and lift off without it. The rod
    collides round here: shut fingers land on a box contact's flat top, with the centre line
    below the jaws."""
    grasp(backend, Arm.RIGHT, 0.45)
    assert grip(backend, Arm.LEFT, True).state is CommandState.SUCCEEDED
    point = rod_point(backend, 0.65)
    beside = [point[0], point[1] + 0.024, point[2] + 0.008, 0.0]  # the closing axis is y
    assert move(backend, Arm.LEFT, [beside[0], beside[1], 0.12, 0.0]).state is CommandState.SUCCEEDED
    assert move(backend, Arm.LEFT, beside).state is CommandState.SUCCEEDED
    assert backend._enclosed(Arm.LEFT, backend.gripper.opening_m).size  # what open jaws would hold
    assert grip(backend, Arm.LEFT, True).state is CommandState.SUCCEEDED
    assert backend.gripper_closed(Arm.LEFT) and not backend.holding(Arm.LEFT)
    assert move(backend, Arm.LEFT, [beside[0], beside[1], 0.15, 0.0]).state is CommandState.SUCCEEDED
    assert rod_point(backend, 0.65)[2] == pytest.approx(point[2], abs=0.003)


@pytest.mark.parametrize("backend", [{}, {"finger_contact": "round"}], indirect=True, ids=["box", "round fingers"])
def test_a_press_stops_on_the_rod_below_its_setpoint_and_the_setpoint_is_the_last_goal(backend):
    """commanded_pose is the drive's setpoint: sent below the rod's surface, the press stops on
    it (pose) while the setpoint (commanded_pose) is the Fix's goal, where the next plan starts."""
    target = press(backend, Arm.LEFT, 0.5)
    goal = [target[0], target[1], target[2] + backend.scenario.leo.width_m / 2 + backend.gripper.reach_below_m - 0.004, 0.0]
    assert backend.commanded_pose(Arm.LEFT).as_array() == pytest.approx(goal, abs=1e-9)
    assert backend.pose(Arm.LEFT).z > goal[2] + 0.002
    assert backend.pose(Arm.LEFT).position[:2] == pytest.approx(goal[:2], abs=5e-4)


def test_the_fingers_touch_the_rod_with_their_own_friction_and_all_else_with_the_contacts(backend):
    """finger_friction: a press's finger-rod contacts take the fingers' μ (their geoms' priority),
    the rod's contacts with the table keep ``friction``."""
    press(backend, Arm.LEFT, 0.5)
    model, data = backend.model, backend.data
    fingers = {model.geom(f"left_finger_{side}").id for side in ("-y", "+y")}
    rod = {model.geom(f"rod_geom_{k}").id for k in range(backend.rod.segments)}
    mu = {"finger": set(), "table": set()}
    for contact in data.contact[: data.ncon]:
        pair = {int(contact.geom1), int(contact.geom2)}
        if pair & rod and pair & fingers:
            mu["finger"].add(round(float(contact.friction[0]), 6))
        elif pair & rod and model.geom("table").id in pair:
            mu["table"].add(round(float(contact.friction[0]), 6))
    options = backend.options
    assert mu == {"finger": {options.finger_friction}, "table": {options.friction}}
    assert options.finger_friction != options.friction


def test_sideways_the_drive_holds_like_a_position_controlled_arm_and_gives_way_down():
    """40 N on the gripper for 0.5 s: sideways it yields ~2.5 mm (16 kN/m, a UR arm under
    position control), downwards ~10 mm (4 kN/m: Fix presses with a force, not a position)."""
    sim = MuJoCoBackend(short_scenario())
    try:
        body = sim.model.body(gripper_body(Arm.LEFT)).id
        shifts = []
        for direction in ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]):
            start = sim.pose(Arm.LEFT).position
            for _ in range(round(0.5 / sim.control_period_s)):
                sim.data.xfrc_applied[body, :3] = 40.0 * np.array(direction)
                sim.step()
            shifts.append(float(np.dot(sim.pose(Arm.LEFT).position - start, direction)))
            sim.data.xfrc_applied[body, :3] = 0.0
            for _ in range(round(0.5 / sim.control_period_s)):
                sim.step()
        sideways, down = 40.0 / HORIZONTAL_DRIVE.kp, 40.0 / LINEAR_DRIVE.kp  # 2.5 mm and 10 mm
        assert shifts[0] == pytest.approx(sideways, rel=0.2) and shifts[1] == pytest.approx(sideways, rel=0.2)
        assert shifts[2] == pytest.approx(down, rel=0.1)
        assert sideways < 0.003 < 0.009 < down
        assert sim.commanded_pose(Arm.LEFT) == sim.scenario.arm_spec(Arm.LEFT).home  # it never moved the setpoint
    finally:
        sim.close()


def test_the_wrist_holds_its_yaw_against_a_bent_rods_moment_and_gives_way_above_its_rating():
    """1.5 N·m about z (a PEF rod bent to R 65 mm: E·I/R) turns the jaws by under 1°; 20 N·m,
    above the UR3 wrist's rated 12 N·m, turns them on."""
    sim = MuJoCoBackend(short_scenario())
    try:
        body = sim.model.body(gripper_body(Arm.LEFT)).id
        turns = []
        for moment in (1.5, 20.0):
            start = sim.pose(Arm.LEFT).theta
            for _ in range(round(0.3 / sim.control_period_s)):
                sim.data.xfrc_applied[body, 5] = moment
                sim.step()
            turns.append(sim.pose(Arm.LEFT).theta - start)
            sim.data.xfrc_applied[body, 5] = 0.0
            for _ in range(round(1.0 / sim.control_period_s)):
                sim.step()
        assert turns[0] == pytest.approx(1.5 / YAW_DRIVE.kp, rel=0.2)
        assert 0 < turns[0] < math.radians(1.0)
        assert turns[1] > math.radians(30.0)
    finally:
        sim.close()


def test_the_bent_rod_springs_back_when_released(backend):
    """One gripper clamps the rod, the other bends it 20° about the clamp and lets go: the elastic
    rod straightens out again (friction on the table is far below its bending stiffness)."""
    grasp(backend, Arm.LEFT, 0.55)
    clamp = backend.pose(Arm.LEFT).position
    grasp(backend, Arm.RIGHT, 0.05)
    assert swing(backend, Arm.RIGHT, clamp[:2], -0.35).state is CommandState.SUCCEEDED
    bent = off_clamped_line(backend, Arm.LEFT)
    assert bent > 0.03
    assert grip(backend, Arm.RIGHT, False).state is CommandState.SUCCEEDED
    assert move(backend, Arm.RIGHT, [*(backend.pose(Arm.RIGHT).position + [0.0, 0.0, 0.08]), 0.0]).state is CommandState.SUCCEEDED
    for _ in range(30):
        backend.step()
    assert off_clamped_line(backend, Arm.LEFT) < 0.2 * bent
    assert backend.fault() is None


def test_halting_decelerates_within_the_limits_and_fails_the_motion(backend):
    start = backend.pose(Arm.LEFT).as_array()
    limits = backend.motion_limits
    backend.start_motion(Arm.LEFT, point_to_point(start, start + [0.0, -0.3, 0.0, 0.0], limits))
    for _ in range(15):
        backend.step()
    moving = backend.pose(Arm.LEFT).as_array()
    backend.halt(Arm.LEFT)
    status = backend.command_status(Arm.LEFT)
    assert status.state is CommandState.FAILED and "halted" in status.reason
    positions = [moving]
    for _ in range(30):
        backend.step()
        positions.append(backend.pose(Arm.LEFT).as_array())
    travel = np.abs(positions[-1][1] - moving[1])
    # From at most v_max, braking at a_max with jerk j: v²/(2a) + v·a/(2j)-ish, well under 7 cm.
    v, a, j = limits.velocity[1], limits.acceleration[1], limits.jerk[1]
    assert 0.0 < travel < v**2 / (2 * a) + v * a / j
    assert np.linalg.norm(positions[-1] - positions[-2]) < 1e-9  # at rest
    assert backend.command_status(Arm.LEFT).state is CommandState.FAILED


@pytest.mark.parametrize(
    "offset, limits, reason",
    [
        ([0.02, 0.0, 0.0, 0.0], None, "from the arm"),
        ([0.0, 0.0, 0.0, 0.0], MotionLimits(velocity=(1.0, 1.0, 1.0, 1.5)), "velocity limits"),
    ],
)
def test_a_trajectory_the_arm_cannot_start_is_refused_with_the_reason(backend, offset, limits, reason):
    start = backend.pose(Arm.RIGHT).as_array() + offset
    trajectory = point_to_point(start, start + [0.0, 0.05, 0.0, 0.0], limits or backend.motion_limits)
    backend.start_motion(Arm.RIGHT, trajectory)
    status = backend.command_status(Arm.RIGHT)
    assert status.state is CommandState.FAILED and reason in status.reason
    backend.step()
    assert backend.pose(Arm.RIGHT).as_array() == pytest.approx(backend.home_pose(Arm.RIGHT).as_array())


def test_a_trajectory_below_the_table_is_refused(backend):
    start = backend.pose(Arm.RIGHT).as_array()
    backend.start_motion(Arm.RIGHT, point_to_point(start, [0.25, -0.3, 0.005, 0.0], backend.motion_limits))
    status = backend.command_status(Arm.RIGHT)
    assert status.state is CommandState.FAILED and "below the table" in status.reason


def test_the_ur3_links_follow_the_tool_and_refuse_what_is_out_of_reach():
    sim = MuJoCoBackend(short_scenario(arm_model="ur3"))
    point = rod_point(sim, 0.2)
    assert move(sim, Arm.RIGHT, [point[0], point[1], 0.15, 0.3]).state is CommandState.SUCCEEDED
    mount = sim._ur3._mounts[Arm.RIGHT]
    assert mount.tool_pose(sim._ur3.joints[Arm.RIGHT]) == pytest.approx(sim._arms[Arm.RIGHT].pose, abs=1e-6)
    start = sim.pose(Arm.RIGHT).as_array()
    sim.start_motion(Arm.RIGHT, point_to_point(start, [1.2, 0.0, 0.15, 0.0], MotionLimits()))
    status = sim.command_status(Arm.RIGHT)
    sim.close()
    assert status.state is CommandState.FAILED and "cannot reach" in status.reason
