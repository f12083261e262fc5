"""Fixtures for the ur_rtde backend tests: the paper's cell, a calibration file, test doubles."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import yaml

from leobt.arms import Arm
from leobt.backends.ur_rtde.backend import URRTDEBackend
from leobt.backends.ur_rtde.calibration import load_calibration
from leobt.backends.ur_rtde.poses import pose4_to_tcp
from leobt.catalog import parse_box, parse_object
from leobt.perception.frame import DepthFrame
from leobt.scenario import Scenario

from ur_test_doubles import FakeCell

EXAMPLE = Path(__file__).resolve().parents[3] / "docs" / "examples" / "calibration.yaml"


@pytest.fixture
def scenario() -> Scenario:
    return Scenario(parse_object("PEF-972"), parse_box("270x207x80"))


@pytest.fixture
def write_calibration(tmp_path):
    """Write the example calibration with some keys changed: ``{"motion": {"mode": "path"}}``."""

    def write(changes: dict | None = None) -> Path:
        data = yaml.safe_load(EXAMPLE.read_text())
        for section, values in (changes or {}).items():
            if isinstance(values, dict) and isinstance(data.get(section), dict):
                data[section].update(values)
            else:
                data[section] = values
        path = tmp_path / "calibration.yaml"
        path.write_text(yaml.safe_dump(data))
        return path

    return write


class FakeCamera:
    """Test double of the RealSense: a flat table seen from 1.1 m."""

    def capture(self) -> DepthFrame:
        K = np.array([[50.0, 0.0, 32.0], [0.0, 50.0, 24.0], [0.0, 0.0, 1.0]])
        T = np.eye(4)
        T[:3, :3] = np.diag([1.0, -1.0, -1.0])
        T[2, 3] = 1.1
        return DepthFrame(np.full((48, 64), 1.1), K, T)

    def close(self) -> None:
        """Nothing to close."""


@pytest.fixture
def real_backend(scenario, write_calibration):
    """A URRTDEBackend on test doubles; ``make(changes)`` returns (backend, fake cell)."""
    made = []

    def make(changes: dict | None = None, path_cycles: int = 3):
        changes = dict(changes or {})
        arms = yaml.safe_load(EXAMPLE.read_text())["arms"]
        for arm in arms.values():
            arm["gripper"] = {"type": "digital_output", "output": 2, "actuation_time_s": 0.01}
        changes.setdefault("arms", arms)
        path = write_calibration(changes)
        cell = load_calibration(path)
        start = {arm: pose4_to_tcp(cell.arms[arm].home, cell.arms[arm].T_box_base) for arm in Arm}
        fakes = FakeCell(start, path_cycles)
        backend = URRTDEBackend(scenario, calibration=path, connect=fakes, camera=FakeCamera())
        made.append(backend)
        return backend, fakes

    yield make
    for backend in made:
        backend.close()
