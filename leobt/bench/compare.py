"""Two benches side by side, run by run: what a change to a tree, the code or an engine option
gained and lost.

Runs are matched by object, box and seed. A run is deterministic per seed on one machine's
engine builds, so a run that ends otherwise, or takes another number of ticks, was changed by
what differs between the two benches; one that ends alike in as many ticks took the same path.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from leobt.bench.matrix import ending_node, seeds_label
from leobt.errors import LeobtError
from leobt.plots import plt

OUTCOMES = ("gained", "lost", "packed in both", "failed in both", "only before", "only after")
TOLERANCE_RATIO = 1.25  # e_final/e* where trees/pack.yaml's e_converged stops counting a run packed (25 %)


@dataclass(frozen=True)
class RunPair:
    """One object, box and seed as the two benches ran it (None: that bench did not run it)."""

    object: str
    box: str
    seed: int
    before: dict[str, Any] | None
    after: dict[str, Any] | None

    @property
    def name(self) -> str:
        return f"{self.object} in {self.box}, seed {self.seed}"

    @property
    def outcome(self) -> str:
        """One of OUTCOMES."""
        if self.before is None:
            return "only after"
        if self.after is None:
            return "only before"
        packed = bool(self.before.get("success")), bool(self.after.get("success"))
        return {(False, True): "gained", (True, False): "lost", (True, True): "packed in both"}.get(packed, "failed in both")

    @property
    def same_path(self) -> bool:
        """Both ran it, and it ended alike: as many cycles and ticks, the same e and reason."""
        if self.before is None or self.after is None:
            return False
        keys = ("success", "cycles", "ticks", "e_final_mm", "reason")
        return all(self.before.get(key) == self.after.get(key) for key in keys)

    @property
    def e_change_mm(self) -> float | None:
        """e_final after less before, for a run both benches packed."""
        if self.outcome != "packed in both":
            return None
        return float(self.after["e_final_mm"]) - float(self.before["e_final_mm"])


@dataclass(frozen=True)
class Comparison:
    """The two benches' results and their runs paired."""

    before: dict[str, Any]
    after: dict[str, Any]
    pairs: list[RunPair]

    def of(self, outcome: str) -> list[RunPair]:
        return [pair for pair in self.pairs if pair.outcome == outcome]

    @property
    def common(self) -> list[RunPair]:
        """The runs both benches ran."""
        return [pair for pair in self.pairs if pair.before is not None and pair.after is not None]


def load_bench(path: Path) -> dict[str, Any]:
    """A bench's bench.json, given it or the folder ``leobt bench --out`` wrote it to."""
    file = path / "bench.json" if path.is_dir() else path
    if not file.is_file():
        raise LeobtError(f"{path}: no bench.json there (give a `leobt bench --out` folder or its bench.json)")
    try:
        result = json.loads(file.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise LeobtError(f"{file}: not a bench.json ({error})") from None
    if not isinstance(result, dict) or not isinstance(result.get("runs"), list):
        raise LeobtError(f"{file}: not a bench.json (no list of runs)")
    return result


def _by_run(result: dict[str, Any]) -> dict[tuple[str, str, int], dict[str, Any]]:
    return {(run.get("object", "?"), run.get("box", "?"), int(run.get("seed", -1))): run for run in result["runs"]}


def compare(before: dict[str, Any], after: dict[str, Any]) -> Comparison:
    """Pair the runs of two benches by object, box and seed, in the order the benches ran them;
    refused when they have no run in common."""
    first, second = _by_run(before), _by_run(after)
    keys = list(dict.fromkeys([*first, *second]))
    pairs = [RunPair(o, b, seed, first.get((o, b, seed)), second.get((o, b, seed))) for o, b, seed in keys]
    comparison = Comparison(before, after, pairs)
    if not comparison.common:
        raise LeobtError("the two benches have no run in common (the same object, box and seed)")
    return comparison


def _ending(run: dict[str, Any]) -> str:
    """A run's end in a few words: packed with its cycles and e, or what failed and why."""
    if run.get("success"):
        cycles = run.get("cycles")
        return f"packed, {cycles} cycle{'' if cycles == 1 else 's'}, e {run.get('e_final_mm', float('nan')):.1f} mm"
    reason = run.get("reason", "")
    message = reason.partition(": ")[2] or reason
    ending = ending_node(reason)
    said = message if message.startswith(ending) else f"{ending}: {message}"  # a backend fault names itself
    return said[:130].replace("|", "/")


def _packed(pairs: list[RunPair], side: str) -> int:
    return sum(bool(getattr(pair, side) and getattr(pair, side).get("success")) for pair in pairs)


def _time_ratio(comparison: Comparison) -> str:
    """After's wall time as a multiple of before's, when both benches ran the same runs."""
    before, after = comparison.before.get("wall_time_s"), comparison.after.get("wall_time_s")
    if len(comparison.common) != len(comparison.pairs) or not before or after is None:
        return ""
    return f" ({after / before:.2f}× before's)"


def _label(result: dict[str, Any]) -> str:
    return f"{result.get('backend', '?')}, {seeds_label(result)}, {result.get('tree', '?')}"


def markdown(comparison: Comparison, before_name: str, after_name: str) -> str:
    """The comparison as Markdown: totals, the combinations whose counts moved, every run gained
    or lost with how it ended on each side, and how e moved where both packed."""
    before, after, common = comparison.before, comparison.after, comparison.common
    gained, lost = comparison.of("gained"), comparison.of("lost")
    both = comparison.of("packed in both")
    moved = [pair for pair in common if pair.outcome in ("packed in both", "failed in both") and not pair.same_path]
    lines = [f"# {before_name} → {after_name}", "",
             f"- before: {_label(before)}, {before.get('wall_time_s', float('nan')):.0f} s",
             f"- after: {_label(after)}, {after.get('wall_time_s', float('nan')):.0f} s{_time_ratio(comparison)}", "",
             f"**{_packed(common, 'before')} → {_packed(common, 'after')} of the {len(common)} runs both ran pack**: "
             f"{len(gained)} gained, {len(lost)} lost, {len(common) - len(gained) - len(lost)} ending as before "
             f"({len(moved)} of them on another path: other cycles, ticks, e or reason)."]
    changes = [pair.e_change_mm for pair in both]
    if changes:
        spread = np.abs(changes)
        lines.append(f"Packed in both: {len(both)} runs, e after − before median {np.median(changes):+.2f} mm, "
                     f"largest change {float(spread.max()):.2f} mm.")
    only = {side: len(comparison.of(f"only {side}")) for side in ("before", "after")}
    if any(only.values()):
        lines.append(f"Run by one bench only: {only['before']} before, {only['after']} after (not counted above).")
    versions = sorted(name for name in set(before.get("versions", {})) | set(after.get("versions", {}))
                      if before.get("versions", {}).get(name) != after.get("versions", {}).get(name))
    if versions:
        lines.append("Versions that differ (a run's path depends on them): " + ", ".join(
            f"{name} {before.get('versions', {}).get(name, '—')} → {after.get('versions', {}).get(name, '—')}" for name in versions) + ".")
    combos: dict[tuple[str, str], list[RunPair]] = {}
    for pair in common:
        combos.setdefault((pair.object, pair.box), []).append(pair)
    counts = [(key, _packed(pairs, "before"), _packed(pairs, "after"), len(pairs)) for key, pairs in combos.items()]
    changed = [count for count in counts if count[1] != count[2]]
    if changed:
        lines += ["", "## Combinations whose count changed", "", "| object | box | before | after |", "| --- | --- | --- | --- |"]
        lines += [f"| {o} | {b} | {n_before}/{n} | {n_after}/{n} |" for (o, b), n_before, n_after, n in changed]
    for title, runs in (("Gained", gained), ("Lost", lost)):
        if runs:
            lines += ["", f"## {title}", "", "| run | before | after |", "| --- | --- | --- |"]
            lines += [f"| {pair.name} | {_ending(pair.before)} | {_ending(pair.after)} |" for pair in runs]
    return "\n".join(lines) + "\n"


def plot_comparison(comparison: Comparison, path: str | Path, title: str) -> None:
    """Each run both benches ran as a point: e_final/e* before across, after up, on log axes (a
    failed run's e can be 25 e*), coloured by outcome; the dashed lines are pack.yaml's tolerance."""
    colours = {"gained": "tab:green", "lost": "tab:red", "packed in both": "tab:blue", "failed in both": "0.6"}
    fig, ax = plt.subplots(figsize=(5.6, 5.2), layout="constrained")
    for outcome, colour in colours.items():
        points = [(_ratio(pair.before), _ratio(pair.after)) for pair in comparison.of(outcome)]
        points = [point for point in points if all(math.isfinite(v) and v > 0 for v in point)]
        if points:
            xy = np.array(points)
            ax.scatter(xy[:, 0], xy[:, 1], s=14, color=colour, label=f"{outcome} ({len(points)})", alpha=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    low, high = min(ax.get_xlim()[0], ax.get_ylim()[0]), max(ax.get_xlim()[1], ax.get_ylim()[1])
    ax.plot([low, high], [low, high], color="0.3", lw=0.8, ls=":")
    ax.set_xlim(low, high)
    ax.set_ylim(low, high)
    ax.axvline(TOLERANCE_RATIO, color="0.5", lw=0.8, ls="--")
    ax.axhline(TOLERANCE_RATIO, color="0.5", lw=0.8, ls="--")
    ax.set_xlabel("e_final / e* before")
    ax.set_ylabel("e_final / e* after")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=8, loc="upper left")
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _ratio(run: dict[str, Any] | None) -> float:
    if run is None or run.get("e_final_mm") is None or not run.get("e_star_mm"):
        return float("nan")
    return float(run["e_final_mm"]) / float(run["e_star_mm"])
