"""The paper's experiment matrix in simulation: objects x boxes x seeds, runs in worker processes.

Combinations over capacity are reported as refused, not run. Each run writes its own folder
(report.json, plots, trace) under ``OUT/runs/``; the matrix writes ``OUT/bench.json`` and
``OUT/bench.md`` with the tables next to the paper's.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from leobt.backends.registry import DEFAULT_SIMULATOR
from leobt.bench.paper_tables import ACCURACY, SIMILARITY
from leobt.bench.plot import plot_success
from leobt.catalog import Material, parse_box, parse_object
from leobt.geometry.template import capacity_m
from leobt.report.outcome import versions
from leobt.scenario import Scenario


@dataclass(frozen=True)
class Job:
    object_spec: str
    box_spec: str
    seed: int
    tree: Path
    backend: str
    out_dir: Path
    max_sim_time_s: float
    cell: Scenario | None = None  # the scenario whose cell and engine options every run shares


def _run_job(job: Job) -> dict[str, Any]:
    """One packing run in a worker process; a crash is reported, never raised."""
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    from leobt.errors import LeobtError
    from leobt.run.session import RunOptions, run_packing

    leo, box = parse_object(job.object_spec, job.cell.materials if job.cell else None), parse_box(job.box_spec)
    cell = job.cell if job.cell is not None else Scenario(leo=leo, box=box)
    scenario = replace(cell, leo=leo, box=box, seed=job.seed)
    options = RunOptions(tree=job.tree, scenario=scenario, backend=job.backend, out_dir=job.out_dir,
                         max_sim_time_s=job.max_sim_time_s, progress=False)
    try:
        return run_packing(options).report
    except LeobtError as error:
        return {"success": False, "reason": str(error), "object": scenario.leo.name, "box": scenario.box.name,
                "seed": job.seed, "error": True}
    except Exception as error:  # a bench reports every run, so one crash must not end it
        return {"success": False, "reason": f"crash: {type(error).__name__}: {error}", "object": scenario.leo.name,
                "box": scenario.box.name, "seed": job.seed, "error": True}


def fits(object_spec: str, box_spec: str, materials: dict[str, Material] | None = None) -> bool:
    """Whether the object fits the box's Spiral (its length within the capacity); ``materials``:
    the codes its spec may use (default: the catalog's)."""
    leo, box = parse_object(object_spec, materials), parse_box(box_spec)
    return leo.width_m < box.width_m and leo.length_m <= capacity_m(box, leo.width_m) + 1e-9


def _progress(done: int, total: int, started: float, last: dict[str, Any]) -> None:
    width = 30
    filled = int(width * done / total) if total else width
    elapsed = time.perf_counter() - started
    eta = elapsed / done * (total - done) if done else float("nan")
    verdict = "ok" if last.get("success") else "FAILED"
    line = (
        f"[{'#' * filled}{'.' * (width - filled)}] {done}/{total}  {elapsed:6.0f} s elapsed, "
        f"~{eta:4.0f} s left  last: {last.get('object')} {last.get('box')} seed {last.get('seed')} {verdict}"
    )
    # redrawn in place on a terminal; one line per finished run in a log
    sys.stderr.write(f"\r{line}   " if sys.stderr.isatty() else line + "\n")
    sys.stderr.flush()


def run_matrix(
    objects: list[str], boxes: list[str], seeds: int, workers: int, out_dir: Path, tree: Path,
    backend: str = DEFAULT_SIMULATOR, max_sim_time_s: float = 600.0, first_seed: int = 0, cell: Scenario | None = None,
) -> dict[str, Any]:
    """Run every fitting combination for ``seeds`` seeds from ``first_seed`` on; returns what
    bench.json holds. A run is deterministic per seed, so seeds no change was tuned on (say
    10-19 after tuning on 0-9) measure a change without the selection of the ones it was tried on.
    ``cell``: a scenario (arms, camera, engine options) each run takes, with its own object,
    box and seed."""
    materials = cell.materials if cell is not None else None
    refused = [(o, b) for o in objects for b in boxes if not fits(o, b, materials)]
    jobs = [
        Job(o, b, seed, tree, backend, out_dir / "runs" / f"{o}_{b}_seed{seed}", max_sim_time_s, cell)
        for o in objects for b in boxes if fits(o, b, materials) for seed in range(first_seed, first_seed + seeds)
    ]
    reports: list[dict[str, Any]] = []
    started = time.perf_counter()
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(_run_job, job) for job in jobs]
        for future in as_completed(futures):
            reports.append(future.result())
            _progress(len(reports), len(jobs), started, reports[-1])
    if sys.stderr.isatty():
        sys.stderr.write("\n")
    rows = [summarise(o, b, [r for r in reports if _key(r) == (parse_object(o, materials).name, parse_box(b).name)])
            for o in objects for b in boxes if fits(o, b, materials)]
    return {
        "backend": backend, "tree": str(tree), "seeds": seeds, "first_seed": first_seed, "wall_time_s": round(time.perf_counter() - started, 1),
        "versions": versions(),
        "rows": rows, "refused": [{"object": o, "box": b} for o, b in refused], "runs": reports,
    }


def _key(report: dict[str, Any]) -> tuple[str, str]:
    return report.get("object", ""), report.get("box", "")


def _mean_sd(values: list[float]) -> tuple[float | None, float | None]:
    values = [v for v in values if v is not None and not math.isnan(v)]
    if not values:
        return None, None
    return float(np.mean(values)), float(np.std(values))


def summarise(object_spec: str, box_spec: str, reports: list[dict[str, Any]]) -> dict[str, Any]:
    """One table row: estimate accuracy, similarity, success rate, cycles, time, and the
    furthest a wrist turned from its home θ in a packed run (what a real cell must allow)."""
    length_pct = [r["length_mm"] / r["length_true_mm"] * 100 for r in reports if r.get("length_mm")]
    width_pct = [r["width_mm"] / r["width_true_mm"] * 100 for r in reports if r.get("width_mm")]
    packed = [r for r in reports if r.get("success")]
    return {
        "object": object_spec, "box": box_spec, "runs": len(reports), "successes": len(packed),
        "length_pct": _mean_sd(length_pct), "width_pct": _mean_sd(width_pct),
        "similarity_mean_mm": _mean_sd([r.get("similarity_mean_mm") for r in packed])[0],
        "similarity_var_mm2": _mean_sd([r.get("similarity_var_mm2") for r in packed])[0],
        "similarity_3sigma_pct": _mean_sd([r.get("similarity_3sigma_pct") for r in packed])[0],
        "cycles": _mean_sd([r.get("cycles") for r in packed])[0],
        "wall_time_s": _mean_sd([r.get("wall_time_s") for r in reports])[0],
        "sim_time_s": _mean_sd([r.get("sim_time_s") for r in reports])[0],
        "max_wrist_turn_deg": max((max(r["max_wrist_turn_deg"].values()) for r in packed if r.get("max_wrist_turn_deg")), default=None),
        "failures": sorted({r.get("reason", "") for r in reports if not r.get("success")})[:3],
    }


def ending_node(reason: str) -> str:
    """What ended a failed run, from its reason: "backend fault", or the failing node's name (the
    last part of its path: next_cycle, e_converged, close, ...)."""
    if "backend fault" in reason:
        return "backend fault"
    path = reason.partition(": ")[0]
    return path.rsplit("/", 1)[-1] or "unknown"


def failures_by_ending(runs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The failed runs grouped by what ended them, most first: how many, in which combinations
    (with their counts), and one run's reason as an example."""
    groups: dict[str, list[dict[str, Any]]] = {}
    for run in runs:
        if not run.get("success"):
            groups.setdefault(ending_node(run.get("reason", "")), []).append(run)
    rows = []
    for node, failed in sorted(groups.items(), key=lambda item: (-len(item[1]), item[0])):
        pairs: dict[str, int] = {}
        for run in failed:
            pair = f"{run.get('object', '?')} in {run.get('box', '?')}"
            pairs[pair] = pairs.get(pair, 0) + 1
        rows.append({"node": node, "runs": len(failed), "pairs": pairs, "example": failed[0].get("reason", "")})
    return rows


def _fmt(value: float | None, digits: int = 1) -> str:
    return "—" if value is None else f"{value:.{digits}f}"


def _pm(pair: tuple[float | None, float | None]) -> str:
    mean, sd = pair
    return "—" if mean is None else f"{mean:.2f} ± {sd:.2f}"


def seeds_label(result: dict[str, Any]) -> str:
    """How many seeds per combination, and which when they do not start at 0."""
    first, count = result.get("first_seed", 0), result["seeds"]
    return f"{count} seeds per combination" + (f", {first}-{first + count - 1}" if first else "")


def markdown(result: dict[str, Any], command: str) -> str:
    """The bench's tables beside the paper's, as Markdown."""
    lines = [f"# Experiment matrix ({result['backend']}, {seeds_label(result)})", "",
             f"Made by `{command}` in {result['wall_time_s']:.0f} s.", "",
             "Versions (a run is deterministic per seed on these; other releases of the engines take other paths): "
             + ", ".join(f"{name} {release}" for name, release in result.get("versions", {}).items()) + ".", "",
             "## Geometry estimates (% of ground truth, mean ± sd over the runs' first observation)", "",
             "| object | box | length % | paper length % | width % | paper width % |", "| --- | --- | --- | --- | --- | --- |"]
    for row in result["rows"]:
        paper = ACCURACY.get(row["object"])
        paper_l = f"{paper[0]:.2f} ± {paper[1]:.2f}" if paper else "—"
        paper_w = f"{paper[2]:.2f} ± {paper[3]:.2f}" if paper else "—"
        lines.append(f"| {row['object']} | {row['box']} | {_pm(row['length_pct'])} | {paper_l} | {_pm(row['width_pct'])} | {paper_w} |")
    lines += ["", "## Packing: success, cycles, similarity of the packed object to the template", "",
              "wrist °: the furthest either wrist turned from its home θ in a packed run (the ur_rtde "
              "backend refuses a motion past `max_wrist_turn_deg`, 360 by default).", "",
              "| object | box | packed | cycles | μ (mm) | paper μ | σ² (mm²) | paper σ² | 3-σ % | paper 3-σ % | wall s/run | sim s/run | wrist ° |",
              "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for row in result["rows"]:
        paper = SIMILARITY.get(row["object"])
        p_mu, p_var, p_ci = (f"{paper[0]:.1f}", f"{paper[1]:.3f}", f"{paper[2]:.2f}") if paper else ("—",) * 3
        lines.append(
            f"| {row['object']} | {row['box']} | {row['successes']}/{row['runs']} | {_fmt(row['cycles'])} | "
            f"{_fmt(row['similarity_mean_mm'])} | {p_mu} | {_fmt(row['similarity_var_mm2'], 3)} | {p_var} | "
            f"{_fmt(row['similarity_3sigma_pct'], 2)} | {p_ci} | {_fmt(row['wall_time_s'])} | {_fmt(row['sim_time_s'])} | "
            f"{_fmt(row.get('max_wrist_turn_deg'), 0)} |"
        )
    if result["refused"]:
        lines += ["", "## Refused (longer than the box's Spiral capacity)", ""]
        lines += [f"- {r['object']} in {r['box']}" for r in result["refused"]]
    endings = failures_by_ending(result["runs"])
    if endings:
        lines += ["", "## What ended the failed runs", "",
                  "| ended by | runs | combinations (runs) | one of them |", "| --- | --- | --- | --- |"]
        for ending in endings:
            pairs = ", ".join(f"{pair} ({count})" for pair, count in ending["pairs"].items())
            example = ending["example"].partition(": ")[2] or ending["example"]
            lines.append(f"| {ending['node']} | {ending['runs']} | {pairs} | {example[:140].replace('|', '/')} |")
    failures = [(row["object"], row["box"], reason) for row in result["rows"] for reason in row["failures"]]
    if failures:
        lines += ["", "## Why runs failed (up to three reasons per combination)", ""]
        lines += [f"- {o} in {b}: {reason}" for o, b, reason in failures]
    return "\n".join(lines) + "\n"


def write_results(result: dict[str, Any], out_dir: Path, command: str) -> None:
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "bench.json").write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
    (out_dir / "bench.md").write_text(markdown(result, command), encoding="utf-8")
    plot_success(result, out_dir / "bench.png", f"packed runs ({result['backend']}, {seeds_label(result)})")
