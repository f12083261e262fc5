"""Benchmark of ``perceive`` on synthetic top-view frames of the paper's 13 objects.

Each object lies on the table beside the box 270x207x80 in three shapes (arc about the box,
straight, S) over 10 frames (shapes in turn), with a jittered camera pose and L515-like noise,
dropout and flying pixels. Prints the paper's accuracy table (length and width estimate as %
of ground truth, mean ± sd) beside the paper's figures, and milliseconds per 640 x 480 frame.
Run on one core: ``python bench/perception.py`` (it pins BLAS/OpenMP threads to 1 itself).
``--against DIR`` also times an older copy of the pipeline (DIR holding the package ``oldperc``,
see docs/perception.md) on the same frames, interleaved, best of 3 each: the ratio of the two
holds under a changing load, the absolute figures do not.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import importlib  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from leobt.catalog import PAPER_OBJECTS, parse_box, parse_object  # noqa: E402
from leobt.perception import perceive  # noqa: E402
from leobt.perception.synthetic import Rod, arc_centreline, render, s_centreline, straight_centreline, top_view_camera  # noqa: E402

# The paper's table "Accuracy of geometric property estimation": length %, width % (mean, sd).
PAPER = {
    "PEF-558": (98.08, 1.68, 93.16, 6.32), "PEF-600": (97.73, 1.23, 93.95, 4.74),
    "PEF-830": (98.41, 1.00, 91.05, 4.47), "PEF-972": (98.80, 0.81, 91.58, 5.26),
    "PUF-558": (97.83, 1.67, 91.34, 7.33), "PUF-600": (97.77, 1.60, 96.11, 6.07),
    "PUF-830": (98.46, 1.22, 98.08, 5.02), "PUF-972": (98.91, 0.83, 98.67, 6.10),
    "SCF-558": (97.80, 1.16, 93.82, 5.59), "SCF-600": (98.18, 1.23, 88.82, 7.35),
    "SCF-830": (98.83, 0.99, 87.65, 7.65), "SCF-972": (98.89, 0.85, 92.64, 6.47),
    "NL-600": (99.27, 1.90, 96.22, 3.16),
}
SHAPES = ("arc", "straight", "S")


def centreline(shape: str, length: float, width: float, rng: np.random.Generator) -> np.ndarray:
    """A centre line on the table beside the box, jittered per frame."""
    z = width / 2
    if shape == "arc":
        radius = 0.25 + width / 2 + rng.uniform(0, 0.02)
        return arc_centreline(length, radius, -np.pi / 2 - length / radius / 2 + rng.uniform(-0.2, 0.2), z)
    if shape == "straight":
        return straight_centreline(length, (-length / 2 + rng.uniform(-0.03, 0.03), -0.19 - width / 2), rng.uniform(-0.05, 0.05), z)
    return s_centreline(length, 0.05, (rng.uniform(-0.03, 0.03), -0.22 - width / 2 - 0.01), rng.uniform(-0.05, 0.05), z)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=10, help="frames per object")
    parser.add_argument("--save", metavar="FILE.npz", help="also write the first frame, for leobt perceive")
    parser.add_argument("--against", metavar="DIR", help="also time the package oldperc found in DIR (best of 3 each)")
    args = parser.parse_args()
    old_perceive = None
    if args.against:
        sys.path.insert(0, args.against)
        try:
            old_perceive = importlib.import_module("oldperc").perceive
        except ImportError as error:
            parser.error(f"--against {args.against}: no package oldperc there ({error})")
    old_times: list[float] = []
    box = parse_box("270x207x80")
    rng = np.random.default_rng(2024)
    times: list[float] = []
    by_shape: dict[str, list[tuple[float, float]]] = {s: [] for s in SHAPES}
    methods: dict[str, int] = {}
    failures = 0
    print(f"{'object':<10} {'length %':>15} {'paper':>15}   {'width %':>15} {'paper':>15}")
    for spec in PAPER_OBJECTS:
        leo = parse_object(spec)
        lengths, widths = [], []
        for k in range(args.frames):
            shape = SHAPES[k % len(SHAPES)]
            K, T = top_view_camera(
                height_m=1.1 + rng.uniform(-0.03, 0.03), yaw_deg=rng.uniform(-3, 3),
                tilt_deg=(rng.uniform(-2, 2), rng.uniform(-2, 2)), centre_xy_m=tuple(rng.uniform(-0.02, 0.02, 2)),
            )
            line = centreline(shape, leo.length_m, leo.width_m, rng)
            frame = render(K, T, (480, 640), [Rod(line, leo.section)], box, seed=int(rng.integers(1 << 31)))
            if args.save and not times:
                frame.save_npz(args.save)
            new_best, old_best = np.inf, np.inf
            for _ in range(3 if old_perceive else 1):
                start = time.perf_counter()
                result = perceive(frame, box)
                new_best = min(new_best, time.perf_counter() - start)
                if old_perceive:
                    start = time.perf_counter()
                    old_perceive(frame, box)
                    old_best = min(old_best, time.perf_counter() - start)
            times.append(new_best)
            old_times.append(old_best)
            if not result.ok:
                failures += 1
                continue
            methods[result.method] = methods.get(result.method, 0) + 1
            lengths.append(100 * result.length_m / leo.length_m)
            widths.append(100 * result.width_m / leo.width_m)
            by_shape[shape].append((lengths[-1], widths[-1]))
        pl, psl, pw, psw = PAPER[spec]
        name = f"{spec}-{leo.width_m * 1e3:g}"
        print(
            f"{name:<10} {np.mean(lengths):>7.2f} ± {np.std(lengths):<5.2f} {pl:>7.2f} ± {psl:<5.2f}   "
            f"{np.mean(widths):>7.2f} ± {np.std(widths):<5.2f} {pw:>7.2f} ± {psw:<5.2f}"
        )
    print()
    for shape, values in by_shape.items():
        v = np.array(values)
        print(f"{shape:<9} length {v[:, 0].mean():6.2f} ± {v[:, 0].std():4.2f} %   width {v[:, 1].mean():6.2f} ± {v[:, 1].std():4.2f} %   ({len(v)} frames)")
    ms = np.array(times) * 1e3
    print(f"methods: {methods}; failures: {failures} of {len(times)} frames")
    best = " (best of 3)" if old_perceive else ""
    print(f"time per 640 x 480 frame: median {np.median(ms):.1f} ms, 90th percentile {np.percentile(ms, 90):.1f} ms (one thread){best}")
    if old_perceive:
        old_ms = np.array(old_times) * 1e3
        print(
            f"older copy on the same frames: median {np.median(old_ms):.1f} ms, 90th percentile {np.percentile(old_ms, 90):.1f} ms; "
            f"time ratio new/old {ms.sum() / old_ms.sum():.2f} (median of per-frame ratios {np.median(ms / old_ms):.2f})"
        )


if __name__ == "__main__":
    main()
