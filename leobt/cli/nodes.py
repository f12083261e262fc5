"""``leobt nodes [--json | --schema]``: every node type a tree file may use, with its parameters."""

from __future__ import annotations

import argparse
import json
from typing import Any

from leobt.tree.params import REQUIRED
from leobt.tree.registry import NodeType, registry
from leobt.tree.schema import tree_schema

HELP = "list the node types of tree files with their parameters (or as JSON, or a JSON Schema)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    output = parser.add_mutually_exclusive_group()
    output.add_argument("--json", action="store_true", help="one JSON object per node type, in a list")
    output.add_argument("--schema", action="store_true", help="the JSON Schema of tree files, for editors")


def node_record(node_type: NodeType) -> dict[str, Any]:
    """A node type as plain data: what `--json` prints."""
    return {
        "type": node_type.name,
        "kind": node_type.kind,
        "doc": node_type.doc,
        "children": node_type.children,
        "params": [
            {
                "name": param.name,
                "type": param.kind,
                "describe": param.describe(),
                "required": param.required,
                "default": None if param.default is REQUIRED else param.default,
                "choices": list(param.choices),
                "minimum": param.minimum,
                "maximum": param.maximum,
                "unit": param.unit,
                "doc": param.doc,
            }
            for param in node_type.params
        ],
        "keys": list(node_type.keys),
        "capabilities": sorted(capability.value for capability in node_type.needs),
    }


def format_text(node_type: NodeType) -> str:
    """A node type for a person: a header line, then one line per parameter."""
    needs = ", ".join(sorted(capability.value for capability in node_type.needs))
    lines = [f"{node_type.name} ({node_type.kind}{'; needs ' + needs if needs else ''}): {node_type.doc}"]
    for param in node_type.params:
        default = "required" if param.required else f"default {param.default!r}"
        lines.append(f"    {param.name}: {param.describe()}, {default}: {param.doc}")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    types = [registry()[name] for name in sorted(registry())]
    if args.schema:
        print(json.dumps(tree_schema(), indent=2, ensure_ascii=False))
    elif args.json:
        print(json.dumps([node_record(node_type) for node_type in types], indent=2, ensure_ascii=False))
    else:
        print("\n".join(format_text(node_type) for node_type in types))
    return 0
