"""``leobt bench``: the paper's 13 objects x 2 boxes over seeds, in parallel worker processes."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from leobt.backends.registry import DEFAULT_SIMULATOR
from leobt.bench.matrix import run_matrix, write_results
from leobt.catalog import PAPER_BOXES, PAPER_OBJECTS, parse_box, parse_object
from leobt.errors import LeobtError
from leobt.scenario import load_scenario

HELP = "run the paper's experiment matrix (objects x boxes x seeds) and write tables beside the paper's"
DEFAULT_MAX_SIM_TIME_S = 600.0


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--objects", nargs="+", default=list(PAPER_OBJECTS), help="object specs (default: the paper's 13)")
    parser.add_argument("--boxes", nargs="+", default=list(PAPER_BOXES), help="box specs (default: the paper's 2)")
    parser.add_argument("--seeds", type=int, default=10, help="seeds per combination (default 10, as the paper's 10 trials)")
    parser.add_argument("--first-seed", type=int, default=0, metavar="N",
                        help="the first seed (default 0): seeds N .. N+SEEDS-1, e.g. seeds a change was not tuned on")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1, help="parallel worker processes (default: cores)")
    parser.add_argument("--out", type=Path, default=Path("runs/bench"), help="output folder (default runs/bench)")
    parser.add_argument("--tree", type=Path, default=Path("trees/pack.yaml"), help="the tree (default trees/pack.yaml)")
    parser.add_argument("--backend", default=DEFAULT_SIMULATOR, help=f"mujoco or pybullet (default {DEFAULT_SIMULATOR})")
    parser.add_argument("--max-sim-time", type=float, default=DEFAULT_MAX_SIM_TIME_S, metavar="S",
                        help=f"per-run budget of simulated seconds (default {DEFAULT_MAX_SIM_TIME_S:g})")
    parser.add_argument("--scenario", type=Path, metavar="FILE.yaml",
                        help="a scenario file (docs/scenario.md) whose cell and engine options every run takes; "
                             "each run's object, box and seed replace the file's, and --objects may use its materials")


def run(args: argparse.Namespace) -> int:
    cell = load_scenario(args.scenario) if args.scenario is not None else None
    for spec in args.objects:
        parse_object(spec, cell.materials if cell is not None else None)
    for spec in args.boxes:
        parse_box(spec)
    if args.seeds < 1 or args.workers < 1:
        raise LeobtError("--seeds and --workers must be at least 1")
    if args.first_seed < 0:
        raise LeobtError(f"--first-seed must be 0 or more, got {args.first_seed}")
    if not args.tree.is_file():
        raise LeobtError(f"{args.tree}: no such tree file")
    result = run_matrix(args.objects, args.boxes, args.seeds, args.workers, args.out, args.tree,
                        args.backend, args.max_sim_time, args.first_seed, cell)
    first = f" --first-seed {args.first_seed}" if args.first_seed else ""
    scenario = f" --scenario {args.scenario}" if args.scenario is not None else ""
    budget = f" --max-sim-time {args.max_sim_time:g}" if args.max_sim_time != DEFAULT_MAX_SIM_TIME_S else ""
    command = (
        f"leobt bench --objects {' '.join(args.objects)} --boxes {' '.join(args.boxes)} --seeds {args.seeds}{first} "
        f"--workers {args.workers} --backend {args.backend} --tree {args.tree}{scenario}{budget} --out {args.out}"
    )
    write_results(result, args.out, command)
    print(f"wrote {args.out / 'bench.md'}, {args.out / 'bench.json'} and {args.out / 'bench.png'} (packed runs per object and box)")
    rows = result["rows"]
    packed = sum(r["successes"] for r in rows)
    total = sum(r["runs"] for r in rows)
    print(f"packed {packed}/{total} runs; {len(result['refused'])} combinations refused (over capacity)")
    return 0
