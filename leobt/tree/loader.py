"""``load_tree(path)``: read a YAML tree file (and the files it includes) into a TreeSpec.

The format is described in docs/trees.md. Loading is strict: only registered node types,
only their parameters, each of the declared type; unknown keys get the nearest valid name as
a suggestion; include cycles and absurd sizes are refused. Every problem found is collected
(not just the first) and reported as ``file:line: message``.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from leobt.errors import did_you_mean
from leobt.tree.errors import Problem, TreeError
from leobt.tree.params import REQUIRED, Param
from leobt.tree.registry import NodeType, params_by_name, registry
from leobt.tree.spec import NodeSpec, TreeSpec
from leobt.tree.yaml_lines import MarkedDict, MarkedList, load_marked

TOP_KEYS = ("doc", "defaults", "root")
COMMON_KEYS = ("name", "remap", "defaults")
STRUCTURE_KEYS = {
    "none": (),
    "children": ("children",),
    "child": ("child",),
    "condition+child": ("condition", "child"),
    "file": ("file",),
}
MAX_TREE_NODES = 5000
MAX_INCLUDE_DEPTH = 32

_NAME = re.compile(r"^[A-Za-z0-9_.\-]+$")
_KEY = re.compile(r"^/[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*$")


class _Abort(Exception):
    """Stop loading: too many nodes or a file that cannot be read at all."""


class _Loader:
    """One load: collects problems, caches parsed files, tracks the include stack."""

    def __init__(self) -> None:
        self.problems: list[Problem] = []
        self.parsed: dict[Path, Any] = {}
        self.stack: list[Path] = []
        self.files: list[Path] = []
        self.node_count = 0
        self.types = registry()
        self.param_names = params_by_name()

    def problem(self, file: Path, line: int, message: str) -> None:
        self.problems.append(Problem(file, line, message))

    # -- files --------------------------------------------------------------------------

    def parse(self, path: Path) -> Any:
        key = path.resolve()
        if key not in self.parsed:
            self.parsed[key] = load_marked(path)
            self.files.append(path)
        return self.parsed[key]

    def load_file(
        self, path: Path, inherited: dict[str, Any], site: dict[str, Any], site_where: tuple[Path, int] | None
    ) -> tuple[NodeSpec | None, str]:
        """The root node of a tree file; ``site`` defaults (from the include) win over the file's."""
        try:
            data = self.parse(path)
        except TreeError as error:
            if site_where is not None and error.problems[0].line == 0:
                reason = error.problems[0].message
                self.problem(*site_where, f"subtree file {str(path)!r}: {reason}")
            else:
                self.problems.extend(error.problems)
            return None, ""
        if data is None:
            self.problem(path, 1, "empty tree file: expected a mapping with a 'root' node")
            return None, ""
        if not isinstance(data, MarkedDict):
            self.problem(path, getattr(data, "line", 1), "a tree file is a mapping with 'root' (and optionally 'doc', 'defaults')")
            return None, ""
        for key in data:
            if key not in TOP_KEYS:
                self.problem(path, data.line_of(key), f"unknown top-level key {key!r}{did_you_mean(key, TOP_KEYS)}; valid: {', '.join(TOP_KEYS)}")
        doc = data.get("doc", "")
        if not isinstance(doc, str):
            self.problem(path, data.line_of("doc"), f"'doc' must be text, got {doc!r}")
            doc = ""
        own = self.defaults(data.get("defaults"), path, data.line_of("defaults")) if "defaults" in data else {}
        if "root" not in data:
            self.problem(path, data.line, "missing 'root': the tree's top node")
            return None, doc
        root = self.node(data["root"], path, data.line_of("root"), {**inherited, **own, **site})
        return root, doc

    def defaults(self, raw: Any, file: Path, line: int) -> dict[str, Any]:
        """Checked parameter defaults: every key must be some node type's parameter."""
        if raw is None:
            return {}
        if not isinstance(raw, MarkedDict):
            self.problem(file, line, f"'defaults' must be a mapping of parameter names to values, got {raw!r}")
            return {}
        out: dict[str, Any] = {}
        for key, value in raw.items():
            declared = self.param_names.get(key)
            if declared is None:
                self.problem(file, raw.line_of(key), f"defaults: no node type has a parameter {key!r}{did_you_mean(key, self.param_names)}")
                continue
            errors = [message for message in (param.check(value) for param in declared) if message]
            if errors:
                self.problem(file, raw.line_of(key), f"defaults: {errors[0]}")
                continue
            out[key] = value
        return out

    # -- nodes --------------------------------------------------------------------------

    def node(self, raw: Any, file: Path, line: int, defaults: dict[str, Any]) -> NodeSpec | None:
        """One node: ``type`` (no parameters) or ``{type: {parameters…}}``."""
        self.node_count += 1
        if self.node_count > MAX_TREE_NODES:
            self.problem(file, line, f"too large: more than {MAX_TREE_NODES} nodes")
            raise _Abort
        if isinstance(raw, str):
            type_name, body, body_line = raw, MarkedDict(), line
            body.line, body.key_lines = line, {}
        elif isinstance(raw, MarkedDict) and len(raw) == 1:
            type_name = next(iter(raw))
            line = raw.line_of(type_name)
            body = raw[type_name]
            body_line = getattr(body, "line", line)
            if body is None:
                body = MarkedDict()
                body.line, body.key_lines = line, {}
            elif not isinstance(body, MarkedDict):
                self.problem(file, line, f"{type_name}: parameters must be a mapping (key: value), got {body!r}")
                return None
        elif isinstance(raw, MarkedDict):
            names = ", ".join(map(repr, raw))
            self.problem(file, raw.line, f"a node is one mapping key, its type, but this one has several ({names}); indent the parameters under the type")
            return None
        else:
            self.problem(file, line, f"expected a node (a type name, or type: {{parameters}}), got {raw!r}")
            return None
        node_type = self.types.get(type_name)
        if node_type is None:
            self.problem(file, line, f"unknown node type {type_name!r}{did_you_mean(type_name, self.types)}; `leobt nodes` lists them")
            return None
        return self.typed_node(node_type, body, file, line, body_line, defaults)

    def typed_node(
        self, node_type: NodeType, body: MarkedDict, file: Path, line: int, body_line: int, defaults: dict[str, Any]
    ) -> NodeSpec | None:
        structure = STRUCTURE_KEYS[node_type.children]
        allowed = (*COMMON_KEYS, *structure, *node_type.param_map)
        ok = True
        for key in body:
            if key not in allowed:
                valid = ", ".join(allowed)
                self.problem(file, body.line_of(key), f"{node_type.name}: unknown key {key!r}{did_you_mean(key, allowed)}; valid: {valid}")
                ok = False
        params: dict[str, Any] = {}
        for param in node_type.params:
            value = self.param_value(node_type, param, body, file, line, defaults)
            if value is _MISSING:
                ok = False
            else:
                params[param.name] = param.convert(value)
        local_defaults = self.defaults(body.get("defaults"), file, body.line_of("defaults")) if "defaults" in body else {}
        inner_defaults = {**defaults, **local_defaults}
        children: list[NodeSpec] = []
        subtree: Path | None = None
        if node_type.children == "children":
            children, ok = self.children_list(node_type, body, file, line, inner_defaults, ok)
        elif node_type.children in ("child", "condition+child"):
            for key in structure:
                if key not in body:
                    self.problem(file, line, f"{node_type.name}: missing {key!r} (one node)")
                    ok = False
                    continue
                value = body[key]
                if isinstance(value, MarkedList):
                    self.problem(file, body.line_of(key), f"{node_type.name}: {key!r} is one node, not a list")
                    ok = False
                    continue
                child = self.node(value, file, body.line_of(key), inner_defaults)
                ok = ok and child is not None
                if child is not None:
                    children.append(child)
        elif node_type.children == "file":
            child, subtree = self.include(body, file, line, defaults, local_defaults)
            if child is None:
                return None
            children = [child]
        if ok:
            for message in node_type.rules(params, [child.name for child in children]):
                self.problem(file, line, f"{node_type.name}: {message}")
                ok = False
        if not ok:
            return None
        name, explicit = self.node_name(node_type, body, file, params, subtree)
        if name is None:
            return None
        if subtree is not None:  # the included root takes the include's place and name
            root = children[0]
            root.name, root.explicit_name, root.subtree = name, explicit, subtree
            spec = root
        else:
            remap = {key: key for key in node_type.keys}
            spec = NodeSpec(node_type.name, name, params, file, line, children, remap, None, explicit)
        if "remap" in body and not self.apply_remap(spec, body["remap"], file, body.line_of("remap")):
            return None
        return spec

    def param_value(
        self, node_type: NodeType, param: Param, body: MarkedDict, file: Path, line: int, defaults: dict[str, Any]
    ) -> Any:
        if param.name in body:
            value = body[param.name]
            where = body.line_of(param.name)
        elif param.name in defaults:
            return defaults[param.name]
        elif param.default is REQUIRED:
            self.problem(file, line, f"{node_type.name}: missing required parameter {param.name!r} ({param.describe()}: {param.doc})")
            return _MISSING
        else:
            return param.default
        message = param.check(value)
        if message:
            self.problem(file, where, f"{node_type.name}: {message}")
            return _MISSING
        return value

    def children_list(
        self, node_type: NodeType, body: MarkedDict, file: Path, line: int, defaults: dict[str, Any], ok: bool
    ) -> tuple[list[NodeSpec], bool]:
        raw = body.get("children")
        if raw is None:
            hint = " (one node goes under 'child' for decorators)" if "child" in body else ""
            self.problem(file, line, f"{node_type.name}: missing 'children' (a list of nodes){hint}")
            return [], False
        if not isinstance(raw, MarkedList) or not raw:
            self.problem(file, body.line_of("children"), f"{node_type.name}: 'children' must be a non-empty list of nodes")
            return [], False
        children = []
        for index, item in enumerate(raw):
            child = self.node(item, file, raw.line_of(index), defaults)
            ok = ok and child is not None
            if child is not None:
                children.append(child)
        if ok:
            ok = self.unique_names(children)
        return children, ok

    def unique_names(self, children: list[NodeSpec]) -> bool:
        """Siblings get distinct names: explicit duplicates are errors, default ones numbered."""
        seen: dict[str, NodeSpec] = {}
        ok = True
        for child in children:
            if child.explicit_name and child.name in seen and seen[child.name].explicit_name:
                self.problem(child.file, child.line, f"duplicate name {child.name!r} among siblings (first at {seen[child.name].where})")
                ok = False
            seen.setdefault(child.name, child)
        taken = {child.name for child in children if child.explicit_name}
        counts: dict[str, int] = {}
        for child in children:
            if child.explicit_name:
                continue
            base = child.name
            counts[base] = counts.get(base, 0) + 1
            name = base if counts[base] == 1 and base not in taken else f"{base}-{counts[base]}"
            while name in taken:
                counts[base] += 1
                name = f"{base}-{counts[base]}"
            child.name = name
            taken.add(name)
        return ok

    def node_name(
        self, node_type: NodeType, body: MarkedDict, file: Path, params: dict[str, Any], subtree: Path | None
    ) -> tuple[str | None, bool]:
        if "name" not in body:
            return (subtree.stem if subtree is not None else node_type.default_name(params)), False
        name = body["name"]
        if not isinstance(name, str) or not _NAME.match(name):
            self.problem(file, body.line_of("name"), f"{node_type.name}: name {name!r} must be letters, digits, '_', '-' or '.' (no '/' or spaces)")
            return None, True
        return name, True

    def include(
        self, body: MarkedDict, file: Path, line: int, defaults: dict[str, Any], site: dict[str, Any]
    ) -> tuple[NodeSpec | None, Path | None]:
        raw = body.get("file")
        if not isinstance(raw, str) or not raw:
            self.problem(file, body.line_of("file") if "file" in body else line, f"subtree: 'file' must be the path of a tree file, got {raw!r}")
            return None, None
        path = file.parent / raw
        where = (file, body.line_of("file"))
        chain = [p.resolve() for p in self.stack]
        if path.resolve() in chain:
            cycle = " → ".join(p.name for p in self.stack[chain.index(path.resolve()):]) + f" → {path.name}"
            self.problem(*where, f"subtree include cycle: {cycle}")
            return None, None
        if len(self.stack) >= MAX_INCLUDE_DEPTH:
            self.problem(*where, f"subtrees nested more than {MAX_INCLUDE_DEPTH} deep")
            return None, None
        self.stack.append(path)
        try:
            root, _ = self.load_file(path, defaults, site, where)
        finally:
            self.stack.pop()
        return root, path

    def apply_remap(self, spec: NodeSpec, raw: Any, file: Path, line: int) -> bool:
        """Rename blackboard keys for every leaf under ``spec`` (keys as seen at this node)."""
        if not isinstance(raw, MarkedDict) or not raw:
            self.problem(file, line, f"'remap' must be a mapping of blackboard keys, e.g. {{/active: /left_role}}, got {raw!r}")
            return False
        leaves = [node for node in spec.walk() if node.remap]
        used = sorted({key for leaf in leaves for key in leaf.remap.values()})
        ok = True
        for key, value in raw.items():
            for text in (key, value):
                if not isinstance(text, str) or not _KEY.match(text):
                    self.problem(file, raw.line_of(key), f"remap: {text!r} is not a blackboard key (absolute, like /active)")
                    ok = False
            if ok and key not in used:
                listing = ", ".join(used) if used else "none"
                self.problem(file, raw.line_of(key), f"remap: no node here uses key {key!r}{did_you_mean(key, used)}; used: {listing}")
                ok = False
        if ok:
            for leaf in leaves:
                leaf.remap = {own: raw.get(seen, seen) for own, seen in leaf.remap.items()}
        return ok


_MISSING = object()


def _assign_paths(node: NodeSpec, parent: str) -> None:
    node.path = f"{parent}/{node.name}" if parent else node.name
    for child in node.children:
        _assign_paths(child, node.path)


def load_tree(path: str | Path) -> TreeSpec:
    """Parse and validate a tree file; raises TreeError listing every problem (file:line)."""
    path = Path(path)
    loader = _Loader()
    loader.stack.append(path)
    try:
        root, doc = loader.load_file(path, {}, {}, None)
    except _Abort:
        root, doc = None, ""
    if loader.problems or root is None:
        raise TreeError(loader.problems or [Problem(path, 0, "no tree")])
    _assign_paths(root, "")
    return TreeSpec(root=root, file=path, doc=doc, files=loader.files)
