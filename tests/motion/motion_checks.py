"""Helpers for the motion tests: limits checked by finite differences of sampled positions."""

from __future__ import annotations

import numpy as np

RATE_HZ = 1000.0


def finite_differences(trajectory, rate_hz: float = RATE_HZ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Velocity, acceleration and jerk (per axis) from sampled positions alone."""
    samples = trajectory.samples(rate_hz)
    times = samples.time
    keep = np.concatenate([[True], np.diff(times) > 0.5 / rate_hz])  # drop the short last step
    times, position = times[keep], samples.position[keep]
    dt = 1.0 / rate_hz
    uniform = np.abs(np.diff(times) - dt) < 1e-9
    position = position[: int(np.argmin(uniform)) + 1] if not uniform.all() else position
    velocity = np.diff(position, axis=0) / dt
    acceleration = np.diff(velocity, axis=0) / dt
    jerk = np.diff(acceleration, axis=0) / dt
    return velocity, acceleration, jerk


def assert_within_limits(trajectory, limits, rate_hz: float = RATE_HZ) -> None:
    """Every finite-difference sample is within the limits (a small tolerance for the
    difference quotients, which average over one step)."""
    velocity, acceleration, jerk = finite_differences(trajectory, rate_hz)
    assert (np.abs(velocity) <= limits.max_velocity * 1.001 + 1e-9).all(), np.abs(velocity).max(axis=0)
    assert (np.abs(acceleration) <= limits.max_acceleration * 1.01 + 1e-6).all(), np.abs(acceleration).max(axis=0)
    assert (np.abs(jerk) <= limits.max_jerk * 1.01 + 1e-3).all(), np.abs(jerk).max(axis=0)
    samples = trajectory.samples(rate_hz)
    assert (np.abs(samples.velocity) <= limits.max_velocity + 1e-9).all()
    assert (np.abs(samples.acceleration) <= limits.max_acceleration + 1e-9).all()
