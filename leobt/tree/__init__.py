"""Behavior trees as YAML: load and check a tree file, build it for py_trees, draw it.

``load_tree(path) -> TreeSpec`` (validated, every node with file:line and a unique path),
``build_tree(spec) -> py_trees.trees.BehaviourTree`` (no I/O), ``required_capabilities`` and
``check_capabilities`` against a backend. The format is documented in docs/trees.md.
"""

from leobt.tree.builder import CapabilityError, build_tree, check_capabilities, required_capabilities
from leobt.tree.errors import Problem, TreeError
from leobt.tree.loader import load_tree
from leobt.tree.spec import NodeSpec, TreeSpec

__all__ = [
    "CapabilityError",
    "NodeSpec",
    "Problem",
    "TreeError",
    "TreeSpec",
    "build_tree",
    "check_capabilities",
    "load_tree",
    "required_capabilities",
]
