"""The standard linear solid of leobt.backends.sim.relaxation: a held bend's rest creeps, a
released one recovers, and bad parameters are refused."""

from __future__ import annotations

import math

import numpy as np
import pytest

from leobt.backends.sim.relaxation import RelaxingRests, StressRelaxation


def test_a_held_bend_relaxes_the_moment_by_the_fraction_over_the_time_constant():
    relaxation = StressRelaxation(fraction=0.6, time_s=10.0)
    rests = RelaxingRests(relaxation, joints=3, dimensions=3)
    bend = np.array([[0.0, 0.0, 0.3], [0.0, 0.2, 0.0], [0.1, 0.0, 0.0]])
    for _ in range(300):  # 10 s held in 1/30 s steps
        spring_rest = rests.advance(bend, 1.0 / 30)
    moment_ratio = np.linalg.norm(bend - spring_rest, axis=1) / np.linalg.norm(bend, axis=1)
    assert moment_ratio == pytest.approx(relaxation.relaxed_moment_ratio(10.0), rel=1e-9)
    assert relaxation.relaxed_moment_ratio(10.0) == pytest.approx(1 - 0.6 * (1 - math.exp(-1)))
    for _ in range(3000):  # held for 100 s more: only the equilibrium branch pushes back
        spring_rest = rests.advance(bend, 1.0 / 30)
    assert np.linalg.norm(bend - spring_rest, axis=1) / np.linalg.norm(bend, axis=1) == pytest.approx(0.4, abs=1e-4)


def test_a_released_bend_recovers_its_rest_over_the_time_constant():
    rests = RelaxingRests(StressRelaxation(fraction=0.5, time_s=2.0), joints=1, dimensions=2)
    for _ in range(100):
        rests.advance(np.array([[0.4, 0.0]]), 0.1)
    set_after_hold = rests.advance(np.array([[0.4, 0.0]]), 0.0)[0, 0]
    assert set_after_hold == pytest.approx(0.5 * 0.4 * (1 - math.exp(-5.0)), rel=1e-9)
    for _ in range(20):  # 2 s straight: the set falls by 1/e
        recovering = rests.advance(np.zeros((1, 2)), 0.1)
    assert recovering[0, 0] == pytest.approx(set_after_hold * math.exp(-1), rel=1e-9)


@pytest.mark.parametrize(("fraction", "time_s"), [(1.0, 10.0), (-0.1, 10.0), (0.5, 0.0), (0.5, math.nan)])
def test_a_fraction_outside_0_to_1_or_a_time_that_is_not_positive_is_refused(fraction, time_s):
    with pytest.raises(ValueError):
        StressRelaxation(fraction, time_s)
