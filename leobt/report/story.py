"""A run's story from its trace: what the planner saw and decided, in order, and what failed.

A trace records every status change of every node, thousands of lines for a packing run, most
of them the motions' "left: done". The story keeps what a person reads to find out why a run
went as it did: each look (how much was outside, s, e), each plan (p^L, p^F, the grasp), each
press planned, each cycle started, each check of the object (flat, packed, converged), and
every action that failed with its reason. A node retried many times in a row (a look waiting
for the object to come to rest) is one line with its count and its last message.
"""

from __future__ import annotations

from dataclasses import dataclass

from leobt.backends.base import Capability
from leobt.run.trace import Trace
from leobt.tree.registry import registry
from leobt.tree.spec import TreeSpec

_PRIMITIVES = frozenset({Capability.MOTION, Capability.GRIPPER})


@dataclass(frozen=True)
class StoryLine:
    """One line of the story: the first tick and time of a node's result, how many times in a
    row it ended so, and the last message it gave."""

    tick: int
    time_s: float
    node: str
    status: str
    message: str
    repeats: int = 1


def _told_types() -> frozenset[str]:
    """The node types whose every result is told: planner leaves, not motions or gripper commands."""
    return frozenset(
        name for name, node_type in registry().items()
        if node_type.kind in ("action", "condition") and not (node_type.needs & _PRIMITIVES)
        and name not in ("success", "failure")
    )


def run_story(trace: Trace, spec: TreeSpec) -> list[StoryLine]:
    """The story of a traced run of the tree ``spec``: the finished results of its planner
    leaves, and the failures of its other actions (a movement's primitives below its path)."""
    type_at = spec.traced_types()
    told = _told_types()
    actions = {name for name, node_type in registry().items() if node_type.kind == "action"}
    lines: list[StoryLine] = []
    for event in trace.events:
        node_type = type_at(event.node)
        if event.status not in ("SUCCESS", "FAILURE") or node_type is None:
            continue
        if node_type not in told and not (event.status == "FAILURE" and node_type in actions):
            continue
        last = lines[-1] if lines else None
        if last is not None and not event.message and last.node.startswith(event.node + "/") and last.tick == event.tick:
            continue  # a movement failing with its primitive, which said why
        if last is not None and (last.node, last.status) == (event.node, event.status):
            lines[-1] = StoryLine(last.tick, last.time_s, last.node, last.status, event.message, last.repeats + 1)
        else:
            lines.append(StoryLine(event.tick, event.time_s, event.node, event.status, event.message))
    return lines


def format_story(lines: list[StoryLine], width: int = 48) -> list[str]:
    """The story as text: tick, time, the node's path (its last ``width`` characters), status
    (×n when it ended so n times in a row), message."""
    out = [f"{'tick':>6} {'t (s)':>8}  {'node':<{width}}  {'status':<11}  message"]
    for line in lines:
        node = line.node if len(line.node) <= width else "…" + line.node[-(width - 1):]
        status = line.status + (f"×{line.repeats}" if line.repeats > 1 else "")
        out.append(f"{line.tick:>6} {line.time_s:>8.2f}  {node:<{width}}  {status:<11}  {line.message}".rstrip())
    return out
