"""The node registry: every node type a tree file may name, with its typed parameters.

Like a BehaviorTree.CPP factory, a type declares its parameters (and their defaults and docs),
its blackboard keys (which a tree may remap), the backend capabilities it needs and how many
children it takes; only registered types can be built, so a tree file can never instantiate
anything else. The built-in types are registered in :mod:`leobt.tree.nodes`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import py_trees

from leobt.backends.base import Capability
from leobt.tree.params import Param

if TYPE_CHECKING:
    from leobt.tree.spec import NodeSpec

KIND_CHILDREN: dict[str, str] = {
    "action": "none",
    "condition": "none",
    "composite": "children",  # a list under `children`
    "decorator": "child",  # one node under `child`
    "loop": "condition+child",  # `condition` and `child`
    "subtree": "file",  # another tree file under `file`
}

Builder = Callable[["NodeSpec", list[py_trees.behaviour.Behaviour]], py_trees.behaviour.Behaviour]


def _no_rules(params: Mapping[str, Any], child_names: list[str]) -> list[str]:
    return []


@dataclass(frozen=True)
class NodeType:
    """A registered node type: what a tree file names and how the builder makes it."""

    name: str
    kind: str
    doc: str
    params: tuple[Param, ...]
    build: Builder | None  # None only for `subtree`, which the loader expands
    keys: tuple[str, ...] = ()  # blackboard keys read or written (absolute, remappable)
    needs: frozenset[Capability] = frozenset()  # the backend capabilities it may need
    narrow: Callable[[Mapping[str, Any]], frozenset[Capability]] | None = None  # those a node's parameters need
    rules: Callable[[Mapping[str, Any], list[str]], list[str]] = _no_rules  # checks across parameters and children
    label: Callable[[Mapping[str, Any]], str] | None = None  # default node name from params
    param_map: dict[str, Param] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.kind not in KIND_CHILDREN:
            raise ValueError(f"node type {self.name}: unknown kind {self.kind!r}")
        object.__setattr__(self, "param_map", {param.name: param for param in self.params})

    @property
    def children(self) -> str:
        return KIND_CHILDREN[self.kind]

    def capabilities(self, params: Mapping[str, Any]) -> frozenset[Capability]:
        """What a node of this type with these parameters needs of the backend."""
        return self.needs if self.narrow is None else self.narrow(params)

    def default_name(self, params: Mapping[str, Any]) -> str:
        return self.label(params) if self.label is not None else self.name


_REGISTRY: dict[str, NodeType] = {}


def register(node_type: NodeType) -> NodeType:
    """Add a node type; names are unique."""
    if node_type.name in _REGISTRY:
        raise ValueError(f"node type {node_type.name!r} is already registered")
    _REGISTRY[node_type.name] = node_type
    return node_type


def registry() -> Mapping[str, NodeType]:
    """Every registered node type by name (the built-in ones are registered on first use)."""
    import leobt.tree.nodes  # noqa: F401  (registers the built-in types)

    return _REGISTRY


def params_by_name() -> dict[str, list[Param]]:
    """Every parameter name used by some node type, with each declaration of it."""
    out: dict[str, list[Param]] = {}
    for node_type in registry().values():
        for param in node_type.params:
            out.setdefault(param.name, []).append(param)
    return out
