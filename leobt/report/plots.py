"""The run's figures: the shape difference per cycle (the paper's figure) and the packed box."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from leobt.geometry.template import Template
from leobt.plots import draw_box, draw_template, plt


def plot_shape_difference(history: Sequence[dict], e_star_mm: float, path: str | Path, title: str) -> None:
    """e_in (blue), e_out (green), e (red) per cycle and e* dashed, as the paper's figure."""
    fig, ax = plt.subplots(figsize=(6.5, 4))
    cycles = [h["cycle"] for h in history]
    for key, colour, label in (("e_in_mm", "tab:blue", "e_in"), ("e_out_mm", "tab:green", "e_out"), ("e_mm", "tab:red", "e")):
        ax.plot(cycles, [h[key] for h in history], "o-", color=colour, label=label)
    ax.axhline(e_star_mm, color="tab:red", ls="--", label=f"e* = {e_star_mm:.1f} mm")
    ax.set_xlabel("observation (start of each cycle, last: after packing)")
    ax.set_ylabel("shape difference (mm)")
    ax.set_xticks(cycles)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_final(
    template: Template,
    inside_points: np.ndarray,
    outside_points: np.ndarray,
    path: str | Path,
    title: str,
    true_centreline: np.ndarray | None = None,
) -> None:
    """Top view of the packed box: the observed cloud by height, the template drawn over it.
    The figure takes the shape of what it shows: a rod left lying far outside the box would
    otherwise leave a thin strip of plot in a square of white."""
    clouds = [c for c in (inside_points, outside_points) if len(c)]
    fig, ax = plt.subplots(figsize=top_view_size(template, clouds, true_centreline), layout="constrained")
    if clouds:
        cloud = np.vstack(clouds)
        shown = ax.scatter(cloud[:, 0] * 1e3, cloud[:, 1] * 1e3, c=cloud[:, 2] * 1e3, s=2, cmap="viridis", alpha=0.6)
        fig.colorbar(shown, ax=ax, label="height of the observed points (mm)", shrink=0.6, location="bottom", pad=0.02)
    draw_box(ax, template.box)
    draw_template(ax, template, width=1.5)
    if true_centreline is not None:
        ax.plot(true_centreline[:, 0] * 1e3, true_centreline[:, 1] * 1e3, "k:", lw=1, label="true centre line")
        ax.legend(loc="upper right", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x along i_B (mm)")
    ax.set_ylabel("y along j_B (mm)")
    ax.set_title(title, fontsize=10)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def top_view_size(template: Template, clouds: Sequence[np.ndarray], true_centreline: np.ndarray | None) -> tuple[float, float]:
    """Inches for a top view 7.5 wide whose plot has the aspect of the box and everything drawn
    around it (with room for the title, the axis labels and the colour bar below)."""
    half = np.array([template.box.length_m, template.box.width_m]) / 2
    points = [np.array([-half, half])] + [c[:, :2] for c in clouds]
    if true_centreline is not None:
        points.append(np.asarray(true_centreline)[:, :2])
    xy = np.vstack(points)
    span = xy.max(axis=0) - xy.min(axis=0)
    plot_height = float(np.clip(6.0 * span[1] / span[0], 2.0, 6.5))
    return 7.5, plot_height + 1.8
