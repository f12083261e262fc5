"""``leobt template``: the Spiral for an object in a box, its capacity and the planned cycles."""

from __future__ import annotations

import argparse
import json

from leobt.arms import Arm
from leobt.catalog import parse_box, parse_object
from leobt.errors import LeobtError
from leobt.geometry.reference_points import ReferenceParameters, placing_index, reference_points
from leobt.geometry.shape_difference import ideal_shape_difference
from leobt.geometry.template import Template, spiral_template

HELP = "print the Spiral template of an object in a box: capacity, semicircles, planned cycles"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--box", required=True, help="box LENGTHxWIDTHxHEIGHT in mm, e.g. 270x207x80")
    parser.add_argument("--object", required=True, help="object MATERIAL-LENGTH[-WIDTH] in mm, e.g. PEF-972")
    parser.add_argument("--points", type=int, default=150, help="template points M (default 150)")
    parser.add_argument("--delta-l-mm", type=float, default=50.0, help="δ_l, placing distance from j_B (mm)")
    parser.add_argument("--delta-f-mm", type=float, default=100.0, help="δ_f, fixing distance from p^L (mm)")
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of text")
    parser.add_argument("--plot", metavar="FILE.png", help="draw the template in the box outline")


def planned_placements(template: Template, params: ReferenceParameters) -> list[tuple[Arm, int, int]]:
    """The (arm, k, f) of each cycle when the object follows the template exactly.

    The active arm of a cycle is the one on whose side the next placing point comes first
    along the template: the part still outside is nearest to it.
    """
    plan: list[tuple[Arm, int, int]] = []
    s = 0
    while s < template.count:
        arm = min(Arm, key=lambda a: placing_index(template, s, a, params))
        refs = reference_points(template, s, template.points, arm, params)
        plan.append((arm, refs.k, refs.f))
        if refs.is_end:
            break
        s = refs.k + 1
    return plan


def run(args: argparse.Namespace) -> int:
    if args.points < 2:
        raise LeobtError(f"--points must be at least 2, got {args.points}")
    box, leo = parse_box(args.box), parse_object(args.object)
    template = spiral_template(box, leo, points=args.points)
    params = ReferenceParameters(delta_l_m=args.delta_l_mm / 1e3, delta_f_m=args.delta_f_mm / 1e3)
    plan = planned_placements(template, params)
    summary = {
        "object": leo.name,
        "box": box.name,
        "capacity_mm": round(template.capacity_m * 1e3, 2),
        "length_mm": round(template.length_m * 1e3, 2),
        "points": template.count,
        "spacing_mm": round(template.spacing_m * 1e3, 3),
        "semicircles": template.semicircles,
        "cycles": len(plan),
        "e_star_mm": round(ideal_shape_difference(leo.section) * 1e3, 2),
        "placements": [
            {"cycle": i + 1, "arm": arm.value, "k": k, "f": f, "arc_mm": round(template.arclength[k] * 1e3, 1)}
            for i, (arm, k, f) in enumerate(plan)
        ],
    }
    if args.plot:
        from leobt.plots import plot_template

        plot_template(template, [(arm, k, f) for arm, k, f in plan], args.plot)
    if args.json:
        summary["points_mm"] = (template.points * 1e3).round(3).tolist()
        print(json.dumps(summary))
        return 0
    print(f"object {summary['object']} in box {summary['box']}")
    print(f"  capacity     {summary['capacity_mm']:.0f} mm (Spiral, paper eq. capacity)")
    print(f"  length used  {summary['length_mm']:.0f} mm in {template.count} points, {summary['spacing_mm']:.2f} mm apart")
    print(f"  semicircles  {template.semicircles}")
    print(f"  cycles       {len(plan)} (e* = {summary['e_star_mm']:g} mm)")
    for p in summary["placements"]:
        print(f"    cycle {p['cycle']}: {p['arm']:5s} places p^L = p*_{p['k'] + 1} at {p['arc_mm']:.0f} mm of arc, fixed at p*_{p['f'] + 1}")
    if args.plot:
        print(f"  plot         {args.plot}")
    return 0
