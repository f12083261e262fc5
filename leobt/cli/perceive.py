"""``leobt perceive FRAME.npz --box 270x207x80``: the object's length, width and skeleton."""

from __future__ import annotations

import argparse
import json

from leobt.catalog import parse_box
from leobt.perception import DepthFrame, PerceptionConfig, perceive

HELP = "estimate an object's length, width and ordered skeleton from a top-view depth frame (.npz)"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("frame", help="npz with depth (H x W, m), K (3 x 3), T_box_camera (4 x 4)")
    parser.add_argument("--box", required=True, help="box LENGTHxWIDTHxHEIGHT in mm, e.g. 270x207x80")
    parser.add_argument("--method", choices=("auto", "polar", "graph"), default="auto", help="skeleton method")
    parser.add_argument("--json", action="store_true", help="print one JSON object, with skeleton_mm")
    parser.add_argument("--plot", metavar="FILE.png", help="draw the cloud, boundaries and skeleton from above")
    parser.add_argument("--ply", metavar="FILE.ply", help="write P, the outside points and P^O as a coloured point cloud")


def run(args: argparse.Namespace) -> int:
    """Perceive one frame; exit 0 when the object was measured, 1 when the frame shows none."""
    box = parse_box(args.box)
    frame = DepthFrame.load_npz(args.frame)
    result = perceive(frame, box, PerceptionConfig(method=args.method))
    if args.plot:
        from leobt.perception.plot import plot_top_view

        plot_top_view(result, box, args.plot)
    if args.ply:
        from leobt.perception.export import write_ply

        write_ply(result, args.ply)
    report = {
        "ok": result.ok,
        "reason": result.reason,
        "method": result.method,
        "length_mm": round(result.length_m * 1e3, 1) if result.ok else None,
        "width_mm": round(result.width_m * 1e3, 1) if result.ok else None,
        "skeleton_points": len(result.skeleton),
        "inside_points": len(result.inside_points),
        "outside_points": len(result.outside_points),
    }
    if args.json:
        report["skeleton_mm"] = [[round(v * 1e3, 1) for v in point] for point in result.skeleton]
        print(json.dumps(report))
    elif result.ok:
        print(
            f"length_mm {report['length_mm']}  width_mm {report['width_mm']}  "
            f"skeleton_points {report['skeleton_points']}  inside_points {report['inside_points']}  "
            f"method {result.method}"
        )
    else:
        print(f"no measurement: {result.reason}")
    return 0 if result.ok else 1
