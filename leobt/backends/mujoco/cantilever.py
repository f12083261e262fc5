"""The horizontal cantilever on MuJoCo: the rod's statics checked against the elastica.

The clamp is a fixed first segment ending at x = 0; ``segments`` free segments of the same
length hang from it, so the free length is L and the joint at the clamp gets the doubled
stiffness of leobt.backends.sim.rod. Contacts are off: only the springs and gravity act.
"""

from __future__ import annotations

import time
import xml.etree.ElementTree as ET
from dataclasses import replace

import mujoco
import numpy as np

from leobt.backends.mujoco.mjcf import add_rod_chain, rod_body
from leobt.backends.mujoco.options import MuJoCoOptions
from leobt.backends.sim.cantilever import CLAMP_HEIGHT_M, CantileverResult
from leobt.backends.sim.rod import GRAVITY_M_S2, RodDiscretization
from leobt.catalog import LEO

REST_SPEED_M_S = 1e-6


def cantilever_xml(leo: LEO, options: MuJoCoOptions) -> tuple[str, RodDiscretization]:
    """MJCF of a cantilever of free length ``leo.length_m`` and the discretization it uses."""
    segments = options.segments
    clamped_leo = replace(leo, length_m=leo.length_m * (segments + 1) / segments)
    rod = RodDiscretization(clamped_leo, segments=segments + 1, inertia_scale=1.0)
    root = ET.Element("mujoco", model=f"cantilever {leo.name}")
    option = ET.SubElement(root, "option", timestep=f"{options.dt:.9g}", integrator=options.integrator,
                           gravity=f"0 0 {-GRAVITY_M_S2}")
    ET.SubElement(option, "flag", contact="disable")
    world = ET.SubElement(root, "worldbody")
    add_rod_chain(world, rod, options, {}, clamped_at=(-rod.segment_length_m, 0.0, CLAMP_HEIGHT_M))
    return ET.tostring(root, encoding="unicode"), rod


def cantilever(leo: LEO, options: MuJoCoOptions | None = None, max_time_s: float = 30.0) -> CantileverResult:
    """Let the cantilever come to rest (all speeds below 1 µm/s) and measure its tip droop."""
    options = options or MuJoCoOptions()
    xml, rod = cantilever_xml(leo, options)
    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    tip_body = model.body(rod_body(rod.segments - 1)).id
    started = time.perf_counter()
    check_every = max(1, round(0.1 / options.dt))
    while data.time < max_time_s:
        mujoco.mj_step(model, data, nstep=check_every)
        if np.abs(data.qvel).max() * rod.leo.length_m < REST_SPEED_M_S:
            break
    wall = time.perf_counter() - started
    tip = data.xpos[tip_body] + data.xmat[tip_body].reshape(3, 3)[:, 0] * rod.segment_length_m
    return CantileverResult(droop_m=CLAMP_HEIGHT_M - float(tip[2]), settle_s=float(data.time), real_time_factor=data.time / wall)
