"""``leobt replay DIR/trace.jsonl [--tick N] -o FILE.svg``: the tree coloured as it was at a tick.

Without ``--tick`` the diagram shows the first tick at which a node failed: where a failed run
usually begins to go wrong. The failing node and its message are printed too, and, when a
later failure ended the run (the first was recovered from), that one as well. ``--story``
prints the run's story first: every look, plan and check, and every failed action, in order
(leobt.report.story).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

from leobt.errors import LeobtError
from leobt.report.story import format_story, run_story
from leobt.run.trace import Trace, TraceEvent, read_trace
from leobt.run.traced_tree import traced_tree
from leobt.tree.registry import registry
from leobt.tree.render import to_ascii, write_diagram
from leobt.tree.spec import TreeSpec

def _action_test(spec: TreeSpec) -> Callable[[str], bool]:
    """Whether a traced path is an action; conditions fail as part of the control flow (a loop's "not yet")."""
    type_at = spec.traced_types()

    def is_action(path: str) -> bool:
        node_type = type_at(path)
        return node_type is not None and registry()[node_type].kind == "action"

    return is_action


def _run_failed(trace: Trace) -> bool:
    """Whether the traced run ended with its root failing."""
    return bool(trace.events) and trace.events[-1].status == "FAILURE" and "/" not in trace.events[-1].node


def first_real_failure(trace: Trace, spec: TreeSpec) -> TraceEvent | None:
    """The first failed action. A run that failed without one (e did not converge) shows the
    failed leaf that ended it, not a loop's condition saying "not yet" at tick 1."""
    action = trace.first_failure(_action_test(spec))
    if action is not None or not _run_failed(trace):
        return action
    leaves = {node.path for node in spec.walk() if not node.children}
    return trace.last_failure(lambda path: path in leaves)


def ending_failure(trace: Trace, spec: TreeSpec) -> TraceEvent | None:
    """In a failed run, the last failed action: the one that ended it (an earlier failure may
    have been recovered from, as a missed grasp tried again); None if the run did not fail."""
    if not _run_failed(trace):
        return None
    is_action = _action_test(spec)
    last = trace.last_failure(is_action)
    if last is None:
        return None
    # a movement fails with its primitive, which the trace records first, with the message
    return trace.first_failure(lambda path: path == last.node or path.startswith(last.node + "/"), since=last.tick)


HELP = "draw a run's tree with each node coloured by its status at a tick (default: the first failure)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("trace", type=Path, help="a run's trace.jsonl")
    parser.add_argument("--tick", type=int, help="the tick to show (default: the first failure, else the last tick)")
    parser.add_argument("-o", "--output", type=Path, help="the diagram to write: FILE.svg, FILE.png or FILE.dot")
    parser.add_argument("--ascii", action="store_true", help="print a unicode outline with the statuses")
    parser.add_argument("--collapse", action="store_true", help="draw each subtree as one node")
    parser.add_argument("--story", action="store_true",
                        help="print the run's story: each look, plan, check and failed action with its tick, time and message")


def run(args: argparse.Namespace) -> int:
    if args.output is None and not args.ascii and not args.story:
        raise LeobtError("nothing to show: give -o FILE.svg|png|dot, --ascii or --story")
    trace = read_trace(args.trace)
    spec = traced_tree(trace.header, args.trace)
    failure = first_real_failure(trace, spec)
    if args.tick is not None:
        if not 0 <= args.tick <= trace.last_tick:
            raise LeobtError(f"--tick {args.tick} is outside the trace's ticks 0 … {trace.last_tick}")
        tick = args.tick
    else:
        tick = failure.tick if failure is not None else trace.last_tick
    statuses = trace.statuses_at(tick)
    type_at = spec.traced_types()  # a movement runs as two py_trees nodes below its own path
    unknown = sorted(p for p in statuses if type_at(p) is None)
    if unknown:
        raise LeobtError(f"{spec.file} changed since the run: the trace names nodes it lacks ({', '.join(unknown[:3])})")
    if args.story:
        print("\n".join(format_story(run_story(trace, spec))))
    at = next((e.time_s for e in trace.events if e.tick >= tick), 0.0)
    print(f"tick {tick} (t = {at:.3f} s) of {trace.last_tick}")
    if failure is None:
        print("no action failed in this run")
    elif failure.tick <= tick:
        print(f"first failure: tick {failure.tick}, t = {failure.time_s:.3f} s, {failure.node}: {failure.message}")
    ending = ending_failure(trace, spec)
    if ending is not None and ending != failure:
        print(f"the run ended with: tick {ending.tick}, t = {ending.time_s:.3f} s, {ending.node}: {ending.message} "
              f"(--tick {ending.tick} shows the tree then)")
    if args.ascii:
        print(to_ascii(spec, collapse=args.collapse, statuses=statuses))
    if args.output is not None:
        write_diagram(spec, args.output, collapse=args.collapse, statuses=statuses)
        print(f"wrote {args.output}")
    return 0
