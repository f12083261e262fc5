"""What a running tree's nodes share: the backend, the scenario, perception settings, a log."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from leobt.backends.base import Backend
from leobt.errors import LeobtError
from leobt.scenario import Scenario


class ContextError(LeobtError):
    """A node that needs a RunContext was set up without one."""


@dataclass
class RunContext:
    """Given to every node by ``tree.setup(context=RunContext(...))``.

    ``perception_config`` is what ``leobt.perception.perceive`` takes (None: its defaults);
    ``parameters`` holds run-level settings; ``log(node_path, message)`` receives events
    (a motion started, a perception's method) for traces, and may be None.
    """

    backend: Backend
    scenario: Scenario
    perception_config: Any = None
    parameters: Mapping[str, Any] = field(default_factory=dict)
    log: Callable[[str, str], None] | None = None

    def emit(self, node: str, message: str) -> None:
        """Report an event of ``node`` to the log hook, if there is one."""
        if self.log is not None:
            self.log(node, message)


def context_from(kwargs: Mapping[str, Any], node: str) -> RunContext:
    """The RunContext among ``setup()``'s keyword arguments, or a clear error naming the node."""
    context = kwargs.get("context")
    if not isinstance(context, RunContext):
        raise ContextError(f"node {node!r} needs tree.setup(context=RunContext(...)) before it is ticked")
    return context
