"""Point-to-point and chained trajectories: limits at every sample, endpoints, θ the short
way, the deviation bound, sampling rates, and smooth stops."""

from __future__ import annotations

import math

import numpy as np
import pytest
from motion_checks import assert_within_limits, finite_differences

from leobt.motion import MotionError, MotionLimits, Workspace, point_to_point, through_waypoints
from leobt.motion.pass_through import change_distance, reachable_speed
from leobt.motion.polyline import distance_to_polyline

LIMITS = MotionLimits()


def arc_waypoints(points: int = 25, radius: float = 0.1, turn: float = math.pi) -> np.ndarray:
    s = np.linspace(0.0, turn, points)
    return np.column_stack([radius * np.cos(s), radius * np.sin(s), np.full(points, 0.15), s / 2])


def test_point_to_point_hits_both_ends_at_rest_and_respects_limits():
    start, goal = np.array([0.0, 0.0, 0.2, 0.0]), np.array([0.12, -0.05, 0.1, 0.4])
    trajectory = point_to_point(start, goal, LIMITS)
    assert np.allclose(trajectory.sample(0.0).position, start)
    assert np.allclose(trajectory.sample(trajectory.duration).position, goal, atol=1e-9)
    assert np.allclose(trajectory.sample(trajectory.duration).velocity, 0.0, atol=1e-9)
    assert np.allclose(trajectory.goal, goal)
    assert_within_limits(trajectory, LIMITS)


def test_point_to_point_is_a_straight_line():
    trajectory = point_to_point([0, 0, 0.2, 0], [0.2, 0.1, 0.05, 1.0], LIMITS)
    assert trajectory.max_deviation_m < 1e-9


def test_long_move_lasts_at_least_distance_over_speed_limit():
    """A 1 m move along x at ≤ 0.25 m/s cannot take less than 4 s, nor much more than
    4 s plus the jerk-limited ramps (v/a + a/j = 0.45 s each way)."""
    trajectory = point_to_point([0, 0, 0, 0], [1.0, 0, 0, 0], LIMITS)
    assert 4.0 <= trajectory.duration <= 4.0 + 0.45 + 1e-6


@pytest.mark.parametrize("start_deg, goal_deg, turn_deg", [(170, -170, 20), (-170, 170, -20), (10, 350, -20), (0, 180, 180)])
def test_theta_takes_the_short_way(start_deg, goal_deg, turn_deg):
    trajectory = point_to_point([0, 0, 0.1, math.radians(start_deg)], [0, 0, 0.1, math.radians(goal_deg)], LIMITS)
    turned = trajectory.goal[3] - trajectory.start[3]
    assert math.degrees(abs(turned)) == pytest.approx(abs(turn_deg))
    theta = trajectory.samples(200).position[:, 3]
    assert np.ptp(theta) == pytest.approx(math.radians(abs(turn_deg)))


def test_chained_path_respects_limits_hits_waypoints_and_keeps_the_bound():
    waypoints = arc_waypoints()
    trajectory = through_waypoints(waypoints, LIMITS, max_deviation_m=0.003)
    assert_within_limits(trajectory, LIMITS)
    assert np.allclose(trajectory.start, waypoints[0]) and np.allclose(trajectory.goal, waypoints[-1], atol=1e-9)
    positions = trajectory.samples(1000).position
    deviation = distance_to_polyline(positions[:, :3], waypoints[:, :3])
    assert deviation.max() <= 0.003 + 1e-6
    assert trajectory.max_deviation_m == pytest.approx(deviation.max(), abs=2e-4)
    # every interior waypoint is passed through (within the sampling step's travel)
    for waypoint in waypoints[1:-1]:
        assert np.linalg.norm(positions[:, :3] - waypoint[:3], axis=1).min() < LIMITS.velocity[0] / 1000


def test_chained_path_does_not_stop_at_waypoints_and_is_faster():
    waypoints = arc_waypoints()
    chained = through_waypoints(waypoints, LIMITS)
    stopped = through_waypoints(waypoints, LIMITS, stop_at_waypoints=True)
    assert chained.duration < 0.6 * stopped.duration
    speed = np.linalg.norm(chained.samples(500).velocity[:, :3], axis=1)
    middle = speed[len(speed) // 4 : 3 * len(speed) // 4]
    assert middle.min() > 0.02


@pytest.mark.parametrize("bound", [0.003, 0.001])
def test_reported_deviation_is_an_upper_bound_of_the_densely_sampled_motion(bound):
    """The chaining samples each segment sparsely but reports a certified bound: no 0.1 ms
    sample of the motion is farther from the polyline than ``max_deviation_m``."""
    zigzag = np.array([[0, 0, 0.1, 0], [0.03, 0.01, 0.1, 0.1], [0.06, -0.01, 0.12, 0.2], [0.09, 0.02, 0.1, 0.2], [0.12, 0, 0.1, 0]])
    for waypoints in (arc_waypoints(), zigzag):
        trajectory = through_waypoints(waypoints, LIMITS, max_deviation_m=bound)
        dense = distance_to_polyline(trajectory.samples(10000).position[:, :3], waypoints[:, :3]).max()
        assert dense <= trajectory.max_deviation_m + 1e-12
        assert trajectory.max_deviation_m <= bound + 1e-9


def test_reachable_speed_is_the_speed_whose_change_fills_the_length():
    """The closed form inverts change_distance in both regimes (below and past a²/j)."""
    for v_from, length in [(0.0, 0.001), (0.05, 0.02), (0.1, 0.3), (0.0, 0.5)]:
        v_to = reachable_speed(v_from, length, 1.0, 5.0)
        assert v_to > v_from
        assert change_distance(v_from, v_to, 1.0, 5.0) == pytest.approx(length, rel=1e-6)


def test_tighter_bound_is_kept_and_slower():
    corner = np.array([[0, 0, 0.1, 0], [0.15, 0, 0.1, 0], [0.15, 0.15, 0.1, 0]])
    loose = through_waypoints(corner, LIMITS, max_deviation_m=0.005)
    tight = through_waypoints(corner, LIMITS, max_deviation_m=0.0005)
    assert loose.max_deviation_m <= 0.005 + 1e-9
    assert tight.max_deviation_m <= 0.0005 + 1e-9
    assert tight.duration >= loose.duration - 1e-9
    assert_within_limits(loose, LIMITS)


def test_zero_bound_stops_at_the_corner():
    corner = np.array([[0, 0, 0.1, 0], [0.1, 0, 0.1, 0], [0.1, 0.1, 0.1, 0]])
    trajectory = through_waypoints(corner, LIMITS, max_deviation_m=0.0)
    assert trajectory.max_deviation_m < 1e-9
    assert np.allclose(trajectory.sample(trajectory.segment_durations[0]).velocity, 0.0, atol=1e-9)


@pytest.mark.parametrize("rate_hz", [125.0, 500.0, 240.0])
def test_sampling_at_control_rates_ends_exactly_at_the_goal(rate_hz):
    trajectory = point_to_point([0, 0, 0.1, 0], [0.05, 0.02, 0.12, 0.3], LIMITS)
    times = trajectory.sample_times(rate_hz)
    assert times[0] == 0.0 and times[-1] == pytest.approx(trajectory.duration)
    assert np.allclose(np.diff(times)[:-1], 1.0 / rate_hz)
    samples = trajectory.samples(rate_hz)
    assert samples.position.shape == (len(times), 4)
    assert np.allclose(samples.position[-1], trajectory.goal)


def test_sample_is_clamped_at_the_ends():
    trajectory = point_to_point([0, 0, 0.1, 0], [0.05, 0, 0.1, 0], LIMITS)
    assert np.allclose(trajectory.sample(-1.0).position, trajectory.start)
    after = trajectory.sample(trajectory.duration + 5.0)
    assert np.allclose(after.position, trajectory.goal) and np.allclose(after.velocity, 0.0, atol=1e-12)


def test_stopping_decelerates_within_limits_and_ends_at_rest():
    trajectory = through_waypoints(arc_waypoints(), LIMITS)
    t = 0.5 * trajectory.duration
    state = trajectory.sample(t)
    stop = trajectory.stopping(t)
    assert np.allclose(stop.start, state.position)
    assert np.allclose(stop.sample(0.0).velocity, state.velocity)
    final = stop.sample(stop.duration)
    assert np.allclose(final.velocity, 0.0, atol=1e-9) and np.allclose(final.acceleration, 0.0, atol=1e-9)
    assert_within_limits(stop, LIMITS)
    # no axis needs longer than braking from its speed and acceleration at full jerk and
    # acceleration: |v|/a + |a0|/j + a/j bounds the time-optimal stop
    v, a0 = np.abs(state.velocity), np.abs(state.acceleration)
    bound = v / LIMITS.max_acceleration + a0 / LIMITS.max_jerk + LIMITS.max_acceleration / LIMITS.max_jerk
    assert stop.duration <= bound.max() + 1e-6
    assert stop.duration < trajectory.duration - t


def test_stopping_with_lower_limits_still_ends_at_rest():
    trajectory = point_to_point([0, 0, 0.1, 0], [0.4, 0, 0.1, 0], LIMITS)
    gentle = LIMITS.scaled(0.5)
    stop = trajectory.stopping(trajectory.duration / 2, gentle)
    assert np.allclose(stop.sample(stop.duration).velocity, 0.0, atol=1e-9)
    _, acceleration, _ = finite_differences(stop)
    assert (np.abs(acceleration) <= gentle.max_acceleration * 1.01 + 1e-6).all()


def test_workspace_refuses_a_target_outside_naming_axis_and_bound():
    workspace = Workspace((-0.3, -0.3, 0.0), (0.3, 0.3, 0.4))
    with pytest.raises(MotionError, match=r"axis z = -10.0 mm is below the bound 0.0 mm"):
        point_to_point([0, 0, 0.1, 0], [0.1, 0, -0.01, 0], LIMITS, workspace)


def test_workspace_refuses_an_overshoot_between_waypoints():
    """Passing the corner waypoint at speed bulges past it; with the workspace edge at the
    corner itself, the plan is refused (naming the planned motion's extreme) before moving."""
    workspace = Workspace((-0.5, -0.5, 0.0), (0.2, 0.5, 0.5))
    path = np.array([[0, 0, 0.1, 0], [0.2, 0.0, 0.1, 0], [0.2, 0.2, 0.1, 0]])
    with pytest.raises(MotionError, match=r"highest point of the planned motion .* axis x"):
        through_waypoints(path, LIMITS, 0.003, workspace)
    through_waypoints(path, LIMITS, 0.0, workspace)  # stopping at the corner stays inside


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"velocity": (0.25, 0.25, 0.0, 1.5)}, "velocity limit for axis z"),
        ({"jerk": (5, 5, 5, float("nan"))}, "jerk limit for axis θ"),
        ({"acceleration": (1, 1, 1)}, "4 values"),
    ],
)
def test_bad_limits_are_refused(kwargs, message):
    with pytest.raises(MotionError, match=message):
        MotionLimits(**kwargs)


def test_scaled_limits_run_the_same_path_slower():
    path = arc_waypoints(12)
    fast = through_waypoints(path, LIMITS, max_deviation_m=0.0)
    slow = through_waypoints(path, LIMITS.scaled(0.5), max_deviation_m=0.0)
    assert slow.duration == pytest.approx(2 * fast.duration, rel=1e-6)


def test_bad_waypoints_are_refused():
    with pytest.raises(MotionError, match=r"\(N, 4\)"):
        through_waypoints(np.zeros((3, 3)), LIMITS)
    with pytest.raises(MotionError, match="waypoint 1 is not finite"):
        through_waypoints(np.array([[0, 0, 0, 0], [np.nan, 0, 0, 0]]), LIMITS)
