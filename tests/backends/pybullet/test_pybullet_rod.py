"""The chain itself: one pass of the rod lying on another rests on it (self-collision), a held
bend relaxes, a round rod's contact patch resists rolling."""

import math
from dataclasses import replace

import numpy as np
import pybullet as p
import pytest

from leobt.backends.pybullet.chain import RodChain
from leobt.backends.sim.rod import RodDiscretization
from leobt.backends.sim.relaxation import StressRelaxation
from leobt.catalog import parse_object


def _hairpin(radius: float, leg: float, bend: float, count: int = 400) -> np.ndarray:
    """A leg along the table, a vertical half turn of radius ``bend``, a leg back above it."""
    s = np.linspace(0.0, 2 * leg + math.pi * bend, count)
    points = []
    for t in s:
        if t <= leg:
            points.append([leg - t, 0.0, radius])
        elif t <= leg + math.pi * bend:
            a = (t - leg) / bend
            points.append([-bend * math.sin(a), 0.0, radius + bend - bend * math.cos(a)])
        else:
            points.append([t - leg - math.pi * bend, 0.0, radius + 2 * bend])
    return np.array(points)


def _settled_upper_leg_height(self_collision: bool) -> float:
    # A limp rod (E = 1 kPa): gravity, not its springs, decides where the upper leg goes.
    leo = parse_object("PUF-700")
    leo = replace(leo, material=replace(leo.material, youngs_modulus_pa=1e3))
    rod = RodDiscretization(leo, segments=24)
    radius = rod.radius_m
    client = p.connect(p.DIRECT)
    try:
        p.setGravity(0.0, 0.0, -9.81, physicsClientId=client)
        p.setTimeStep(1 / 480, physicsClientId=client)
        p.setPhysicsEngineParameter(numSolverIterations=50, physicsClientId=client)
        table = p.createCollisionShape(p.GEOM_BOX, halfExtents=[1.0, 1.0, 0.025], physicsClientId=client)
        p.createMultiBody(0.0, table, -1, [0.0, 0.0, -0.025], physicsClientId=client)
        nodes = rod.nodes_from_centreline(_hairpin(radius, 0.3, 2 * radius + 0.005))
        chain = RodChain(client, rod, nodes, linear_damping=10.0, angular_damping=0.001, friction=0.8)
        if not self_collision:
            for i in range(rod.segments):
                for j in range(i + 1, rod.segments):
                    p.setCollisionFilterPair(chain.body, chain.body, chain.segment_links[i], chain.segment_links[j], 0,
                                             physicsClientId=client)
        for _ in range(480):
            chain.apply_springs()
            p.stepSimulation(physicsClientId=client)
        line = chain.centreline()
        return float(np.median(line[-6:, 2])), radius
    finally:
        p.disconnect(physicsClientId=client)


def test_the_upper_pass_rests_on_the_lower_one():
    height, radius = _settled_upper_leg_height(self_collision=True)
    # Square section lying on a square section: centres one width apart, 3r above the table.
    assert abs(height - 3 * radius) < 0.004


def test_without_self_collision_it_would_fall_through():
    # The same scene with the segments' mutual collisions off: the check above can fail.
    height, radius = _settled_upper_leg_height(self_collision=False)
    assert abs(height - radius) < 0.004


def test_a_relaxing_chain_held_bent_loses_the_relaxing_fraction_of_its_bending_torque():
    """PEF's catalog relaxation on the PyBullet chain: the joints held at one bend (set, not
    stepped), the spring torques fall by 1 − f·(1 − e^(−t/τ)) over t of steps."""
    leo = parse_object("PEF-300")
    rod = RodDiscretization(leo, segments=10)
    relaxation = StressRelaxation.of_material(leo.material)
    assert relaxation.active
    client = p.connect(p.DIRECT)
    try:
        straight = np.column_stack([np.linspace(0.0, leo.length_m, 11), np.zeros(11), np.full(11, 0.1)])
        dt = 1.0 / 480
        chain = RodChain(client, rod, straight, linear_damping=10.0, angular_damping=0.001, friction=0.8,
                         relaxation=relaxation, dt=dt)
        bend = np.tile([0.05, -0.12], rod.segments - 1)
        for joint, angle in zip(chain.joints, bend):
            p.resetJointState(chain.body, joint, float(angle), 0.0, physicsClientId=client)
        at_once = chain.bending_torques()
        np.testing.assert_allclose(at_once, -chain.stiffness * bend * (1 - relaxation.fraction * (1 - np.exp(-dt / relaxation.time_s))))
        held_s = 5.0
        for _ in range(int(round(held_s / dt)) - 1):
            torques = chain.bending_torques()
        np.testing.assert_allclose(torques / (-chain.stiffness * bend), relaxation.relaxed_moment_ratio(held_s), rtol=1e-6)
    finally:
        p.disconnect(physicsClientId=client)


def _roll_under_a_spin_torque(rolling_friction_m: float) -> float:
    """A straight PEF-300 on the table, each segment turned about its axis by 4 µN·m for 1 s:
    how far its middle moved sideways (a capsule that rolls moves by r·φ)."""
    leo = parse_object("PEF-300")
    rod = RodDiscretization(leo, segments=10)
    dt = min(rod.stable_step_s, 1 / 480)
    client = p.connect(p.DIRECT)
    try:
        p.setGravity(0.0, 0.0, -9.81, physicsClientId=client)
        p.setTimeStep(dt, physicsClientId=client)
        p.setPhysicsEngineParameter(numSolverIterations=50, physicsClientId=client)
        table = p.createCollisionShape(p.GEOM_BOX, halfExtents=[1.0, 1.0, 0.025], physicsClientId=client)
        floor = p.createMultiBody(0.0, table, -1, [0.0, 0.0, -0.025], physicsClientId=client)
        p.changeDynamics(floor, -1, lateralFriction=0.8, physicsClientId=client)
        nodes = np.column_stack([np.linspace(0.0, leo.length_m, 11), np.zeros(11), np.full(11, rod.radius_m)])
        chain = RodChain(client, rod, nodes, linear_damping=10.0, angular_damping=rod.angular_damping(0.1),
                         friction=0.8, rolling_friction_m=rolling_friction_m)
        for _ in range(int(round(1.0 / dt))):
            chain.apply_springs()
            _, axes, _, _ = chain.segment_states()
            for link, axis in zip(chain.segment_links, axes):
                p.applyExternalTorque(chain.body, link, (4e-6 * axis).tolist(), p.WORLD_FRAME, physicsClientId=client)
            p.stepSimulation(physicsClientId=client)
        return float(abs(np.median(chain.centreline()[:, 1])))
    finally:
        p.disconnect(physicsClientId=client)


def test_a_round_rod_resists_rolling_by_its_contact_patch():
    # Each 30 mm segment weighs 0.55 g: its patch holds 1.5 mm · 0.8 · 5.4 mN ≈ 6.5 µN·m.
    assert _roll_under_a_spin_torque(0.0015) < 0.00002
    assert _roll_under_a_spin_torque(0.0) > 0.0004


def _rod_extent_along_x(spec: str) -> tuple[float, float]:
    """Where the collision surface of a straight chain laid on x from 0 to L begins and ends:
    Bullet's closest distances to a small probe ball 0.1 m beyond either end, on the axis."""
    rod = RodDiscretization(parse_object(spec), segments=20)
    client = p.connect(p.DIRECT)
    try:
        line = np.column_stack([np.linspace(0.0, rod.leo.length_m, 50), np.zeros(50), np.full(50, 0.2)])
        chain = RodChain(client, rod, rod.nodes_from_centreline(line), linear_damping=10.0, angular_damping=0.001,
                         friction=0.8)
        probe_radius, beyond = 0.001, 0.1
        ball = p.createCollisionShape(p.GEOM_SPHERE, radius=probe_radius, physicsClientId=client)
        gaps = []
        for x in (-beyond, rod.leo.length_m + beyond):
            probe = p.createMultiBody(0.0, ball, -1, [x, 0.0, 0.2], physicsClientId=client)
            gaps.append(min(c[8] for c in p.getClosestPoints(chain.body, probe, 2 * beyond, physicsClientId=client)))
        return -beyond + probe_radius + gaps[0], rod.leo.length_m + beyond - probe_radius - gaps[1]
    finally:
        p.disconnect(physicsClientId=client)


def test_the_pillows_capsules_end_at_its_ends():
    """The 98 mm pillow in 30 mm segments: the caps of the end segments' neighbours reached 19 mm
    past the ends, so it collided as a 636 mm object; now its surface spans exactly [0, L], as a
    thinner rod's always did."""
    for spec in ("NL-600", "PEF-600"):
        first, last = _rod_extent_along_x(spec)
        assert first == pytest.approx(0.0, abs=5e-4) and last == pytest.approx(0.6, abs=5e-4), spec
