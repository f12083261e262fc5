"""``leobt validate TREE.yaml``: load and check a tree file (and its subtrees) without running it."""

from __future__ import annotations

import argparse
import sys

from leobt.backends.registry import backend_capabilities
from leobt.tree import TreeError, check_capabilities, load_tree, required_capabilities

HELP = "check a tree file: node types, parameters, subtrees, and optionally a backend's capabilities"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("tree", help="the YAML tree file")
    parser.add_argument("--backend", help="also check that this backend can do what the tree needs")


def print_tree_errors(error: TreeError) -> int:
    """One line per problem on stderr, as file:line: error: message; exit code 2."""
    for problem in error.problems:
        print(f"{problem.file}:{problem.line}: error: {problem.message}", file=sys.stderr)
    return error.exit_code


def run(args: argparse.Namespace) -> int:
    try:
        spec = load_tree(args.tree)
    except TreeError as error:
        return print_tree_errors(error)
    if args.backend:
        check_capabilities(spec, backend_capabilities(args.backend), f"backend {args.backend!r}")
    nodes = sum(1 for _ in spec.walk())
    needs = ", ".join(sorted(capability.value for capability in required_capabilities(spec))) or "nothing"
    print(f"{spec.file}: ok: {nodes} nodes from {len(spec.files)} file(s); needs {needs}")
    return 0
