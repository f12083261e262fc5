"""Reading YAML with ``yaml.safe_load`` semantics while keeping the line of every key and item.

Tree files are plain data: the safe loader's tags only, no Python objects. Mappings become
:class:`MarkedDict` and sequences :class:`MarkedList`, which remember the (1-based) line of
each key and item, so a problem found later can name the line it came from. Duplicate keys,
non-string keys and documents too large or too deep (an alias bomb) are refused.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from leobt.tree.errors import Problem, TreeError

MAX_FILE_BYTES = 1_000_000
MAX_VALUES = 50_000  # values constructed per file, aliases counted each time they are used
MAX_DEPTH = 100

_MAP_TAG = "tag:yaml.org,2002:map"
_SEQ_TAG = "tag:yaml.org,2002:seq"


class MarkedDict(dict):
    """A mapping that knows its own line and the line of each of its keys."""

    line: int
    key_lines: dict[str, int]

    def line_of(self, key: str) -> int:
        return self.key_lines.get(key, self.line)


class MarkedList(list):
    """A sequence that knows its own line and the line of each item."""

    line: int
    item_lines: list[int]

    def line_of(self, index: int) -> int:
        return self.item_lines[index] if 0 <= index < len(self.item_lines) else self.line


class _Converter:
    """Turns a composed YAML node graph into marked Python values, counting what it builds."""

    def __init__(self, loader: yaml.SafeLoader, path: Path) -> None:
        self.loader = loader
        self.path = path
        self.count = 0

    def fail(self, node: yaml.Node, message: str) -> TreeError:
        return TreeError([Problem(self.path, node.start_mark.line + 1, message)])

    def convert(self, node: yaml.Node, depth: int = 0) -> Any:
        self.count += 1
        if self.count > MAX_VALUES:
            raise self.fail(node, f"too large: more than {MAX_VALUES} values (an alias bomb?)")
        if depth > MAX_DEPTH:
            raise self.fail(node, f"too deeply nested: more than {MAX_DEPTH} levels")
        if isinstance(node, yaml.MappingNode):
            if node.tag != _MAP_TAG:
                raise self.fail(node, f"tag {node.tag!r} is not allowed: tree files are plain YAML mappings, lists and scalars")
            self.loader.flatten_mapping(node)
            out = MarkedDict()
            out.line, out.key_lines = node.start_mark.line + 1, {}
            for key_node, value_node in node.value:
                if not isinstance(key_node, yaml.ScalarNode):
                    raise self.fail(key_node, "a key must be a plain name, not a mapping or a list")
                key = self._scalar(key_node)
                if not isinstance(key, str):
                    raise self.fail(key_node, f"key {key!r} must be a name (a string)")
                if key in out:
                    raise self.fail(key_node, f"duplicate key {key!r} (first on line {out.key_lines[key]})")
                out.key_lines[key] = key_node.start_mark.line + 1
                out[key] = self.convert(value_node, depth + 1)
            return out
        if isinstance(node, yaml.SequenceNode):
            if node.tag != _SEQ_TAG:
                raise self.fail(node, f"tag {node.tag!r} is not allowed: tree files are plain YAML mappings, lists and scalars")
            items = MarkedList()
            items.line, items.item_lines = node.start_mark.line + 1, []
            for item in node.value:
                items.item_lines.append(item.start_mark.line + 1)
                items.append(self.convert(item, depth + 1))
            return items
        return self._scalar(node)

    def _scalar(self, node: yaml.ScalarNode) -> Any:
        try:
            return self.loader.construct_object(node, deep=True)
        except yaml.constructor.ConstructorError:
            raise self.fail(node, f"tag {node.tag!r} is not allowed: tree files are plain YAML (no Python tags)") from None


def read_text(path: Path) -> str:
    """The text of a tree file; missing, unreadable, binary or huge files are refused."""
    if not path.exists():
        raise TreeError([Problem(path, 0, "no such file")])
    if not path.is_file():
        raise TreeError([Problem(path, 0, "not a file")])
    size = path.stat().st_size
    if size > MAX_FILE_BYTES:
        raise TreeError([Problem(path, 0, f"too large: {size} bytes (a tree file is at most {MAX_FILE_BYTES})")])
    data = path.read_bytes()
    if b"\x00" in data:
        raise TreeError([Problem(path, 0, "binary file, not a YAML tree")])
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data[: error.start].count(b"\n") + 1
        raise TreeError([Problem(path, line, "not UTF-8 text: a tree file is YAML in UTF-8")]) from None


def load_marked(path: Path) -> Any:
    """The single YAML document of a file as marked values (None for an empty document)."""
    text = read_text(path)
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        return _Converter(loader, path).convert(node)
    except yaml.MarkedYAMLError as error:
        mark = error.problem_mark or error.context_mark
        line = mark.line + 1 if mark is not None else 0
        what = " ".join(part for part in (error.context, error.problem) if part)
        raise TreeError([Problem(path, line, f"YAML syntax error: {what}")]) from None
    except yaml.YAMLError as error:
        raise TreeError([Problem(path, 0, f"YAML error: {error}")]) from None
    finally:
        loader.dispose()
