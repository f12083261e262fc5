"""Whether the packed Spiral is a resting shape of a simulated rod: laid on it, does it stay?

The paper's packed objects lie on their template (similarity ≈ d_O/2, its table of results).
A simulator in which the same rod, laid exactly on the template inside the box and let go,
springs out of the box cannot show the method working however well the planner does; this
measures how far it moves and whether it stays in the box (``bench/fidelity.py`` prints it).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from leobt.backends.registry import create_backend
from leobt.catalog import LEO, Box
from leobt.geometry.template import spiral_template
from leobt.scenario import Scenario, StartSpec

SAMPLES_PER_SEGMENT = 10
"""Centre-line points per segment compared with the template (its points are ~6 mm apart)."""


@dataclass(frozen=True)
class TemplateRest:
    """How a rod laid on its template ended after ``simulated_s``: its centre line's mean and
    largest distance (m) from the template, its highest point (``top_m``), how far it left the
    box (past the inner walls or above the rim), and the fault that stopped it, if any."""

    simulated_s: float
    mean_m: float
    max_m: float
    top_m: float
    outside_m: float
    fault: str


def template_scenario(leo: LEO, box: Box, engine: str, options: dict[str, object] | None = None) -> Scenario:
    """The cell with the object's start exactly on its Spiral (no jitter), inside the box."""
    template = spiral_template(box, leo)
    start = StartSpec(shape="points", points_m=tuple(map(tuple, template.points[:, :2])), jitter_m=0.0, jitter_rad=0.0)
    return Scenario(leo=leo, box=box, start=start, engine={engine: dict(options or {})})


def rest_on_template(
    engine: str, leo: LEO, box: Box, at_s: Sequence[float], options: dict[str, object] | None = None
) -> list[TemplateRest]:
    """Lay the object on its template in ``engine``'s backend and let it go; where its centre
    line is at each of the times ``at_s``, in their order (a fault ends the stepping: later
    times see the state it stopped in)."""
    if list(at_s) != sorted(at_s):
        raise ValueError(f"the times to measure at must not decrease, got {list(at_s)}")
    scenario = template_scenario(leo, box, engine, options)
    template = spiral_template(box, leo).points
    backend = create_backend(engine, scenario)
    rests = []
    try:
        for seconds in at_s:
            while backend.time() < seconds and backend.fault() is None:
                backend.step()
            rests.append(measure_on_template(backend.true_centreline(), template, box, backend.time(), backend.fault()))
    finally:
        backend.close()
    return rests


def measure_on_template(nodes: np.ndarray, template_points: np.ndarray, box: Box, time_s: float, fault: object) -> TemplateRest:
    """Where the centre line through ``nodes`` lies against the template (its points (M, 3)),
    at ``time_s``, with the fault that stopped the stepping, if any."""
    line = np.concatenate([np.linspace(a, b, SAMPLES_PER_SEGMENT, endpoint=False) for a, b in zip(nodes[:-1], nodes[1:])]
                          + [nodes[-1:]])
    distance = cKDTree(template_points).query(line)[0]
    return TemplateRest(simulated_s=time_s, mean_m=float(distance.mean()), max_m=float(distance.max()),
                        top_m=float(line[:, 2].max()), outside_m=box.outside_m(line),
                        fault=str(fault) if fault is not None else "")
