"""The Hover-follow path (paper: "Path planning for robots following the object"): Δh above
the skeleton, clear of the box walls, and the straight moves of the other primitives."""

from __future__ import annotations

import numpy as np
import pytest
from motion_checks import assert_within_limits

from leobt.catalog import parse_box, parse_object
from leobt.geometry.template import spiral_template
from leobt.motion import MotionError, MotionLimits, through_waypoints
from leobt.motion.clearance import check_clearance, distance_to_walls
from leobt.motion.follow import hover_follow, hover_follow_waypoints, reset_waypoints, vertical_move

BOX = parse_box("270x207x80")
HOVER = 0.05
LIMITS = MotionLimits()


def draped_skeleton() -> np.ndarray:
    """A rod lying inside the box along y = −50 mm, then over the +x rim onto the table."""
    x = np.linspace(-0.1, 0.3, 81)
    wall = BOX.length_m / 2
    z = 0.019 + (BOX.height_m) * np.exp(-(((x - wall) / 0.04) ** 2))
    return np.column_stack([x, np.full_like(x, -0.05), z])


def test_follow_waypoints_are_delta_h_above_the_skeleton_and_end_above_the_target():
    skeleton = draped_skeleton()
    current = np.array([-0.2, 0.0, 0.3, 0.0])
    path = hover_follow_waypoints(current, skeleton, 70, HOVER, BOX, 0.0)
    assert np.allclose(path[0], current)
    assert np.allclose(path[-1, :3], skeleton[70] + [0, 0, HOVER])
    # the entry is above the skeleton point nearest to the current position (index 0 here)
    assert np.allclose(path[1, :2], skeleton[0, :2])
    follow = path[1:]
    height = follow[:, 2] - np.interp(follow[:, 0], skeleton[:, 0], skeleton[:, 2])
    assert (height >= HOVER - 1e-9).all()
    flat = follow[:, 0] < -0.02  # well inside the box the skeleton is flat (bump < 1 µm): exactly Δh
    assert flat.sum() >= 3 and np.allclose(height[flat], HOVER, atol=1e-6)


def test_follow_trajectory_stays_delta_h_above_the_skeleton_within_the_bound():
    skeleton = draped_skeleton()
    path = hover_follow_waypoints(np.array([-0.2, 0.0, 0.3, 0.0]), skeleton, 70, HOVER, BOX, 0.0)
    trajectory = through_waypoints(path, LIMITS, 0.003)
    assert_within_limits(trajectory, LIMITS)
    positions = trajectory.samples(500).position
    over = (positions[:, 0] >= skeleton[0, 0]) & (positions[:, 0] <= skeleton[70, 0])
    below = np.interp(positions[over, 0], skeleton[:, 0], skeleton[:, 2])
    near = np.abs(positions[over, 1] - skeleton[0, 1]) < 0.01  # over the rod, not in transit
    assert (positions[over][near, 2] - below[near] >= HOVER - 0.003 - 1e-6).all()


def test_follow_over_the_wall_clears_the_rim():
    skeleton = draped_skeleton()
    clearance = 0.01
    path = hover_follow_waypoints(np.array([-0.2, 0.0, 0.3, 0.0]), skeleton, 80, HOVER, BOX, 0.0, wall_clearance_m=clearance)
    trajectory = through_waypoints(path, LIMITS, 0.003)
    report = check_clearance(trajectory, skeleton, BOX)
    assert report.wall_m >= clearance - 0.003
    assert report.object_m >= HOVER / 2 - 0.003


def test_low_curve_near_the_wall_is_lifted_above_the_rim():
    """A template point d_O/2 from the long wall, hover lower than the rim: the waypoints
    next to the wall go up to h_B + clearance."""
    template = spiral_template(BOX, parse_object("PEF-972"))
    path = hover_follow_waypoints(
        np.array([0.1, -0.08, 0.1, 0.0]), template.points, 20, 0.02, BOX, 0.0, wall_clearance_m=0.01, tool_radius_m=0.02
    )
    near_wall = distance_to_walls(np.column_stack([path[:, :2], np.full(len(path), 0.04)]), BOX) <= 0.03
    assert near_wall.any()
    assert (path[near_wall, 2] >= BOX.height_m + 0.01 - 1e-9).all()


def test_transit_rises_first_when_the_straight_line_would_cut_the_object():
    """From low beside a high bump, the straight line to the entry would pass through the
    object: the path rises first, goes across, then down."""
    skeleton = draped_skeleton()
    current = np.array([0.2, -0.05, 0.06, 0.0])  # beside the rim, below its top
    path = hover_follow_waypoints(current, skeleton, 0, HOVER, BOX, 0.0, entry_index=0)
    assert np.allclose(path[1, :2], current[:2]) and path[1, 2] > current[2]
    report = check_clearance(through_waypoints(path, LIMITS), skeleton, BOX)
    assert report.wall_m > 0.0


def test_hover_follow_checks_and_returns_a_trajectory():
    skeleton = draped_skeleton()
    trajectory = hover_follow(np.array([-0.2, 0.0, 0.3, 0.0]), skeleton, 60, HOVER, BOX, 0.2, LIMITS)
    assert np.allclose(trajectory.goal, [*skeleton[60, :2], skeleton[60, 2] + HOVER, 0.2], atol=1e-9)


def test_per_point_yaw_is_followed():
    skeleton = draped_skeleton()
    yaw = np.linspace(0.0, 0.5, len(skeleton))
    path = hover_follow_waypoints(np.array([-0.2, 0.0, 0.3, 0.0]), skeleton, 40, HOVER, BOX, yaw)
    assert path[-1, 3] == pytest.approx(yaw[40])


def test_bad_inputs_are_refused():
    skeleton = draped_skeleton()
    with pytest.raises(MotionError, match="target index 200"):
        hover_follow_waypoints(np.zeros(4), skeleton, 200, HOVER, BOX, 0.0)
    with pytest.raises(MotionError, match="hover height"):
        hover_follow_waypoints(np.zeros(4), skeleton, 10, 0.0, BOX, 0.0)
    with pytest.raises(MotionError, match="yaw"):
        hover_follow_waypoints(np.zeros(4), skeleton, 10, HOVER, BOX, np.zeros(3))


def test_vertical_move_changes_only_z():
    trajectory = vertical_move([0.05, 0.02, 0.15, 0.3], 0.019, LIMITS)
    samples = trajectory.samples(250).position
    assert np.allclose(samples[:, [0, 1, 3]], [0.05, 0.02, 0.3])
    assert samples[-1, 2] == pytest.approx(0.019)


def test_reset_goes_up_across_and_down_clear_of_the_walls():
    current, initial = np.array([0.1, 0.05, 0.03, 0.4]), np.array([-0.3, 0.0, 0.05, 0.0])
    path = reset_waypoints(current, initial, BOX, 0.01)
    assert np.allclose(path[1, :2], current[:2]) and path[1, 2] == pytest.approx(BOX.height_m + 0.01)
    assert np.allclose(path[2, :2], initial[:2]) and np.allclose(path[-1], initial)
    trajectory = through_waypoints(path, LIMITS, 0.003)
    assert check_clearance(trajectory, np.array([[0, 0, 0.0]]), BOX).wall_m >= 0.01 - 0.003


def test_a_hover_from_a_press_may_lift_off_through_the_centre_line():
    # The assistant pressing 6 mm below the centre line, 2 mm beside it, hovers to another
    # point: rising, it passes within 2 mm of the line, closer than where it starts (6.3 mm).
    template = spiral_template(BOX, parse_object("PEF-972"), points=150).points
    press = template[12] + np.array([0.0, -0.002, -0.006])
    trajectory = hover_follow(np.append(press, 0.0), template, 79, 0.08, BOX, 0.0, LIMITS)
    assert check_clearance(trajectory, template, BOX).object_m < 0.003
    end = trajectory.sample(trajectory.duration).position
    assert end[:3] == pytest.approx(template[79] + [0.0, 0.0, 0.08], abs=1e-6)


def test_the_follow_goes_over_another_gripper_it_passes_and_still_ends_at_its_target():
    # a template-like curve on the box floor; the other arm presses at x = 0, its gripper's top
    # reaching 0.15 m: tool heights within its 0.1 m radius must clear 0.15 m
    curve = np.column_stack([np.linspace(-0.12, 0.12, 49), np.full(49, -0.06), np.full(49, 0.019)])
    obstacle = np.array([[0.0, -0.06, 0.1, 0.15]])
    current = np.array([-0.12, -0.06, 0.2, 0.0])
    path = hover_follow_waypoints(current, curve, 48, HOVER, BOX, 0.0, obstacles=obstacle)
    trajectory = through_waypoints(path, LIMITS, 0.002)
    samples = trajectory.samples(200.0).position
    near = np.linalg.norm(samples[:, :2] - obstacle[0, :2], axis=1) <= obstacle[0, 2]
    assert near.any() and samples[near, 2].min() >= obstacle[0, 3] - 0.002
    assert np.allclose(path[-1, :3], curve[48] + [0, 0, HOVER])  # the target is not raised
    plain = hover_follow_waypoints(current, curve, 48, HOVER, BOX, 0.0)
    assert plain[1:, 2].max() < obstacle[0, 3]  # without it, the follow would pass through


def test_reset_crosses_over_another_gripper_on_its_way():
    start, home = np.array([-0.1, 0.0, 0.05, 0.0]), np.array([0.2, 0.0, 0.28, 0.0])
    obstacle = np.array([[0.05, 0.0, 0.1, 0.4]])  # the other gripper, at z(t0), in the way
    path = reset_waypoints(start, home, BOX, obstacles=obstacle)
    assert path[1:-1, 2].min() >= 0.4 and np.allclose(path[-1], home)
    assert reset_waypoints(start, home, BOX, obstacles=np.array([[0.05, 0.3, 0.1, 0.4]]))[1:-1, 2].max() == pytest.approx(0.28)
