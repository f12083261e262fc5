"""The horizontal cantilever in PyBullet: the object's statics checked against the elastica.

The soft body: its mesh over L plus one cell, the nodes of that first cell anchored to the world.

The rod: a fixed first segment (the clamp, ending at x = 0) and ``segments`` free segments of
the same length, so the free length is L and the joint at the clamp gets the doubled stiffness
of leobt.backends.sim.rod. Nothing else is in the world: only the springs and gravity act. The
tip droop is read once every segment moves slower than REST_SPEED_M_S.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np
import pybullet as p

from leobt.backends.pybullet.chain import RodChain
from leobt.backends.pybullet.options import PyBulletOptions
from leobt.backends.pybullet.softbody import SoftRod
from leobt.backends.sim.cantilever import CLAMP_HEIGHT_M, CantileverResult
from leobt.backends.sim.rod import GRAVITY_M_S2, RodDiscretization
from leobt.catalog import LEO

REST_SPEED_M_S = 1e-4


def rod_cantilever(leo: LEO, options: PyBulletOptions | None = None, max_time_s: float = 20.0) -> CantileverResult:
    """Let the clamped chain come to rest and measure its tip droop."""
    options = options or PyBulletOptions()
    segments = options.segments
    clamped = replace(leo, length_m=leo.length_m * (segments + 1) / segments)
    rod = RodDiscretization(clamped, segments=segments + 1, inertia_scale=options.inertia_scale)
    dt = min(options.dt, rod.stable_step_s)
    client = p.connect(p.DIRECT)
    try:
        p.setGravity(0.0, 0.0, -GRAVITY_M_S2, physicsClientId=client)
        p.setTimeStep(dt, physicsClientId=client)
        p.setPhysicsEngineParameter(numSolverIterations=options.solver_iterations, physicsClientId=client)
        x = np.linspace(-rod.segment_length_m, leo.length_m, segments + 2)
        nodes = np.column_stack([x, np.zeros_like(x), np.full_like(x, CLAMP_HEIGHT_M)])
        chain = RodChain(client, rod, nodes, linear_damping=options.linear_damping,
                         angular_damping=rod.angular_damping(options.angular_damping), friction=options.friction,
                         fixed_base=True)
        started, simulated = time.perf_counter(), 0.0
        check_every = max(1, round(0.1 / dt))
        while simulated < max_time_s:
            for _ in range(check_every):
                chain.apply_springs()
                p.stepSimulation(physicsClientId=client)
            simulated += check_every * dt
            _, _, linear, _ = chain.segment_states()
            if simulated > 1.0 and np.linalg.norm(linear, axis=1).max() < REST_SPEED_M_S:
                break
        wall = time.perf_counter() - started
        tip = chain.centreline()[-1]
        return CantileverResult(CLAMP_HEIGHT_M - float(tip[2]), simulated, simulated / wall)
    finally:
        p.disconnect(physicsClientId=client)


def softbody_cantilever(leo: LEO, options: PyBulletOptions | None = None, max_time_s: float = 6.0) -> CantileverResult:
    """The deformable body clamped over one cell (its nodes there anchored to the world)."""
    options = options or PyBulletOptions()
    cell = leo.width_m / options.softbody_cells
    total = leo.length_m + cell
    clamped = replace(leo, length_m=total)
    x = np.linspace(-cell, leo.length_m, 50)
    line = np.column_stack([x, np.zeros_like(x), np.full_like(x, CLAMP_HEIGHT_M)])
    dt = options.softbody_dt
    client = p.connect(p.DIRECT)
    try:
        p.resetSimulation(p.RESET_USE_DEFORMABLE_WORLD, physicsClientId=client)
        p.setGravity(0.0, 0.0, -GRAVITY_M_S2, physicsClientId=client)
        p.setTimeStep(dt, physicsClientId=client)
        body = SoftRod(client, clamped, line, cells_across=options.softbody_cells, dt=dt, friction=options.friction)
        for node in np.flatnonzero(body.mesh.nodes[:, 0] <= 1e-9):
            p.createSoftBodyAnchor(body.body, int(node), -1, -1, physicsClientId=client)
        started, simulated, previous = time.perf_counter(), 0.0, np.inf
        check_every = max(1, round(0.1 / dt))
        while simulated < max_time_s:
            for _ in range(check_every):
                p.stepSimulation(physicsClientId=client)
            simulated += check_every * dt
            tip = float(body.centreline()[-1, 2])
            if simulated > 1.0 and abs(tip - previous) < REST_SPEED_M_S * check_every * dt:
                break
            previous = tip
        wall = time.perf_counter() - started
        return CantileverResult(CLAMP_HEIGHT_M - float(body.centreline()[-1, 2]), simulated, simulated / wall)
    finally:
        p.disconnect(physicsClientId=client)
