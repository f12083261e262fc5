"""The rod's stress relaxation on MuJoCo, run for real: a held bend's spring moment falls as the
standard linear solid says, and a rod held bent for a while keeps a set when let go."""

from __future__ import annotations

from dataclasses import replace

import mujoco
import numpy as np
import pytest
from mujoco_scenes import grip, move, off_clamped_line, short_scenario, swing
from test_mujoco_commands import grasp

from leobt.arms import Arm
from leobt.backends.base import CommandState
from leobt.backends.mujoco.backend import MuJoCoBackend
from leobt.scenario import Scenario


def relaxing(fraction: float, time_s: float = 10.0) -> Scenario:
    """The short scene with its PEF rod relaxing a ``fraction`` of its bending stiffness over ``time_s``."""
    scenario = short_scenario()
    material = replace(scenario.leo.material, relaxing_fraction=fraction, relaxation_time_s=time_s)
    return replace(scenario, leo=replace(scenario.leo, material=material))


def test_a_bend_held_still_loses_the_relaxing_fraction_of_its_spring_moment():
    sim = MuJoCoBackend(relaxing(0.6, 2.0))
    try:
        chain, model, data = sim._chain, sim.model, sim.data
        arc = np.linspace(0.0, np.pi / 2, chain.segments + 1)
        radius = chain.segments * chain.segment_length_m / (np.pi / 2)
        chain.place(model, data, np.column_stack([radius * np.sin(arc), radius * (1 - np.cos(arc)), np.full_like(arc, 0.02)]))
        dofs = chain.dof_addresses[1:, None] + np.arange(3)

        def spring_moment() -> float:
            mujoco.mj_forward(model, data)
            return float(np.linalg.norm(data.qfrc_spring[dofs], axis=1).mean())

        at_once = spring_moment()
        assert at_once == pytest.approx(sim.rod.joint_stiffness_nm_per_rad * (np.pi / 2) / chain.segments, rel=0.02)
        bends = chain.bends(data)
        for _ in range(int(round(4.0 / sim.control_period_s))):  # held for 4 s = 2τ
            chain.set_spring_rests(model, sim._relaxing.advance(bends, sim.control_period_s))
        assert spring_moment() / at_once == pytest.approx(sim._relaxing.relaxation.relaxed_moment_ratio(4.0), rel=0.01)
    finally:
        sim.close()


def _set_after_a_held_bend(scenario: Scenario) -> tuple[float, float]:
    """Clamp the rod with the left gripper, bend it 20° with the right, hold it 3 s, let go and
    lift away: how far its first end stands off the clamped line, bent and 1 s after the release."""
    sim = MuJoCoBackend(scenario)
    try:
        grasp(sim, Arm.LEFT, 0.55)
        clamp = sim.pose(Arm.LEFT).position
        grasp(sim, Arm.RIGHT, 0.05)
        assert swing(sim, Arm.RIGHT, clamp[:2], -0.35).state is CommandState.SUCCEEDED
        bent = off_clamped_line(sim, Arm.LEFT)
        for _ in range(int(round(3.0 / sim.control_period_s))):
            sim.step()
        assert grip(sim, Arm.RIGHT, False).state is CommandState.SUCCEEDED
        assert move(sim, Arm.RIGHT, [*(sim.pose(Arm.RIGHT).position + [0.0, 0.0, 0.08]), 0.0]).state is CommandState.SUCCEEDED
        for _ in range(int(round(1.0 / sim.control_period_s))):
            sim.step()
        assert sim.fault() is None
        return bent, off_clamped_line(sim, Arm.LEFT)
    finally:
        sim.close()


def test_a_relaxing_rod_held_bent_keeps_a_set_where_an_elastic_one_springs_straight():
    bent, elastic = _set_after_a_held_bend(relaxing(0.0))
    assert bent > 0.03 and elastic < 0.2 * bent
    bent, kept = _set_after_a_held_bend(relaxing(0.8, 1.0))
    assert kept > 0.4 * bent
