"""The L515 noise model: noise growing with the range (a time-of-flight camera), seeded, with dropout to 0."""

import numpy as np
import pytest

from leobt.backends.sim.depth_noise import NO_RETURN, noisy_depth


def test_noise_grows_in_proportion_to_depth():
    depth = np.concatenate([np.full((200, 200), 0.5), np.full((200, 200), 1.0), np.full((200, 200), 1.6)])
    measured = noisy_depth(depth, np.random.default_rng(1), noise_m=0.001, dropout=0.0)
    assert np.std(measured[:200] - 0.5) == pytest.approx(0.0005, rel=0.05)
    assert np.std(measured[200:400] - 1.0) == pytest.approx(0.001, rel=0.05)
    assert np.std(measured[400:] - 1.6) == pytest.approx(0.0016, rel=0.05)


def test_dropout_share_and_seeding():
    depth = np.full((300, 300), 1.0)
    first = noisy_depth(depth, np.random.default_rng(3), noise_m=0.001, dropout=0.05)
    again = noisy_depth(depth, np.random.default_rng(3), noise_m=0.001, dropout=0.05)
    assert np.array_equal(first, again)
    assert np.mean(first == NO_RETURN) == pytest.approx(0.05, abs=0.005)


def test_pixels_without_depth_stay_without_depth():
    depth = np.zeros((10, 10))
    assert np.all(noisy_depth(depth, np.random.default_rng(0), 0.001, 0.0) == NO_RETURN)
