"""Fixtures for ticking behavior trees against the ScriptedBackend."""

from __future__ import annotations

import py_trees
import pytest

from leobt.catalog import parse_box, parse_object
from leobt.scenario import Scenario


@pytest.fixture(autouse=True)
def clean_blackboard():
    """Each test starts with an empty blackboard (py_trees keeps one per process)."""
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()


@pytest.fixture
def scenario() -> Scenario:
    """The paper's representative case: PEF-972 (d_O = 38 mm) in the 270x207x80 box."""
    return Scenario(leo=parse_object("PEF-972"), box=parse_box("270x207x80"))
