"""``leobt COMMAND ...``: dispatch to the command modules.

Each command module has ``HELP`` (one line), ``add_arguments(parser)`` and ``run(args) -> int``.
Errors a user can cause (:class:`leobt.errors.LeobtError`) are printed as one line on stderr
with exit code 2, never as a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from leobt import __version__
from leobt.errors import LeobtError

COMMANDS: dict[str, str] = {
    "template": "leobt.cli.template",
    "run": "leobt.cli.run",
    "replay": "leobt.cli.replay",
    "bench": "leobt.cli.bench",
    "compare": "leobt.cli.compare",
    "perceive": "leobt.cli.perceive",
    "validate": "leobt.cli.validate",
    "nodes": "leobt.cli.nodes",
    "render": "leobt.cli.render",
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="leobt",
        description="Pack long linear elastic objects into boxes with two arms, as behavior trees.",
    )
    parser.add_argument("--version", action="version", version=f"leobt {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, module_name in COMMANDS.items():
        module = importlib.import_module(module_name)
        sub = commands.add_parser(name, help=module.HELP, description=module.HELP)
        module.add_arguments(sub)
        sub.set_defaults(run=module.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; returns the process exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return int(args.run(args))
    except LeobtError as error:
        for line in str(error).splitlines() or [type(error).__name__]:
            print(f"leobt {args.command}: error: {line}", file=sys.stderr)
        return error.exit_code
    except KeyboardInterrupt:
        print(f"leobt {args.command}: interrupted", file=sys.stderr)
        return 130
