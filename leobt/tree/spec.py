"""A loaded tree: every node with its type, checked parameters, file:line and unique path."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any


@dataclass
class NodeSpec:
    """One node of a loaded tree.

    ``path`` is unique in the tree (``pack/rounds/round/cycles/cycle/grasp-tries/plan-and-grasp/grasp/hover-grasp``) and is the name of
    the py_trees node built from it. ``remap`` (leaves) maps each blackboard key the node's type
    uses to the key it really reads or writes. ``subtree`` is set on the root of an included
    file (the file), whose ``name`` is the one given where it was included.
    """

    type: str
    name: str
    params: dict[str, Any]
    file: Path
    line: int
    children: list[NodeSpec] = field(default_factory=list)
    remap: dict[str, str] = field(default_factory=dict)
    subtree: Path | None = None
    explicit_name: bool = False
    path: str = ""

    def walk(self) -> Iterator[NodeSpec]:
        """This node and all its descendants, depth first."""
        yield self
        for child in self.children:
            yield from child.walk()

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}"


@dataclass
class TreeSpec:
    """A parsed and validated tree file with everything it includes."""

    root: NodeSpec
    file: Path
    doc: str
    files: list[Path]

    def walk(self) -> Iterator[NodeSpec]:
        return self.root.walk()

    def traced_types(self) -> Callable[[str], str | None]:
        """The node type at a path a trace names: the node's own, or for the gripper and
        end-effector primitives a movement runs as (traced below its path) the movement's;
        None for a path the tree lacks."""
        types = {node.path: node.type for node in self.walk()}

        def type_at(path: str) -> str | None:
            return types.get(path) or types.get(path.rsplit("/", 1)[0])

        return type_at

    def node(self, path: str) -> NodeSpec:
        """The node with this path (KeyError if none)."""
        for node in self.walk():
            if node.path == path:
                return node
        raise KeyError(path)
