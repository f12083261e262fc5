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
from leobt.scenario import Scenario

from ur_test_doubles import EXAMPLE, FakeCamera, FakeCell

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
