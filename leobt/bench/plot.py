"""The bench's success rates as a picture: objects down, boxes across, one cell per combination."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from leobt.plots import plt


def success_grid(result: dict[str, Any]) -> tuple[list[str], list[str], np.ndarray, np.ndarray]:
    """Objects and boxes in the order the bench took them, the packed runs of each combination
    and its number of runs (0 where it was not run: refused, over capacity)."""
    rows, refused = result["rows"], result["refused"]
    objects = list(dict.fromkeys([r["object"] for r in rows] + [r["object"] for r in refused]))
    boxes = list(dict.fromkeys([r["box"] for r in rows] + [r["box"] for r in refused]))
    packed = np.zeros((len(objects), len(boxes)), dtype=int)
    runs = np.zeros((len(objects), len(boxes)), dtype=int)
    for row in rows:
        i, j = objects.index(row["object"]), boxes.index(row["box"])
        packed[i, j], runs[i, j] = row["successes"], row["runs"]
    return objects, boxes, packed, runs


def plot_success(result: dict[str, Any], path: str | Path, title: str) -> None:
    """A heat map of the packed fraction per object and box, each cell labelled k/n; refused
    combinations hatched grey. The paper packed every one of its objects on 10 of 10 trials."""
    objects, boxes, packed, runs = success_grid(result)
    refused = {(r["object"], r["box"]) for r in result["refused"]}
    rate = np.divide(packed, runs, out=np.full(packed.shape, np.nan), where=runs > 0)
    fig, ax = plt.subplots(figsize=(1.8 + 1.6 * len(boxes), 0.9 + 0.36 * len(objects)), layout="constrained")
    ax.set_facecolor("0.85")
    shown = ax.imshow(np.ma.masked_invalid(rate), cmap="RdYlGn", vmin=0.0, vmax=1.0, aspect="auto")
    for i, spec in enumerate(objects):
        for j, box in enumerate(boxes):
            if runs[i, j]:
                label = f"{packed[i, j]}/{runs[i, j]}"
            elif (spec, box) in refused:
                label = "refused"
                ax.add_patch(plt.Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, hatch="//", edgecolor="0.6", lw=0))
            else:
                label = "not run"
            ax.text(j, i, label, ha="center", va="center", fontsize=8)
    ax.set_xticks(range(len(boxes)), boxes, fontsize=8)
    ax.set_yticks(range(len(objects)), objects, fontsize=8)
    ax.set_title(title, fontsize=9)
    fig.colorbar(shown, ax=ax, label="packed fraction", shrink=0.8)
    fig.savefig(path, dpi=120)
    plt.close(fig)
