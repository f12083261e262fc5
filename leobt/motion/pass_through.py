"""Pass-through states at interior waypoints, derived from the path's geometry.

The waypoints are first given a speed profile ṡ_i along the path, the smallest of:

- the per-axis velocity limits along the path tangent (the bisector of the incoming and
  outgoing directions), and θ's limit for the rate dθ/ds the path asks for;
- the curvature κ of the circle through w_{i−1}, w_i, w_{i+1}: the centripetal
  acceleration v²·κ and its rate v³·κ² stay within the acceleration and jerk limits;
- a corner speed: turning by φ leaves a lateral speed v·sin(φ/2) to cancel within the
  deviation bound δ; a jerk-limited cancel of lateral speed u travels about u^1.5/√j, hence
  u ≤ (δ²·j)^(1/3). This is a first guess: the chaining verifies the bound by sampling and
  lowers the speed where it is exceeded;
- what the arm can reach from the previous waypoint and shed before the next, starting and
  ending at rest (forward and backward passes). Each segment's speed change is planned as a
  jerk-limited change that starts and ends at zero tangential acceleration, so it needs
  (v₁+v₂)/2 · 2√(Δv/j) of path (Δv/a + a/j once the acceleration limit is reached).

Each pass-through state is then the path's: velocity ṡ·t along the tangent t (θ: ṡ·dθ/ds,
at rest at a θ extremum) and the centripetal acceleration ṡ²·κ·n, with κ the curvature of
the circle through w_{i−1}, w_i, w_{i+1}. Such consistent states keep ruckig's segments close
to the path and to the profile's timing (each segment gets the profile's duration as its
minimum). Every state satisfies |a| ≤ √(2·j·(v_max − |v|)) per axis, which ruckig needs of a
start state.
"""

from __future__ import annotations

import math

import numpy as np

from leobt.motion.limits import MotionLimits

SPEED_MARGIN = 0.98
"""Pass-through accelerations stay this fraction below their bound (numerical headroom)."""

CHANGE_MARGIN = 0.8
"""Speed changes between waypoints plan with this fraction of the acceleration and jerk."""

AXIS_SPEED_FRACTION = 0.9
"""Pass-through speeds stay this fraction below the per-axis velocity limits, leaving each
axis room to accelerate along a curve between waypoints without hitting its limit."""

_REVERSAL_RAD = math.radians(150)
"""Turns sharper than this stop at the waypoint: passing would mean going back on oneself."""


class PassThrough:
    """The path's geometry at each waypoint, and the pass-through states for given speed caps.

    The chaining lowers the cap of a waypoint whose segments break the deviation bound and
    asks for the states again: the forward and backward passes then slow the neighbours too,
    so the speed profile stays one the arm can follow.
    """

    def __init__(self, waypoints: np.ndarray, limits: MotionLimits, max_deviation_m: float) -> None:
        count = len(waypoints)
        self.limits = limits
        self.waypoints = waypoints
        v_max, a_max, j_max = limits.max_velocity, limits.max_acceleration, limits.max_jerk
        steps = np.diff(waypoints[:, :3], axis=0)
        self.lengths = np.linalg.norm(steps, axis=1)
        self.base_speed = np.zeros(count)
        self.reach = np.zeros(count)  # acceleration available along the tangent
        self.jerk_reach = np.zeros(count)  # jerk available along the tangent
        if count < 3:
            return
        len_in, len_out = self.lengths[:-1], self.lengths[1:]
        with np.errstate(divide="ignore", invalid="ignore"):
            d_in, d_out = steps[:-1] / len_in[:, None], steps[1:] / len_out[:, None]
            turn = np.arccos(np.clip(np.einsum("ij,ij->i", d_in, d_out), -1.0, 1.0))
            passing = (len_in >= 1e-9) & (len_out >= 1e-9) & (turn <= _REVERSAL_RAD)
            tangent = d_in + d_out
            tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
            turns = np.diff(waypoints[:, 3])
            theta_slope = np.where(turns[:-1] * turns[1:] > 0, (turns[:-1] + turns[1:]) / (len_in + len_out), 0.0)
            along = np.abs(np.column_stack([tangent, theta_slope]))  # d[x, y, z, θ]/ds
            moving = along > 1e-12
            v_axis = np.where(moving, v_max / along, np.inf).min(axis=1)
            reach = np.where(moving, a_max / along, np.inf).min(axis=1)
            jerk_reach = np.where(moving, j_max / along, np.inf).min(axis=1)
            lateral = (max_deviation_m**2 * float(j_max[:3].min())) ** (1.0 / 3.0)
            v_corner = np.where(turn > 1e-9, lateral / np.sin(turn / 2), np.inf)
            chord = np.linalg.norm(waypoints[2:, :3] - waypoints[:-2, :3], axis=1)
            curvature = np.where(chord > 1e-12, 2 * np.sin(turn) / chord, 0.0)
            bent = (np.linalg.norm(d_out - d_in, axis=1) > 1e-12) & (curvature > 1e-12)
            v_curve = np.where(
                bent,
                np.minimum(
                    np.sqrt(CHANGE_MARGIN * a_max[:3].min() / curvature),
                    np.cbrt(CHANGE_MARGIN * j_max[:3].min() / curvature**2),
                ),
                np.inf,
            )
        inner = slice(1, count - 1)
        self.reach[inner] = np.where(passing, reach, 0.0)
        self.jerk_reach[inner] = np.where(passing, jerk_reach, 0.0)
        self.base_speed[inner] = np.where(passing, AXIS_SPEED_FRACTION * np.minimum.reduce([v_axis, v_corner, v_curve]), 0.0)
        self.base_speed = np.minimum(self.base_speed, self._bend_speeds(waypoints, a_max, j_max))

    def _bend_speeds(self, waypoints: np.ndarray, a_max: np.ndarray, j_max: np.ndarray) -> np.ndarray:
        """Per-axis speed caps from how the path bends, θ included: with u_k the change of
        [x, y, z, θ] per metre along segment k, waypoint i asks each axis for an acceleration
        ṡ²·|D_i|, D_i = (u_i − u_{i−1}) / (mean length of its segments), and segment k for a
        jerk ṡ³·|D_{k+1} − D_k| / L_k; both stay within CHANGE_MARGIN of the limits."""
        count = len(waypoints)
        caps = np.full(count, np.inf)
        if count < 3:
            return caps
        lengths = np.where(self.lengths > 1e-12, self.lengths, np.inf)
        slopes = np.diff(waypoints, axis=0) / lengths[:, None]  # u_k
        mean = 0.5 * (lengths[:-1] + lengths[1:])
        bend = np.zeros((count, 4))
        bend[1:-1] = np.diff(slopes, axis=0) / mean[:, None]  # D_i
        with np.errstate(divide="ignore"):
            accel = np.sqrt(CHANGE_MARGIN * a_max / np.abs(bend)).min(axis=1)
            jerk = np.cbrt(CHANGE_MARGIN * j_max * lengths[:, None] / np.abs(np.diff(bend, axis=0))).min(axis=1)
        caps = np.minimum(caps, accel)
        caps[:-1] = np.minimum(caps[:-1], jerk)
        caps[1:] = np.minimum(caps[1:], jerk)
        return caps

    def speeds(self, cap: np.ndarray) -> np.ndarray:
        """The speed profile ṡ at each waypoint under per-waypoint caps, at rest at the ends,
        each speed reachable from its neighbours over the segment between them."""
        speed = np.minimum(self.base_speed, cap)
        count = len(speed)
        for i in range(1, count - 1):
            a, j = CHANGE_MARGIN * self.reach[i], CHANGE_MARGIN * self.jerk_reach[i]
            speed[i] = min(speed[i], reachable_speed(speed[i - 1], self.lengths[i - 1], a, j))
        for i in range(count - 2, 0, -1):
            a, j = CHANGE_MARGIN * self.reach[i], CHANGE_MARGIN * self.jerk_reach[i]
            speed[i] = min(speed[i], reachable_speed(speed[i + 1], self.lengths[i], a, j))
        return speed

    def states(self, speed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Velocities and accelerations (N, 4) for a speed profile; zero where it is at rest.

        The profile gives each segment a duration Δt_k = 2·L_k/(ṡ_k + ṡ_{k+1}); each moving
        waypoint then takes the velocity and acceleration of the smooth interpolant through its
        neighbours at those times (central first and second differences, all four axes). Such
        states are consistent per axis, which ruckig needs: with jerk-limited short segments,
        each axis can only join states within a narrow window of durations.
        """
        count = len(speed)
        velocity = np.zeros((count, 4))
        acceleration = np.zeros((count, 4))
        moving = np.flatnonzero(speed[1:-1] > 0) + 1
        if len(moving) == 0:
            return velocity, acceleration
        durations = self.durations(speed)
        before, after = durations[moving - 1, None], durations[moving, None]
        slope_in = (self.waypoints[moving] - self.waypoints[moving - 1]) / before
        slope_out = (self.waypoints[moving + 1] - self.waypoints[moving]) / after
        v = (self.waypoints[moving + 1] - self.waypoints[moving - 1]) / (before + after)
        over = np.max(np.abs(v) / (SPEED_MARGIN * self.limits.max_velocity), axis=1, keepdims=True)
        scale = np.where(over > 1.0, 1.0 / over, 1.0)
        velocity[moving] = v * scale
        accel = 2 * (slope_out - slope_in) / (before + after) * scale**2
        acceleration[moving] = admissible_acceleration(velocity[moving], accel, self.limits)
        return velocity, acceleration

    def durations(self, speed: np.ndarray) -> np.ndarray:
        """Each segment's duration at the profile's speeds (length over mean speed)."""
        mean = 0.5 * (speed[:-1] + speed[1:])
        with np.errstate(divide="ignore"):
            return np.where(mean > 0, self.lengths / np.where(mean > 0, mean, 1.0), np.inf)


def change_distance(v_from: float, v_to: float, a_max: float, j_max: float) -> float:
    """Distance (m) a jerk-limited speed change from ``v_from`` to ``v_to`` needs when it
    starts and ends at zero acceleration: the mean speed times the change's duration,
    2·√(Δv/j) while the acceleration limit is not reached, Δv/a + a/j once it is."""
    change = abs(v_to - v_from)
    duration = 2 * math.sqrt(change / j_max) if change <= a_max**2 / j_max else change / a_max + a_max / j_max
    return 0.5 * (v_from + v_to) * duration


def reachable_speed(v_from: float, length: float, a_max: float, j_max: float) -> float:
    """The highest speed reachable from ``v_from`` over ``length``: ``change_distance``
    solved for the target speed in closed form. While the acceleration limit is not reached,
    u = √Δv solves the cubic u³ + 2·v₀·u = L·√j (one real root, Cardano); beyond a²/j the
    distance is a quadratic in Δv."""
    if length <= 0 or a_max <= 0 or j_max <= 0:
        return v_from
    q = 0.5 * length * math.sqrt(j_max)
    root = math.sqrt(q * q + (2 * v_from / 3) ** 3)
    change = (math.cbrt(q + root) + math.cbrt(q - root)) ** 2
    if change > a_max**2 / j_max:
        b = a_max / (2 * j_max) + v_from / a_max
        c = v_from * a_max / j_max - length
        change = a_max * (-b + math.sqrt(b * b - 2 * c / a_max))
    return v_from + change


def admissible_acceleration(velocity: np.ndarray, acceleration: np.ndarray, limits: MotionLimits) -> np.ndarray:
    """``acceleration`` scaled down (direction kept) until every axis satisfies
    |a| ≤ min(a_max, √(2·j·(v_max − |v|))), so ruckig can start a segment from this state;
    (4,) states or (n, 4) rows of them."""
    v_max, a_max, j_max = limits.max_velocity, limits.max_acceleration, limits.max_jerk
    bound = SPEED_MARGIN * np.minimum(a_max, np.sqrt(2 * j_max * np.maximum(v_max - np.abs(velocity), 0.0)))
    magnitude = np.abs(acceleration)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratios = np.where(magnitude > 1e-15, bound / magnitude, np.inf)
    return acceleration * np.minimum(1.0, ratios.min(axis=-1, keepdims=True))
