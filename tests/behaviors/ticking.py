"""Helpers to build a tree from YAML text and tick it in lockstep with the ScriptedBackend."""

from __future__ import annotations

from pathlib import Path

import py_trees

from leobt.behaviors.context import RunContext
from leobt.tree import build_tree, load_tree


def tree_from_yaml(text: str, directory: Path, backend, name: str = "test.yaml", perception_config=None) -> py_trees.trees.BehaviourTree:
    """Write ``text`` as a tree file in ``directory``, load, build and set it up on ``backend``
    (its looks perceive with ``perception_config``, None: the defaults)."""
    path = directory / name
    path.write_text(text, encoding="utf-8")
    tree = build_tree(load_tree(path))
    tree.setup(context=RunContext(backend=backend, scenario=backend.scenario, perception_config=perception_config))
    return tree


def statuses(tree: py_trees.trees.BehaviourTree) -> dict[str, str]:
    """Every node's status by path (ancestors' names joined by '/')."""
    out = {}
    for node in tree.root.iterate():
        names, walker = [], node
        while walker is not None:
            names.append(walker.name)
            walker = walker.parent
        out["/".join(reversed(names))] = node.status.name
    return out


def run_ticks(tree: py_trees.trees.BehaviourTree, backend, count: int) -> list[dict[str, str]]:
    """Tick then step the backend ``count`` times; the statuses after each tick."""
    history = []
    for _ in range(count):
        tree.tick()
        history.append(statuses(tree))
        backend.step()
    return history


def run_until_done(tree: py_trees.trees.BehaviourTree, backend, limit: int = 5000) -> list[dict[str, str]]:
    """Tick until the root is no longer RUNNING; the statuses after each tick."""
    history = []
    for _ in range(limit):
        tree.tick()
        history.append(statuses(tree))
        if tree.root.status != py_trees.common.Status.RUNNING:
            return history
        backend.step()
    raise AssertionError(f"the tree still runs after {limit} ticks")
