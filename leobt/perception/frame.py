"""A top-view depth frame: depth (m), intrinsics K, and the camera pose in the box frame.

The camera frame is OpenCV's (x right, y down, z forward); ``depth`` is that z, 0 or NaN where
the sensor gave no return. ``T_box_camera`` maps camera-frame points into the box frame {F_B}.
Frames are stored as ``.npz`` files with the keys ``depth``, ``K``, ``T_box_camera`` and the
optional ``rgb`` (H x W x 3), ``time_s`` and ``tools``.

``tools`` (k, 7) are the grippers in view at the capture instant, as the arms' kinematics give
them: tool point x, y, z, yaw θ, and the top view of the gripper (half its length along the
tool's x-axis, half its width across it, and how far its fingers reach below the tool point),
all in the box frame (m, rad). Perception removes what lies within them (``perception.tools``).
"""

from __future__ import annotations

import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from leobt.errors import LeobtError


TOOL_COLUMNS = 7
"""A gripper in view: x, y, z, θ of its tool point, half length, half width, reach below (m, rad)."""


class FrameError(LeobtError):
    """A depth frame file that cannot be read: not an npz, a key missing, a wrong shape."""


@dataclass
class DepthFrame:
    """One depth image with what is needed to turn it into box-frame points."""

    depth: np.ndarray
    K: np.ndarray
    T_box_camera: np.ndarray
    rgb: np.ndarray | None = None
    time_s: float = 0.0
    tools: np.ndarray = field(default_factory=lambda: np.empty((0, TOOL_COLUMNS)))

    def __post_init__(self) -> None:
        self.depth = np.asarray(self.depth, dtype=float)
        self.K = np.asarray(self.K, dtype=float)
        self.T_box_camera = np.asarray(self.T_box_camera, dtype=float)
        self.tools = np.asarray(self.tools, dtype=float).reshape(-1, TOOL_COLUMNS)
        _check_shapes(self.depth, self.K, self.T_box_camera, self.rgb, "depth frame")

    @property
    def shape(self) -> tuple[int, int]:
        return self.depth.shape  # type: ignore[return-value]

    @property
    def camera_position(self) -> np.ndarray:
        """The camera's optical centre in the box frame (m)."""
        return self.T_box_camera[:3, 3].copy()

    def save_npz(self, path: str | Path) -> None:
        """Write the frame in the npz format ``leobt perceive`` reads."""
        arrays = {"depth": self.depth, "K": self.K, "T_box_camera": self.T_box_camera, "time_s": self.time_s, "tools": self.tools}
        if self.rgb is not None:
            arrays["rgb"] = np.asarray(self.rgb)
        np.savez_compressed(path, **arrays)

    @classmethod
    def load_npz(cls, path: str | Path) -> DepthFrame:
        """Read a frame file, naming the file and the problem when it is not one."""
        path = Path(path)
        if not path.is_file():
            raise FrameError(f"{path}: no such file")
        try:
            data = np.load(path, allow_pickle=False)
        except (OSError, ValueError, zipfile.BadZipFile, EOFError) as error:
            raise FrameError(f"{path}: not a readable .npz file ({error})") from None
        if not isinstance(data, np.lib.npyio.NpzFile):
            raise FrameError(f"{path}: holds a single array, not an .npz with depth, K and T_box_camera")
        with data:
            arrays = {key: data[key] for key in data.files}
        missing = [key for key in ("depth", "K", "T_box_camera") if key not in arrays]
        if missing:
            raise FrameError(
                f"{path}: lacks {', '.join(missing)} (has {', '.join(sorted(arrays)) or 'nothing'}); "
                f"a frame needs depth (H x W, m), K (3 x 3) and T_box_camera (4 x 4)"
            )
        rgb = arrays.get("rgb")
        _check_shapes(arrays["depth"], arrays["K"], arrays["T_box_camera"], rgb, str(path))
        time_s = float(arrays["time_s"]) if "time_s" in arrays else 0.0
        tools = arrays.get("tools", np.empty((0, TOOL_COLUMNS)))
        if tools.size % TOOL_COLUMNS:
            raise FrameError(f"{path}: tools must be k x {TOOL_COLUMNS} (x, y, z, θ, half length, half width, reach below), got shape {tools.shape}")
        return cls(arrays["depth"], arrays["K"], arrays["T_box_camera"], rgb, time_s, tools)


def _check_shapes(depth: np.ndarray, K: np.ndarray, T: np.ndarray, rgb: np.ndarray | None, where: str) -> None:
    """Raise FrameError unless the arrays have the shapes of a frame."""
    depth, K, T = np.asarray(depth), np.asarray(K), np.asarray(T)
    if depth.ndim != 2 or min(depth.shape) < 2:
        raise FrameError(f"{where}: depth must be an H x W image, got shape {depth.shape}")
    if not np.issubdtype(depth.dtype, np.number):
        raise FrameError(f"{where}: depth must be numbers (metres), got dtype {depth.dtype}")
    if K.shape != (3, 3) or not np.all(np.isfinite(K)) or K[0, 0] <= 0 or K[1, 1] <= 0:
        raise FrameError(f"{where}: K must be a finite 3 x 3 intrinsic matrix with fx, fy > 0, got shape {K.shape}")
    if T.shape != (4, 4) or not np.all(np.isfinite(T)):
        raise FrameError(f"{where}: T_box_camera must be a finite 4 x 4 matrix, got shape {T.shape}")
    rotation = T[:3, :3]
    if not np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-4) or np.linalg.det(rotation) < 0:
        raise FrameError(f"{where}: T_box_camera's upper-left 3 x 3 block is not a rotation")
    if rgb is not None and np.asarray(rgb).shape[:2] != depth.shape:
        raise FrameError(f"{where}: rgb is {np.asarray(rgb).shape[:2]} pixels but depth is {depth.shape}")
