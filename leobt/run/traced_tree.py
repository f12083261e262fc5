"""The tree a trace was recorded with, kept in the trace itself.

A trace names its nodes by path; to draw them, ``leobt replay`` needs the tree. The tree file
may have moved, changed or gone since the run (a bench's worktree, a colleague's machine), so
the trace's header carries the text of every file the tree was loaded from, and replay loads
the tree from those. A trace from before has only the file's path, which is used instead.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

from leobt.errors import LeobtError
from leobt.tree import load_tree
from leobt.tree.spec import TreeSpec


def tree_sources(spec: TreeSpec) -> dict[str, Any]:
    """Header entries: the root file's path and the text of each file of ``spec``, by its path
    relative to the files' common directory (a subtree may live beside the root's directory)."""
    files = [Path(f).resolve() for f in spec.files]
    base = Path(os.path.commonpath([f.parent for f in files]))
    return {
        "tree_root": str(Path(spec.file).resolve().relative_to(base)),
        "tree_sources": {str(f.relative_to(base)): f.read_text(encoding="utf-8") for f in files},
    }


def traced_tree(header: dict[str, Any], trace_path: Path) -> TreeSpec:
    """The tree a trace was recorded with: from its sources in the header, else from its file."""
    sources = header.get("tree_sources")
    if sources:
        with tempfile.TemporaryDirectory(prefix="leobt-trace-") as directory:
            for name, text in sources.items():
                path = Path(directory, name)
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_text(text, encoding="utf-8")
            return load_tree(Path(directory, header["tree_root"]))
    tree_file = Path(header.get("tree", ""))
    if not tree_file.is_file():
        raise LeobtError(f"{trace_path}: the traced tree {tree_file} is no longer there to draw")
    return load_tree(tree_file)
