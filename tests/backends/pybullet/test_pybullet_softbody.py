"""The deformable-body model: Bullet's neo-Hookean parameters, and a grasp-lift-drop that stays sane."""

import numpy as np
import pytest

from leobt.arms import Arm
from leobt.backends.base import CommandState
from leobt.backends.pybullet.softbody import neo_hookean_parameters

from pybullet_scenes import grasp_at, gripper, move, settle


def test_the_stable_neo_hookean_mapping_gives_youngs_modulus_back():
    # For small strains Bullet's stable neo-Hookean model behaves like Lamé (μ', λ') with
    # μ' = 3/4·Mu and λ' = Lambda − 5/6·μ'; E = μ'(3λ' + 2μ')/(λ' + μ').
    mu_b, lambda_b = neo_hookean_parameters(1e6, 0.3)
    mu = 0.75 * mu_b
    lam = lambda_b - 5.0 / 6.0 * mu
    assert mu * (3 * lam + 2 * mu) / (lam + mu) == pytest.approx(1e6)
    assert lam / (2 * (lam + mu)) == pytest.approx(0.3)


def test_a_soft_pillow_is_lifted_and_falls_back(make_backend):
    backend = make_backend("NL-300", object_model="softbody")
    radius = backend.scenario.leo.width_m / 2
    settle(backend, 0.3)
    line = backend.true_centreline()
    assert np.allclose(line[:, 2], radius, atol=0.006)
    middle = line[len(line) // 2]
    assert grasp_at(backend, Arm.RIGHT, middle).state is CommandState.SUCCEEDED
    assert move(backend, Arm.RIGHT, [middle[0], middle[1], 0.2, 0.0]).state is CommandState.SUCCEEDED
    lifted = backend.true_centreline()
    assert lifted[:, 2].min() > 0.2 - 0.05  # the ends droop, the pillow is off the table
    assert gripper(backend, Arm.RIGHT, close=False).state is CommandState.SUCCEEDED
    settle(backend, 1.0)
    assert np.allclose(backend.true_centreline()[:, 2], radius, atol=0.006)
    assert backend.fault() is None
    # The camera sees it.
    backend.capture()
    assert backend.camera_truth().object_mask.sum() > 1000
