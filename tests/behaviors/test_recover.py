"""The recover composite: an attempt, and after each failure a recovery before the next try."""

from __future__ import annotations

import pytest
from scripted_backend import Outcome, ScriptedBackend
from ticking import run_until_done, tree_from_yaml

from leobt.arms import Arm
from leobt.report.outcome import _failure_reason

TREE = """
root:
  recover:
    name: tries
    attempts: {attempts}
    children:
      - close: {{arm: left, hold: true, name: grasp}}
      - open: {{arm: right, name: recovery}}
"""


def gripper_calls(backend: ScriptedBackend) -> list[tuple[str, str]]:
    return [(arm.value, detail) for method, arm, detail in backend.calls if method == "start_gripper"]


def test_a_failed_try_runs_the_recovery_then_tries_again(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    backend.then(Arm.LEFT, Outcome(fail="the jaws slipped"))
    tree = tree_from_yaml(TREE.format(attempts=3), tmp_path, backend)
    history = run_until_done(tree, backend)
    assert tree.root.status.name == "SUCCESS"
    assert gripper_calls(backend) == [("left", "close"), ("right", "open"), ("left", "close")]
    assert tree.root.feedback_message == "succeeded on try 2 of 3"
    assert any(h["tries/grasp"] == "FAILURE" for h in history)


def test_after_the_last_failed_try_the_reason_is_the_attempts(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    for _ in range(2):
        backend.then(Arm.LEFT, Outcome(fail="the jaws slipped"))
    tree = tree_from_yaml(TREE.format(attempts=2), tmp_path, backend)
    run_until_done(tree, backend)
    assert tree.root.status.name == "FAILURE"
    assert gripper_calls(backend) == [("left", "close"), ("right", "open"), ("left", "close")]  # no recovery after the last
    assert _failure_reason(tree.root) == "tries/grasp: left: the jaws slipped"
    assert tree.root.feedback_message.startswith("failed 2 of 2 tries: grasp: left: the jaws slipped")


def test_a_failed_recovery_fails_the_node_with_its_own_reason(scenario, tmp_path):
    backend = ScriptedBackend(scenario)
    backend.then(Arm.LEFT, Outcome(fail="the jaws slipped"))
    backend.then(Arm.RIGHT, Outcome(fail="protective stop"))
    tree = tree_from_yaml(TREE.format(attempts=3), tmp_path, backend)
    run_until_done(tree, backend)
    assert tree.root.status.name == "FAILURE"
    assert gripper_calls(backend) == [("left", "close"), ("right", "open")]
    assert _failure_reason(tree.root) == "tries/recovery: right: protective stop"


@pytest.mark.parametrize("children", ["[success]", "[success, success, success]"])
def test_recover_needs_exactly_an_attempt_and_a_recovery(tmp_path, children):
    from leobt.tree import load_tree
    from leobt.tree.errors import TreeError

    path = tmp_path / "bad.yaml"
    path.write_text(f"root:\n  recover:\n    children: {children}\n", encoding="utf-8")
    with pytest.raises(TreeError, match="recover needs two children"):
        load_tree(path)


def test_a_new_run_of_the_node_starts_counting_tries_again(scenario, tmp_path):
    """Two runs of a two-try node, each failing once: the second run gets its own two tries."""
    text = """
root:
  repeat:
    times: 2
    child:
      recover:
        name: tries
        attempts: 2
        children:
          - close: {arm: left, hold: true, name: grasp}
          - open: {arm: right, name: recovery}
"""
    backend = ScriptedBackend(scenario)
    tree = tree_from_yaml(text, tmp_path, backend)
    backend.then(Arm.LEFT, Outcome(fail="first run"))
    backend.then(Arm.LEFT, Outcome())
    backend.then(Arm.LEFT, Outcome(fail="second run"))
    run_until_done(tree, backend)
    assert tree.root.status.name == "SUCCESS"
    assert gripper_calls(backend) == [("left", "close"), ("right", "open"), ("left", "close")] * 2
