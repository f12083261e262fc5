"""A progress line a person can follow while a tree runs: cycle, active arm, what runs, e vs e*.

On a terminal the line is redrawn in place; in a log (CI, a pipe) a new line is written each
time the running behavior changes, so the log reads as the story of the run.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from typing import IO


@dataclass(frozen=True)
class ProgressState:
    time_s: float
    cycle: int
    active: str
    running: str  # the running behavior's path below the root, e.g. "cycles/cycle/grasp-tries/plan-and-grasp/grasp/hover-grasp/hover"
    e_mm: float
    e_star_mm: float


class ProgressLine:
    """Writes :class:`ProgressState` updates to a stream, redrawing in place on a TTY."""

    def __init__(self, stream: IO[str] | None = None, enabled: bool = True) -> None:
        self._stream = stream or sys.stderr
        self._tty = self._stream.isatty()
        self._enabled = enabled
        self._last_key: tuple | None = None
        self._width = 0

    def update(self, state: ProgressState) -> None:
        if not self._enabled:
            return
        key = (state.cycle, state.active, state.running)
        if not self._tty and key == self._last_key:
            return
        self._last_key = key
        e = "—" if math.isnan(state.e_mm) else f"{state.e_mm:6.1f}"
        text = (
            f"t {state.time_s:7.2f} s  cycle {state.cycle}  active {state.active:5s}  "
            f"e {e} mm (e* {state.e_star_mm:.1f})  {state.running}"
        )
        if self._tty:
            self._stream.write("\r" + text.ljust(self._width))
            self._width = len(text)
        else:
            self._stream.write(text + "\n")
        self._stream.flush()

    def finish(self, text: str) -> None:
        """End the progress display with a closing line."""
        if not self._enabled:
            return
        self._stream.write(("\r" + " " * self._width + "\r" if self._tty else "") + text + "\n")
        self._stream.flush()
