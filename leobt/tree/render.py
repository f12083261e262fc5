"""Drawing a tree: a Graphviz diagram (pydot) or a unicode outline, from the spec alone.

Nothing here needs a backend or a simulator. Subtrees (included files) are drawn as clusters
labelled with their file, or collapsed into one node each. ``statuses`` (node path → status
name) colours the nodes, so a run's trace can be drawn at any tick.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pydot

from leobt.errors import LeobtError
from leobt.tree.registry import registry
from leobt.tree.spec import NodeSpec, TreeSpec

STATUS_COLOURS = {"SUCCESS": "#9be39b", "FAILURE": "#f2918c", "RUNNING": "#ffd866", "INVALID": "#f4f4f4"}
FORMATS = ("svg", "png", "dot")
_SYMBOLS = {"sequence": "→", "selector": "?", "parallel": "⇉", "loop_until": "↻"}
_ROLES = {"active": "r", "assistant": "r̄", "left": "Left", "right": "Right"}
_POINTS = {"grasp": "p^G", "place": "p^L", "fix": "p^F", "press": "p^P"}


class RenderError(LeobtError):
    """A diagram that cannot be written (an unknown format, Graphviz missing)."""


def movement_notation(params: dict[str, Any]) -> str:
    """The paper's m(R, G, A) for a movement, e.g. ``m(r, Open, Hover→p^G)``."""
    action = params["primitive"].capitalize()
    if params.get("target"):
        action += f"→{_POINTS[params['target']]}"
    return f"m({_ROLES[params['arm']]}, {params['gripper'].capitalize()}, {action})"


def changed_params(node: NodeSpec) -> dict[str, Any]:
    """The node's parameters whose values differ from its type's defaults."""
    declared = registry()[node.type].param_map
    return {key: value for key, value in node.params.items() if declared[key].default != value}


def describe(node: NodeSpec) -> str:
    """One line on what the node does, beyond its name."""
    if node.type == "movement":
        return movement_notation(node.params)
    words = [] if node.type == node.name else [node.type]
    words += [f"{key}={value}" for key, value in changed_params(node).items()]
    return " ".join(words)


def _label(node: NodeSpec, collapsed: bool) -> str:
    symbol = _SYMBOLS.get(node.type)
    title = f"{symbol} {node.name}" if symbol else node.name
    lines = [title]
    detail = describe(node)
    if detail:
        lines.append(detail)
    if node.subtree is not None and collapsed:
        lines.append(f"({node.subtree.name})")
    return "\n".join(lines)


def _shape(node: NodeSpec, collapsed: bool) -> dict[str, str]:
    kind = registry()[node.type].kind
    if node.subtree is not None and collapsed:
        return {"shape": "folder"}
    if kind in ("composite", "loop"):
        return {"shape": "box"}
    if kind == "decorator":
        return {"shape": "hexagon"}
    if kind == "condition":
        return {"shape": "ellipse"}
    return {"shape": "box", "style": "rounded,filled"}


def to_dot(spec: TreeSpec, collapse: bool = False, statuses: dict[str, str] | None = None) -> pydot.Dot:
    """The tree as a pydot graph, top-down."""
    graph = pydot.Dot(graph_type="digraph", rankdir="TB", fontname="Helvetica", nodesep="0.25", ranksep="0.45")
    graph.set_node_defaults(fontname="Helvetica", fontsize="11", style="filled", fillcolor="white")
    graph.set_edge_defaults(arrowsize="0.6")
    ids: dict[int, str] = {}

    def add(node: NodeSpec, container: pydot.Graph, parent: str | None, edge_label: str) -> None:
        collapsed = collapse and node.subtree is not None
        node_id = f"n{len(ids)}"
        ids[id(node)] = node_id
        attributes = _shape(node, collapsed)
        style = attributes.pop("style", "filled")
        colour = STATUS_COLOURS.get((statuses or {}).get(node.path, ""), "white")
        target = container
        if node.subtree is not None and not collapsed:
            target = pydot.Cluster(f"cluster_{node_id}", label=node.subtree.name, style="dashed", color="#7a7a7a", fontsize="10")
            container.add_subgraph(target)
        target.add_node(pydot.Node(node_id, label=_label(node, collapsed), style=style, fillcolor=colour, **attributes))
        if parent is not None:
            graph.add_edge(pydot.Edge(parent, node_id, **({"label": edge_label, "fontsize": "9"} if edge_label else {})))
        if collapsed:
            return
        labels = ("until", "do") if node.type == "loop_until" else ("",) * len(node.children)
        for child, label in zip(node.children, labels):
            add(child, target, node_id, label)

    add(spec.root, graph, None, "")
    return graph


def write_diagram(spec: TreeSpec, output: Path, collapse: bool = False, statuses: dict[str, str] | None = None) -> None:
    """Write an .svg, .png or .dot file (the format from the suffix)."""
    fmt = output.suffix.lstrip(".").lower()
    if fmt not in FORMATS:
        raise RenderError(f"cannot write {output}: the suffix must be one of {', '.join('.' + f for f in FORMATS)}")
    graph = to_dot(spec, collapse, statuses)
    if fmt == "dot":
        output.write_text(graph.to_string(), encoding="utf-8")
        return
    try:
        graph.write(str(output), format=fmt)
    except FileNotFoundError:
        raise RenderError("Graphviz's `dot` program is not installed (Debian: apt-get install graphviz)") from None


def to_ascii(spec: TreeSpec, collapse: bool = False, statuses: dict[str, str] | None = None) -> str:
    """A unicode outline: one line per node with its type, changed parameters and status."""
    lines: list[str] = []

    def add(node: NodeSpec, prefix: str, branch: str, last: bool) -> None:
        collapsed = collapse and node.subtree is not None
        symbol = _SYMBOLS.get(node.type)
        text = f"{symbol} {node.name}" if symbol else node.name
        detail = describe(node)
        if detail:
            text += f"  [{detail}]"
        if node.subtree is not None:
            text += f"  ({node.subtree.name}{', collapsed' if collapsed else ''})"
        status = (statuses or {}).get(node.path)
        if status:
            text += f"  {status}"
        lines.append(prefix + branch + text)
        if collapsed:
            return
        inner = prefix + ("" if not branch else ("    " if last else "│   "))
        for index, child in enumerate(node.children):
            final = index == len(node.children) - 1
            add(child, inner, "└── " if final else "├── ", final)

    add(spec.root, "", "", True)
    return "\n".join(lines)
