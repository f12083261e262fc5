"""The fixture every MuJoCo test starts from: the short scene of mujoco_scenes."""

from __future__ import annotations

import pytest
from mujoco_scenes import short_scenario

from leobt.backends.mujoco.backend import MuJoCoBackend


@pytest.fixture
def backend(request):
    """The short scene; a test parametrized indirectly gives its mujoco options (a dict)."""
    sim = MuJoCoBackend(short_scenario(engine={"mujoco": getattr(request, "param", {})}))
    yield sim
    sim.close()
