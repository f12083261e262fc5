"""A top view of one perception: the cloud inside and outside the box, boundaries, skeleton."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from leobt.catalog import Box  # noqa: E402
from leobt.perception.pipeline import Perception  # noqa: E402


def plot_top_view(perception: Perception, box: Box, path: str | Path) -> None:
    """Write a PNG of the perception seen from above, in millimetres of the box frame."""
    fig, ax = plt.subplots(figsize=(8, 6))
    lx, ly = box.length_m / 2 * 1e3, box.width_m / 2 * 1e3
    ax.plot([-lx, lx, lx, -lx, -lx], [-ly, -ly, ly, ly, -ly], color="0.3", lw=1.5, label=f"box {box.name}")
    for points, colour, label in (
        (perception.outside_points, "tab:blue", "outside"),
        (perception.inside_points, "tab:orange", "inside P"),
    ):
        if len(points):
            ax.scatter(points[:, 0] * 1e3, points[:, 1] * 1e3, s=0.5, color=colour, alpha=0.4, label=label)
    for points, colour, label in (
        (perception.inner_boundary, "k", "inner boundary"),
        (perception.outer_boundary, "tab:purple", "outer boundary"),
    ):
        if len(points):
            ax.scatter(points[:, 0] * 1e3, points[:, 1] * 1e3, s=6, color=colour, label=label)
    skeleton = perception.skeleton
    if len(skeleton):
        ax.plot(skeleton[:, 0] * 1e3, skeleton[:, 1] * 1e3, "r.-", lw=1, ms=3, label=f"skeleton P^O ({perception.method})")
        ax.plot(*(skeleton[-1, :2] * 1e3), "r*", ms=12, label="free end p^O_N")
    status = (
        f"l_O {perception.length_m * 1e3:.0f} mm, d_O {perception.width_m * 1e3:.1f} mm"
        if perception.ok
        else f"failed: {perception.reason}"
    )
    ax.set_title(status)
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    ax.set_aspect("equal")
    ax.legend(loc="upper right", fontsize=7, markerscale=3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
