"""The run trace: every node status (or message) change with its tick and time, as JSON lines.

The first line is a header naming the tree file and carrying its files' text (traced_tree), so
``leobt replay`` can draw the tree again;
each further line is ``{"tick", "time_s", "node", "status", "message"}``. The recorder diffs
every node's status after each tick rather than hooking the nodes: a logger observes
transitions without touching what it observes.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

import py_trees

from leobt.errors import LeobtError

TRACE_FORMAT = "leobt-trace/1"


class TraceError(LeobtError):
    """A trace file that cannot be read."""


def default_node_path(node: py_trees.behaviour.Behaviour) -> str:
    """A node's path from the root, its ancestors' names joined by '/'."""
    names = []
    while node is not None:
        names.append(node.name)
        node = node.parent
    return "/".join(reversed(names))


@dataclass(frozen=True)
class TraceEvent:
    tick: int
    time_s: float
    node: str
    status: str
    message: str


class TraceRecorder:
    """Writes a header and then the status changes of every node after each tick."""

    def __init__(
        self,
        stream: IO[str],
        root: py_trees.behaviour.Behaviour,
        header: dict[str, Any],
        path_of: Callable[[py_trees.behaviour.Behaviour], str] = default_node_path,
    ) -> None:
        self._stream = stream
        self._nodes = [(path_of(node), node) for node in root.iterate()]
        self._last: dict[str, tuple[str, str]] = {path: (py_trees.common.Status.INVALID.name, "") for path, _ in self._nodes}
        stream.write(json.dumps({"format": TRACE_FORMAT, "nodes": [p for p, _ in self._nodes], **header}) + "\n")

    def record(self, tick: int, time_s: float) -> list[TraceEvent]:
        """Write (and return) the changes of status or message since the previous call (a node
        that succeeds again with a new message, e.g. the next cycle's references, is a change)."""
        events = []
        for path, node in self._nodes:
            state = (node.status.name, node.feedback_message or "")
            if state != self._last[path]:
                self._last[path] = state
                event = TraceEvent(tick, round(time_s, 6), path, *state)
                events.append(event)
                self._stream.write(json.dumps(event.__dict__) + "\n")
        return events


@dataclass(frozen=True)
class Trace:
    header: dict[str, Any]
    events: list[TraceEvent]

    def statuses_at(self, tick: int) -> dict[str, str]:
        """Every node's status after the given tick."""
        statuses = {node: py_trees.common.Status.INVALID.name for node in self.header.get("nodes", [])}
        messages: dict[str, str] = {}
        for event in self.events:
            if event.tick > tick:
                break
            statuses[event.node] = event.status
            messages[event.node] = event.message
        return statuses

    def messages_at(self, tick: int) -> dict[str, str]:
        """Each node's last feedback message up to the given tick."""
        return {e.node: e.message for e in self.events if e.tick <= tick and e.message}

    def first_failure(self, counts: Callable[[str], bool] = lambda node: True, since: int = 0) -> TraceEvent | None:
        """The first FAILURE (from tick ``since``) of a node that ``counts`` (by its path): where a run went wrong."""
        return next((e for e in self.events if e.tick >= since and e.status == "FAILURE" and counts(e.node)), None)

    def last_failure(self, counts: Callable[[str], bool] = lambda node: True) -> TraceEvent | None:
        """The last FAILURE of a node that ``counts``: in a failed run, the one that ended it
        (earlier ones may have been tried again and recovered from)."""
        return next((e for e in reversed(self.events) if e.status == "FAILURE" and counts(e.node)), None)

    @property
    def last_tick(self) -> int:
        return self.events[-1].tick if self.events else 0


def _lines(path: Path) -> Iterator[tuple[int, dict]]:
    try:
        with path.open(encoding="utf-8") as stream:
            for number, line in enumerate(stream, start=1):
                if line.strip():
                    try:
                        yield number, json.loads(line)
                    except json.JSONDecodeError as error:
                        raise TraceError(f"{path}:{number}: not a JSON line ({error.msg})") from None
    except FileNotFoundError:
        raise TraceError(f"{path}: no such trace file") from None
    except UnicodeDecodeError:
        raise TraceError(f"{path}: not a text file") from None


def read_trace(path: str | Path) -> Trace:
    """Read a trace written by :class:`TraceRecorder`."""
    path = Path(path)
    lines = list(_lines(path))
    if not lines or lines[0][1].get("format") != TRACE_FORMAT:
        raise TraceError(f"{path}:1: not a leobt trace (its first line must be a {TRACE_FORMAT} header)")
    events = []
    for number, data in lines[1:]:
        try:
            events.append(TraceEvent(int(data["tick"]), float(data["time_s"]), str(data["node"]),
                                     str(data["status"]), str(data.get("message", ""))))
        except (KeyError, TypeError, ValueError):
            raise TraceError(f"{path}:{number}: a trace event needs tick, time_s, node and status") from None
    return Trace(header=lines[0][1], events=events)
