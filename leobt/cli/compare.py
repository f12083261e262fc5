"""``leobt compare BEFORE AFTER``: two benches run by run, what a change gained and lost."""

from __future__ import annotations

import argparse
from pathlib import Path

from leobt.bench.compare import compare, load_bench, markdown, plot_comparison

HELP = "compare two benches run by run: packed before and after, the runs gained and lost, how e moved"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("before", type=Path, help="a `leobt bench --out` folder, or its bench.json")
    parser.add_argument("after", type=Path, help="the bench to compare with it (the same objects, boxes and seeds)")
    parser.add_argument("-o", "--out", type=Path, metavar="FILE.md", help="write the Markdown here instead of printing it")
    parser.add_argument("--plot", type=Path, metavar="FILE.png",
                        help="also draw e_final/e* of each run, before across and after up, coloured by outcome")


def run(args: argparse.Namespace) -> int:
    comparison = compare(load_bench(args.before), load_bench(args.after))
    text = markdown(comparison, str(args.before), str(args.after))
    if args.out is None:
        print(text, end="")
    else:
        args.out.write_text(text, encoding="utf-8")
        print(f"wrote {args.out}")
    if args.plot is not None:
        plot_comparison(comparison, args.plot, f"{args.before} → {args.after}")
        print(f"wrote {args.plot}")
    return 0
