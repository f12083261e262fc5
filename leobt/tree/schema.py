"""A JSON Schema of tree files, generated from the node registry, for editors to check and
complete them (``leobt nodes --schema``). It checks structure, types and parameter values;
what needs the whole tree (include cycles, remapped keys, cross-parameter rules) is the
loader's job."""

from __future__ import annotations

from typing import Any

from leobt.tree.params import Param
from leobt.tree.registry import NodeType, params_by_name, registry

SCHEMA_ID = "https://leobt.invalid/schema/tree.json"
_KEY_PATTERN = r"^/[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$"


def param_schema(param: Param) -> dict[str, Any]:
    """The JSON Schema of one parameter's values."""
    if param.kind == "choice":
        out: dict[str, Any] = {"enum": list(param.choices)}
    elif param.kind == "names":
        out = {"type": "array", "items": {"type": "string", "minLength": 1}}
    else:
        out = {"type": {"number": "number", "integer": "integer", "boolean": "boolean", "string": "string"}[param.kind]}
        if param.kind == "string":
            out["minLength"] = 1
        if param.minimum is not None:
            out["exclusiveMinimum" if param.exclusive_minimum else "minimum"] = param.minimum
        if param.maximum is not None:
            out["maximum"] = param.maximum
    if param.nullable:
        out = {"anyOf": [out, {"type": "null"}]}
    out["description"] = param.doc + (f" ({param.unit})" if param.unit else "")
    if not param.required:
        out["default"] = param.default
    return out


def _body_schema(node_type: NodeType) -> dict[str, Any]:
    properties: dict[str, Any] = {
        "name": {"type": "string", "pattern": r"^[A-Za-z0-9_.\-]+$", "description": "the node's name (a path segment)"},
        "remap": {
            "type": "object",
            "description": "blackboard keys used below → the keys really used",
            "propertyNames": {"pattern": _KEY_PATTERN},
            "additionalProperties": {"type": "string", "pattern": _KEY_PATTERN},
        },
        "defaults": {"$ref": "#/$defs/defaults"},
    }
    required = [param.name for param in node_type.params if param.required]
    for param in node_type.params:
        properties[param.name] = param_schema(param)
    children = node_type.children
    if children == "children":
        properties["children"] = {"type": "array", "minItems": 1, "items": {"$ref": "#/$defs/node"}}
        required.append("children")
    elif children in ("child", "condition+child"):
        properties["child"] = {"$ref": "#/$defs/node"}
        required.append("child")
        if children == "condition+child":
            properties["condition"] = {"$ref": "#/$defs/node"}
            required.append("condition")
    elif children == "file":
        properties["file"] = {"type": "string", "minLength": 1, "description": "a tree file, relative to this one"}
        required.append("file")
    body: dict[str, Any] = {"type": "object", "properties": properties, "additionalProperties": False}
    if required:
        body["required"] = required
    else:
        body = {"anyOf": [body, {"type": "null"}]}
    return body


def tree_schema() -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of a tree file."""
    types = registry()
    bare = sorted(name for name, node_type in types.items() if node_type.children == "none" and not any(p.required for p in node_type.params))
    node_forms: list[dict[str, Any]] = [{"enum": bare, "description": "a node type without parameters"}]
    for name, node_type in sorted(types.items()):
        node_forms.append({
            "type": "object",
            "description": node_type.doc,
            "properties": {name: _body_schema(node_type)},
            "required": [name],
            "additionalProperties": False,
        })
    defaults = {
        name: {"description": declared[0].doc, **({"allOf": [param_schema(p) for p in declared]} if len(declared) > 1 else param_schema(declared[0]))}
        for name, declared in sorted(params_by_name().items())
    }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": SCHEMA_ID,
        "title": "leobt behavior tree",
        "type": "object",
        "properties": {
            "doc": {"type": "string"},
            "defaults": {"$ref": "#/$defs/defaults"},
            "root": {"$ref": "#/$defs/node"},
        },
        "required": ["root"],
        "additionalProperties": False,
        "$defs": {
            "node": {"oneOf": node_forms},
            "defaults": {"type": "object", "properties": defaults, "additionalProperties": False},
        },
    }
