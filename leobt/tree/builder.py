"""``build_tree(spec)``: a py_trees BehaviourTree from a loaded TreeSpec, without any I/O.

Each py_trees node is named by its node's name, so a node's path (its ancestors' names joined
by '/') is the spec's path. Nodes get the backend later, in ``tree.setup(context=...)``.
"""

from __future__ import annotations

import py_trees

from leobt.backends.base import Capability
from leobt.errors import LeobtError
from leobt.tree.registry import registry
from leobt.tree.spec import NodeSpec, TreeSpec


class CapabilityError(LeobtError):
    """A tree needs something the chosen backend cannot do."""


def build_node(spec: NodeSpec) -> py_trees.behaviour.Behaviour:
    """The py_trees behaviour (with its subtree) for one node."""
    children = [build_node(child) for child in spec.children]
    node_type = registry()[spec.type]
    assert node_type.build is not None, "subtrees are expanded by the loader"
    return node_type.build(spec, children)


def build_tree(spec: TreeSpec) -> py_trees.trees.BehaviourTree:
    """The whole tree, ready for ``setup(context=RunContext(...))`` and ``tick()``."""
    return py_trees.trees.BehaviourTree(root=build_node(spec.root))


def node_capabilities(spec: NodeSpec) -> frozenset[Capability]:
    """What one node (not its children) needs of the backend."""
    return registry()[spec.type].capabilities(spec.params)


def required_capabilities(spec: TreeSpec) -> set[Capability]:
    """Everything the tree needs of the backend."""
    return {capability for node in spec.walk() for capability in node_capabilities(node)}


def check_capabilities(spec: TreeSpec, capabilities: frozenset[Capability] | set[Capability], backend: str = "the backend") -> None:
    """Refuse a tree before it runs if a node needs what the backend lacks (names them all)."""
    missing = []
    for node in spec.walk():
        lacking = sorted(capability.value for capability in node_capabilities(node) - set(capabilities))
        if lacking:
            missing.append(f"{node.where}: node {node.path} ({node.type}) needs {', '.join(lacking)}, which {backend} lacks")
    if missing:
        raise CapabilityError("\n".join(missing))
