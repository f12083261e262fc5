"""The horizontal cantilever under its own weight: what a simulated rod's droop is checked against.

A rod of length L clamped horizontally at s = 0, weight w = ρ·g·A per length. Small droop:
the tip falls w·L⁴ / (8·E·I). Any droop: the elastica, with θ(s) the slope angle (downwards
positive), E·I·θ'' = −w·(L − s)·cos θ, θ(0) = 0 and θ'(L) = 0 (no moment at the free end),
solved with scipy's solve_bvp; the tip deflection is ∫ sin θ ds.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_bvp

from leobt.backends.sim.rod import GRAVITY_M_S2
from leobt.catalog import LEO


def weight_per_length(leo: LEO) -> float:
    """w = ρ·g·A (N/m)."""
    return leo.material.density_kg_m3 * GRAVITY_M_S2 * leo.section.area_m2


def small_droop_m(leo: LEO, free_length_m: float) -> float:
    """Tip deflection of the linear (small-droop) cantilever: w·L⁴ / (8·E·I)."""
    return weight_per_length(leo) * free_length_m**4 / (8 * leo.bending_stiffness_nm2)


def elastica_m(leo: LEO, free_length_m: float) -> np.ndarray:
    """(M, 2) centre line [horizontal, downward deflection] of the elastica, clamp to tip."""
    w_over_ei = weight_per_length(leo) / leo.bending_stiffness_nm2
    length = free_length_m

    def rates(s: np.ndarray, state: np.ndarray) -> np.ndarray:
        theta, curvature = state[0], state[1]
        return np.vstack([curvature, -w_over_ei * (length - s) * np.cos(theta), np.cos(theta), np.sin(theta)])

    def boundary(at_clamp: np.ndarray, at_tip: np.ndarray) -> np.ndarray:
        return np.array([at_clamp[0], at_tip[1], at_clamp[2], at_clamp[3]])

    s = np.linspace(0.0, length, 200)
    guess = np.zeros((4, s.size))
    guess[2] = s
    solution = solve_bvp(rates, boundary, s, guess, tol=1e-8, max_nodes=100_000)
    if not solution.success:
        raise RuntimeError(f"the elastica did not converge for {leo.name}: {solution.message}")
    return solution.sol(s)[2:].T


def elastica_droop_m(leo: LEO, free_length_m: float) -> float:
    """Tip deflection of the elastica (any droop)."""
    return float(elastica_m(leo, free_length_m)[-1, 1])
