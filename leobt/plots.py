"""Top-view drawings of the box, the template and the object (matplotlib, headless)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.axes import Axes  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

from leobt.arms import Arm  # noqa: E402
from leobt.catalog import Box  # noqa: E402
from leobt.geometry.template import Template  # noqa: E402


def draw_box(ax: Axes, box: Box) -> None:
    """The box's inner outline in mm, with i_B and j_B through its centre."""
    half_l, half_w = box.length_m * 500, box.width_m * 500
    ax.plot([-half_l, half_l, half_l, -half_l, -half_l], [-half_w, -half_w, half_w, half_w, -half_w], "k-", lw=1.5)
    ax.axhline(0, color="0.8", lw=0.6, zorder=0)
    ax.axvline(0, color="0.8", lw=0.6, zorder=0)


def draw_template(ax: Axes, template: Template, width: float = 2.5) -> None:
    """P* coloured along its length, blue at p*_1 to red at p*_M, as the paper's figures."""
    xy = template.points[:, :2] * 1e3
    segments = [xy[i : i + 2] for i in range(len(xy) - 1)]
    lines = LineCollection(segments, cmap="coolwarm", linewidths=width)
    lines.set_array(template.arclength[:-1] * 1e3)
    ax.add_collection(lines)
    ax.figure.colorbar(lines, ax=ax, label="arc length along P* (mm)", shrink=0.8)


def plot_template(template: Template, placements: Sequence[tuple[Arm, int, int]], path: str | Path) -> None:
    """The template in the box outline with each cycle's p^L (orange) and p^F (light blue)."""
    fig, ax = plt.subplots(figsize=(7, 5.5))
    draw_box(ax, template.box)
    draw_template(ax, template)
    for cycle, (arm, k, f) in enumerate(placements, start=1):
        pl, pf = template.points[k, :2] * 1e3, template.points[f, :2] * 1e3
        ax.plot(*pl, "o", color="orange", ms=9, mec="k")
        ax.plot(*pf, "o", color="lightskyblue", ms=8, mec="k")
        ax.annotate(f"p^L{cycle} ({arm.value})", pl, textcoords="offset points", xytext=(6, 6), fontsize=8)
        ax.annotate(f"p^F{cycle}", pf, textcoords="offset points", xytext=(6, -12), fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x along i_B (mm)")
    ax.set_ylabel("y along j_B (mm)")
    ax.set_title(
        f"Spiral template of {template.leo.name} in {template.box.name} "
        f"({template.semicircles} semicircles, {len(placements)} cycles)",
        fontsize=10,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
