"""The run tests reuse the behaviors' ScriptedBackend and its synthetic frames."""

import sys
from pathlib import Path

import py_trees
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "behaviors"))


@pytest.fixture(autouse=True)
def clean_blackboard():
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()
