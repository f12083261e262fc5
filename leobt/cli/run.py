"""``leobt run TREE.yaml``: pack an object with a tree on a backend, headless by default.

Exit 0 when the object is packed, 1 when the task failed, 2 on bad input (a broken tree, a
bad spec, an object over capacity, a backend that lacks what the tree needs).
"""

from __future__ import annotations

import argparse
from dataclasses import replace
from pathlib import Path

from leobt.backends.registry import DEFAULT_SIMULATOR
from leobt.catalog import parse_box, parse_object
from leobt.errors import LeobtError
from leobt.run.session import RunOptions, run_packing
from leobt.scenario import Scenario, load_scenario

HELP = "run a tree (e.g. trees/pack.yaml) on a backend and pack the object; writes report.json, plots, trace"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("tree", type=Path, help="the tree file, e.g. trees/pack.yaml")
    parser.add_argument("--object", help="object MATERIAL-LENGTH[-WIDTH] in mm, e.g. PEF-972")
    parser.add_argument("--box", help="box LENGTHxWIDTHxHEIGHT in mm, e.g. 270x207x80")
    parser.add_argument("--scenario", type=Path, help="a scenario YAML file (docs/scenario.md); --object/--box override it")
    parser.add_argument("--backend", default=DEFAULT_SIMULATOR, help=f"mujoco, pybullet or ur_rtde (default {DEFAULT_SIMULATOR})")
    parser.add_argument("--seed", type=int, help="seed of the start jitter and camera noise (default: the scenario's, 0)")
    parser.add_argument("--arms", choices=("floating", "ur3"), help="floating grippers (default) or UR3 arms")
    parser.add_argument("--model", choices=("rod", "softbody"),
                        help="the object's model in the simulator (default rod; softbody, Bullet's FEM body, on pybullet only)")
    parser.add_argument("--out", type=Path, help="output folder (default runs/OBJECT_BOX_seedN)")
    parser.add_argument("--gui", action="store_true", help="open the simulator's window")
    parser.add_argument("--record", action="store_true", help="also write an animation of the run (run.gif)")
    parser.add_argument("--max-sim-time", type=float, default=600.0, metavar="S", help="stop after S simulated seconds (600)")
    parser.add_argument("--quiet", action="store_true", help="no progress line")
    robot = parser.add_argument_group("ur_rtde backend")
    robot.add_argument("--calibration", type=Path, help="the cell's calibration YAML (docs/real-robot.md)")
    robot.add_argument("--dry-run", action="store_true", help="connect to no robot: print the command stream, run it on a twin")
    robot.add_argument("--frames", type=Path, help="with --dry-run: play recorded .npz frames instead of the twin's camera")
    robot.add_argument("--twin", default=DEFAULT_SIMULATOR,
                       help=f"with --dry-run: the simulator standing in for the cell (default {DEFAULT_SIMULATOR})")
    robot.add_argument("--record-frames", type=Path, metavar="DIR", help="save every captured frame as .npz in DIR")


def scenario_from_args(args: argparse.Namespace) -> Scenario:
    """The scenario a command asked for: a file, specs, and the overrides given on the line."""
    if args.scenario is not None:
        scenario = load_scenario(args.scenario)
        if args.object:
            scenario = replace(scenario, leo=parse_object(args.object))
        if args.box:
            scenario = replace(scenario, box=parse_box(args.box))
    else:
        if not (args.object and args.box):
            raise LeobtError("give --object and --box (e.g. --object PEF-972 --box 270x207x80) or --scenario FILE.yaml")
        scenario = Scenario(leo=parse_object(args.object), box=parse_box(args.box))
    if args.seed is not None:
        scenario = replace(scenario, seed=args.seed)
    if getattr(args, "arms", None):
        scenario = replace(scenario, arm_model=args.arms)
    if getattr(args, "model", None):
        scenario = replace(scenario, object_model=args.model)
    return scenario


def _backend_options(args: argparse.Namespace) -> dict:
    robot_flags = {"--calibration": args.calibration, "--dry-run": args.dry_run, "--frames": args.frames,
                   "--record-frames": args.record_frames}
    if args.backend != "ur_rtde":
        given = [flag for flag, value in robot_flags.items() if value]
        if given:
            raise LeobtError(f"{', '.join(given)} only apply to --backend ur_rtde")
        return {}
    if args.frames and not args.dry_run:
        raise LeobtError("--frames plays recorded frames in a dry run only: add --dry-run")
    if not args.dry_run and args.calibration is None:
        raise LeobtError("a real run needs --calibration FILE.yaml (see docs/real-robot.md), or use --dry-run")
    return {"calibration": args.calibration, "dry_run": args.dry_run, "frames": args.frames, "twin": args.twin,
            "record_frames": args.record_frames}


def run(args: argparse.Namespace) -> int:
    if not args.tree.is_file():
        raise LeobtError(f"{args.tree}: no such tree file")
    scenario = scenario_from_args(args)
    out = args.out or Path("runs") / f"{scenario.leo.name}_{scenario.box.name}_seed{scenario.seed}"
    options = RunOptions(
        tree=args.tree,
        scenario=scenario,
        backend=args.backend,
        out_dir=out,
        gui=args.gui,
        record=args.record,
        max_sim_time_s=args.max_sim_time,
        progress=not args.quiet,
        backend_options=_backend_options(args),
    )
    result = run_packing(options)
    written = sorted(path.name for path in out.iterdir() if path.is_file())
    print(f"outputs in {out}/: {', '.join(written)}")
    if not result.success and (out / "trace.jsonl").is_file():
        print(f"why: leobt replay {out / 'trace.jsonl'} --story -o {out / 'why.svg'}")
    return result.exit_code
