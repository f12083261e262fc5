"""``leobt render TREE.yaml -o FILE.svg|png|dot [--collapse]`` or ``--ascii``: draw a tree.

No backend or simulator is needed: the diagram comes from the tree file alone.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from leobt.cli.validate import print_tree_errors
from leobt.errors import LeobtError
from leobt.tree import TreeError, load_tree
from leobt.tree.render import to_ascii, write_diagram

HELP = "draw a tree file as a Graphviz diagram (.svg, .png, .dot) or a unicode outline"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("tree", help="the YAML tree file")
    parser.add_argument("-o", "--output", type=Path, help="the diagram to write: FILE.svg, FILE.png or FILE.dot")
    parser.add_argument("--ascii", action="store_true", help="print a unicode outline of the tree")
    parser.add_argument("--collapse", action="store_true", help="draw each subtree as one node")


def run(args: argparse.Namespace) -> int:
    if args.output is None and not args.ascii:
        raise LeobtError("nothing to draw to: give -o FILE.svg|png|dot or --ascii")
    try:
        spec = load_tree(args.tree)
    except TreeError as error:
        return print_tree_errors(error)
    if args.ascii:
        print(to_ascii(spec, collapse=args.collapse))
    if args.output is not None:
        write_diagram(spec, args.output, collapse=args.collapse)
        print(f"wrote {args.output}")
    return 0
