"""The cantilever reference: the elastica meets the small-droop formula where droops are small."""

import pytest

from leobt.backends.sim.elastica import elastica_droop_m, elastica_m, small_droop_m
from leobt.catalog import parse_object


def test_small_droops_agree_with_the_linear_formula():
    leo = parse_object("PEF-300")
    assert elastica_droop_m(leo, 0.3) == pytest.approx(small_droop_m(leo, 0.3), rel=1e-3)


def test_large_droops_fall_short_of_the_linear_formula():
    leo = parse_object("PEF-972")
    # The linear formula ignores that the drooping rod's weight acts on a shorter lever arm.
    assert elastica_droop_m(leo, 0.972) < 0.98 * small_droop_m(leo, 0.972)


def test_the_elastica_keeps_the_rod_length():
    line = elastica_m(parse_object("NL-600"), 0.6)
    import numpy as np

    assert np.sum(np.linalg.norm(np.diff(line, axis=0), axis=1)) == pytest.approx(0.6, rel=1e-4)
