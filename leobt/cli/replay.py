"""``leobt replay DIR/trace.jsonl [--tick N] -o FILE.svg``: the tree coloured as it was at a tick.

Without ``--tick`` the diagram shows the first tick at which a node failed: where a failed run
usually begins to go wrong. The failing node and its message are printed too.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from leobt.errors import LeobtError
from leobt.run.trace import Trace, TraceEvent, read_trace
from leobt.tree import load_tree
from leobt.tree.registry import registry
from leobt.tree.render import to_ascii, write_diagram
from leobt.tree.spec import TreeSpec

def first_real_failure(trace: Trace, spec: TreeSpec) -> TraceEvent | None:
    """The first failed action; conditions fail as part of the control flow (a loop's "not yet").

    A run that failed without a failed action (e.g. e did not converge) shows its first failure.
    """
    kinds = {node.path: registry()[node.type].kind for node in spec.walk()}

    def is_action(path: str) -> bool:
        if path in kinds:
            return kinds[path] == "action"
        return path.rsplit("/", 1)[0] in kinds  # a movement's gripper or end-effector primitive

    return trace.first_failure(is_action) or trace.first_failure()


HELP = "draw a run's tree with each node coloured by its status at a tick (default: the first failure)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("trace", type=Path, help="a run's trace.jsonl")
    parser.add_argument("--tick", type=int, help="the tick to show (default: the first failure, else the last tick)")
    parser.add_argument("-o", "--output", type=Path, help="the diagram to write: FILE.svg, FILE.png or FILE.dot")
    parser.add_argument("--ascii", action="store_true", help="print a unicode outline with the statuses")
    parser.add_argument("--collapse", action="store_true", help="draw each subtree as one node")


def run(args: argparse.Namespace) -> int:
    if args.output is None and not args.ascii:
        raise LeobtError("nothing to draw to: give -o FILE.svg|png|dot or --ascii")
    trace = read_trace(args.trace)
    tree_file = Path(trace.header.get("tree", ""))
    if not tree_file.is_file():
        raise LeobtError(f"{args.trace}: the traced tree {tree_file} is no longer there to draw")
    spec = load_tree(tree_file)
    failure = first_real_failure(trace, spec)
    if args.tick is not None:
        if not 0 <= args.tick <= trace.last_tick:
            raise LeobtError(f"--tick {args.tick} is outside the trace's ticks 0 … {trace.last_tick}")
        tick = args.tick
    else:
        tick = failure.tick if failure is not None else trace.last_tick
    statuses = trace.statuses_at(tick)
    known = {node.path for node in spec.walk()}
    # a movement node runs as two py_trees nodes (gripper, then end effector) below its own path
    unknown = sorted(p for p in statuses if p not in known and p.rsplit("/", 1)[0] not in known)
    if unknown:
        raise LeobtError(f"{tree_file} changed since the run: the trace names nodes it lacks ({', '.join(unknown[:3])})")
    at = next((e.time_s for e in trace.events if e.tick >= tick), 0.0)
    print(f"tick {tick} (t = {at:.3f} s) of {trace.last_tick}")
    if failure is not None and failure.tick <= tick:
        print(f"first failure: tick {failure.tick}, t = {failure.time_s:.3f} s, {failure.node}: {failure.message}")
    elif failure is None:
        print("no node failed in this run")
    if args.ascii:
        print(to_ascii(spec, collapse=args.collapse, statuses=statuses))
    if args.output is not None:
        write_diagram(spec, args.output, collapse=args.collapse, statuses=statuses)
        print(f"wrote {args.output}")
    return 0
