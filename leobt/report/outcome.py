"""What a packing run found: report.json's content and the data behind its figures.

``success`` is the tree's verdict (nothing outside the box and e converged to e*), checked
against the simulator's ground truth where the backend has it: a tree that claims success
while the true centre line leaves the box is reported as a failure that says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import py_trees
from py_trees.common import Status
from scipy.spatial import cKDTree

from leobt.arms import Arm
from leobt.backends.base import Backend, Capability
from leobt.behaviors.failure import failure_path
from leobt.geometry.shape_difference import ideal_shape_difference, similarity
from leobt.report.plots import plot_final, plot_shape_difference

if TYPE_CHECKING:
    from leobt.run.recording import FrameRecorder
    from leobt.run.session import RunOptions
    from leobt.tree.spec import TreeSpec

_VERSIONED = ("leobt", "py_trees", "numpy", "scipy", "open3d-cpu", "pybullet", "mujoco", "ruckig", "ur_rtde")
OUTSIDE_TOLERANCE_M = 0.005  # how far the true centre line may pass the inner walls (the rod's own radius is inside)


def versions() -> dict[str, str]:
    """Installed versions of leobt and the libraries a run depends on."""
    found = {}
    for name in _VERSIONED:
        try:
            found[name] = version(name)
        except PackageNotFoundError:
            continue
    return found


@dataclass
class RunRecord:
    """What the runner gathers while the tree runs (from the blackboard) and when it ends."""

    options: RunOptions
    spec: TreeSpec
    cycle: int = 0
    active: str = "—"
    e_mm: float = float("nan")
    first_length_m: float = float("nan")
    first_width_m: float = float("nan")
    stop_reason: str = ""
    ticks: int = 0
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    root_status: Status = Status.INVALID
    root_message: str = ""
    wrist_turn_rad: dict[str, float] = field(default_factory=dict)

    def observe_wrists(self, backend: Backend) -> None:
        """The farthest each arm's commanded θ has turned from its home θ, as wound: what a
        real wrist, its joint limit and its gripper's cable would have to follow."""
        for arm in Arm:
            turn = abs(backend.commanded_pose(arm).theta - backend.home_pose(arm).theta)
            self.wrist_turn_rad[arm.value] = max(self.wrist_turn_rad.get(arm.value, 0.0), turn)

    def observe_blackboard(self) -> None:
        """Read the planner's state: cycle, active arm, the latest e and the first estimates."""
        storage = py_trees.blackboard.Blackboard.storage
        self.cycle = int(storage.get("/cycle", self.cycle) or 0)
        active = storage.get("/active")
        self.active = getattr(active, "value", self.active)
        history = storage.get("/history") or []
        if history:
            self.e_mm = history[-1].e * 1e3
        perception = storage.get("/perception")
        if perception is not None and math.isnan(self.first_length_m):
            self.first_length_m, self.first_width_m = perception.length_m, perception.width_m


@dataclass
class Outcome:
    report: dict[str, Any]
    template: Any = None
    perception: Any = None
    true_centreline: np.ndarray | None = None
    history: list[dict[str, Any]] = field(default_factory=list)

    def summary_line(self) -> str:
        r = self.report
        verdict = "packed" if r["success"] else "FAILED"
        e = "—" if r["e_final_mm"] is None else f"{r['e_final_mm']:.1f}"
        text = (
            f"{verdict}: {r['object']} in {r['box']} on {r['backend']} after {r['cycles']} "
            f"cycle{'' if r['cycles'] == 1 else 's'}, e {e} mm (e* {r['e_star_mm']:.1f}), "
            f"{r['sim_time_s']:.1f} s simulated in {r['wall_time_s']:.1f} s"
        )
        return text if r["success"] else f"{text}: {r['reason']}"


def _failure_reason(root: py_trees.behaviour.Behaviour) -> str:
    """Follow the failed children down from the root to the node whose failure ended the run."""
    path, message = failure_path(root)
    return f"{'/'.join(path)}: {message}" if message else "/".join(path)


def _mm(value: float) -> float | None:
    return None if value is None or math.isnan(value) else round(value * 1e3, 3)


def collect_outcome(record: RunRecord, backend: Backend, root: py_trees.behaviour.Behaviour) -> Outcome:
    """The report of a finished (or stopped) run."""
    options, scenario = record.options, record.options.scenario
    storage = py_trees.blackboard.Blackboard.storage
    template, perception = storage.get("/template"), storage.get("/perception")
    history = [
        {"cycle": i, "e_in_mm": _mm(h.e_in), "e_out_mm": _mm(h.e_out), "e_mm": _mm(h.e), "s": h.s, "m": h.m}
        for i, h in enumerate(storage.get("/history") or [])
    ]
    tree_success = record.root_status == Status.SUCCESS and not record.stop_reason
    reason = record.stop_reason or ("" if tree_success else _failure_reason(root))
    fault = backend.fault()
    if fault is not None and fault.message not in reason:
        reason = f"{reason} (backend fault: {fault})" if reason else f"backend fault: {fault}"
    report: dict[str, Any] = {
        "success": tree_success,
        "reason": reason,
        "object": scenario.leo.name,
        "box": scenario.box.name,
        "backend": options.backend,
        "tree": str(options.tree),
        "seed": scenario.seed,
        "cycles": record.cycle,
        "e_star_mm": round(ideal_shape_difference(scenario.leo.section) * 1e3, 3),
        "e_final_mm": history[-1]["e_mm"] if history else None,
        "history": history,
        "length_mm": _mm(record.first_length_m),
        "width_mm": _mm(record.first_width_m),
        "length_true_mm": round(scenario.leo.length_m * 1e3, 3),
        "width_true_mm": round(scenario.leo.width_m * 1e3, 3),
        "similarity_mean_mm": None,
        "similarity_var_mm2": None,
        "similarity_3sigma_pct": None,
        "sim_time_s": round(record.sim_time_s, 3),
        "wall_time_s": round(record.wall_time_s, 3),
        "real_time_factor": round(record.sim_time_s / record.wall_time_s, 3) if record.wall_time_s > 0 else None,
        "ticks": record.ticks,
        "max_wrist_turn_deg": {arm: round(math.degrees(turn), 1) for arm, turn in record.wrist_turn_rad.items()},
        "versions": versions(),
    }
    if perception is not None and template is not None and len(perception.inside_points):
        sim = similarity(perception.inside_points, template.points)
        report["similarity_mean_mm"] = round(sim.mean * 1e3, 3)
        report["similarity_var_mm2"] = round(sim.variance * 1e6, 4)
        report["similarity_3sigma_pct"] = round(sim.within_3_sigma * 100, 2)
    true_centreline = None
    if Capability.GROUND_TRUTH in backend.capabilities and fault is None:
        true_centreline = backend.true_centreline()
        outside = backend.box.outside_m(true_centreline)
        report["ground_truth"] = {"max_outside_box_mm": round(outside * 1e3, 2)}
        if template is not None:
            gaps = cKDTree(template.points).query(true_centreline)[0]
            report["ground_truth"]["centreline_to_template_mean_mm"] = round(float(gaps.mean()) * 1e3, 2)
        if tree_success and outside > OUTSIDE_TOLERANCE_M:
            report["success"] = False
            report["reason"] = (
                f"the tree succeeded but the true centre line leaves the box by {outside * 1e3:.1f} mm: "
                "perception missed part of the object"
            )
    return Outcome(report=report, template=template, perception=perception, true_centreline=true_centreline, history=history)


def write_outputs(outcome: Outcome, out_dir: Path, recorder: FrameRecorder | None) -> None:
    """shape_difference.png, final.png and, when recorded, the animation."""
    r = outcome.report
    title = f"{r['object']} in {r['box']} ({r['backend']}, seed {r['seed']})"
    if outcome.history:
        plot_shape_difference(outcome.history, r["e_star_mm"], out_dir / "shape_difference.png", title)
    if outcome.template is not None:
        inside = outcome.perception.inside_points if outcome.perception is not None else np.empty((0, 3))
        outside = outcome.perception.outside_points if outcome.perception is not None else np.empty((0, 3))
        plot_final(outcome.template, inside, outside, out_dir / "final.png", title, outcome.true_centreline)
    if recorder is not None:
        recorder.write(out_dir / "run.gif", title)
