"""One packing run: load and check the tree, start the backend, tick until the tree ends.

The order is the one a user needs to trust a run: the tree is validated and the object's
capacity checked before any engine starts; the backend's capabilities are checked against
the tree; then the tree is ticked, one backend step (one control period) after each tick,
until the root ends, the backend faults, or the simulated-time budget runs out. Every node
status change goes to the trace; the outputs are written even when the run fails.
"""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import py_trees
from py_trees.common import Status

from leobt.backends.registry import DEFAULT_SIMULATOR, backend_capabilities, create_backend
from leobt.behaviors.context import RunContext
from leobt.geometry.shape_difference import ideal_shape_difference
from leobt.geometry.template import spiral_template
from leobt.report.outcome import RunRecord, collect_outcome, write_outputs
from leobt.run.progress import ProgressLine, ProgressState
from leobt.run.recording import FrameRecorder
from leobt.run.trace import TraceRecorder
from leobt.run.traced_tree import tree_sources
from leobt.scenario import Scenario
from leobt.tree.builder import build_tree, check_capabilities
from leobt.tree.loader import load_tree


@dataclass
class RunOptions:
    """What ``leobt run`` was asked to do."""

    tree: Path
    scenario: Scenario
    backend: str = DEFAULT_SIMULATOR
    out_dir: Path | None = None
    gui: bool = False
    record: bool = False
    max_sim_time_s: float = 600.0
    progress: bool = True
    backend_options: dict[str, Any] = field(default_factory=dict)


@dataclass
class RunResult:
    success: bool
    report: dict[str, Any]

    @property
    def exit_code(self) -> int:
        return 0 if self.success else 1


def _running_path(root: py_trees.behaviour.Behaviour) -> str:
    """The deepest running node's path below the root, e.g. 'cycles/cycle/grasp-tries/plan-and-grasp/grasp/hover-grasp/hover'."""
    tip = root.tip()
    names = []
    while tip is not None and tip is not root:
        names.append(tip.name)
        tip = tip.parent
    return "/".join(reversed(names))


def run_packing(options: RunOptions) -> RunResult:
    """Run a tree on a backend and write its outputs; user errors raise LeobtError before it starts."""
    scenario = options.scenario
    spec = load_tree(options.tree)
    spiral_template(scenario.box, scenario.leo)  # an object over capacity is refused here
    check_capabilities(spec, backend_capabilities(options.backend), f"backend {options.backend!r}")
    tree = build_tree(spec)
    py_trees.blackboard.Blackboard.clear()
    out_dir = options.out_dir
    if out_dir is not None:
        out_dir.mkdir(parents=True, exist_ok=True)
    progress = ProgressLine(enabled=options.progress)
    e_star_mm = ideal_shape_difference(scenario.leo.section) * 1e3
    wall_start = time.perf_counter()
    backend = create_backend(options.backend, scenario, gui=options.gui, **options.backend_options)
    record = RunRecord(options=options, spec=spec)
    trace_stream = (out_dir / "trace.jsonl").open("w", encoding="utf-8") if out_dir else open(os.devnull, "w")
    recorder = FrameRecorder(backend, period_s=0.5) if options.record else None
    try:
        tree.setup(context=RunContext(backend=backend, scenario=scenario))
        trace = TraceRecorder(
            trace_stream,
            tree.root,
            {"tree": str(options.tree.resolve()), "object": scenario.leo.name, "box": scenario.box.name,
             "backend": options.backend, "seed": scenario.seed, **tree_sources(spec)},
        )
        ticks = 0
        while True:
            tree.tick()
            ticks += 1
            now = backend.time()
            trace.record(ticks, now)
            record.observe_blackboard()
            record.observe_wrists(backend)
            if recorder is not None:
                recorder.maybe_capture(now)
            progress.update(
                ProgressState(now, record.cycle, record.active, _running_path(tree.root), record.e_mm, e_star_mm)
            )
            if tree.root.status in (Status.SUCCESS, Status.FAILURE):
                break
            fault = backend.fault()
            if fault is not None:  # named after the node that was running, as a failed node's reason is
                running = _running_path(tree.root)
                record.stop_reason = f"{tree.root.name}{'/' + running if running else ''}: backend fault: {fault}"
                break
            if now >= options.max_sim_time_s:
                record.stop_reason = f"the run exceeded its budget of {options.max_sim_time_s:g} s of simulated time"
                break
            backend.step()
        if tree.root.status == Status.RUNNING:
            tree.interrupt()  # halts every running motion through terminate()
            trace.record(ticks, backend.time())
        record.ticks = ticks
        record.sim_time_s = backend.time()
        record.wall_time_s = time.perf_counter() - wall_start
        record.root_status = tree.root.status
        record.root_message = tree.root.feedback_message
        outcome = collect_outcome(record, backend, tree.root)
    finally:
        trace_stream.close()
        backend.close()
    if out_dir is not None:
        write_outputs(outcome, out_dir, recorder)
        (out_dir / "report.json").write_text(json.dumps(outcome.report, indent=2) + "\n", encoding="utf-8")
    progress.finish(outcome.summary_line())
    return RunResult(success=bool(outcome.report["success"]), report=outcome.report)

