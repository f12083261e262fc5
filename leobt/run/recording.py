"""``--record``: top-view depth frames captured at a fixed simulated-time period, as a GIF."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from leobt.backends.base import Backend


class FrameRecorder:
    """Captures the camera every ``period_s`` of the backend's clock and writes an animation."""

    def __init__(self, backend: Backend, period_s: float = 0.5) -> None:
        self._backend = backend
        self._period_s = period_s
        self._next_s = 0.0
        self.frames: list[tuple[float, np.ndarray]] = []

    def maybe_capture(self, now_s: float) -> None:
        if now_s + 1e-9 >= self._next_s:
            self.frames.append((now_s, self._backend.capture().depth.astype(np.float32)))
            self._next_s = now_s + self._period_s

    def write(self, path: Path, title: str, fps: float = 8.0) -> None:
        """The frames as a GIF (matplotlib's Pillow writer), depth shown as height above the table."""
        if not self.frames:
            return
        from matplotlib import animation

        from leobt.plots import plt

        valid = np.concatenate([d[np.isfinite(d) & (d > 0)] for _, d in self.frames])
        near, far = np.percentile(valid, [1, 99])
        fig, ax = plt.subplots(figsize=(4.8, 3.6))
        image = ax.imshow(self.frames[0][1], cmap="magma_r", vmin=near, vmax=far)
        ax.set_axis_off()
        label = ax.set_title(title, fontsize=9)

        def show(index: int):
            time_s, depth = self.frames[index]
            image.set_data(depth)
            label.set_text(f"{title}   t = {time_s:.1f} s")
            return image, label

        movie = animation.FuncAnimation(fig, show, frames=len(self.frames), blit=False)
        movie.save(path, writer=animation.PillowWriter(fps=fps))
        plt.close(fig)
