"""Top-view depth cameras for the real cell: a RealSense, or frames recorded earlier.

The RealSense streams depth and colour; colour is aligned onto the depth image, so depth
keeps its native pixels and the intrinsics are the depth stream's, read from the device. The
camera's pose in the box frame comes from the calibration. Recorded frames are ``*.npz``
files (``DepthFrame.save_npz``) played back in name order, so perception and the tree can be
exercised without hardware.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from leobt.backends.registry import BackendError
from leobt.backends.ur_rtde.calibration import CameraConfig
from leobt.errors import LeobtError
from leobt.perception.frame import DepthFrame


class CameraError(LeobtError):
    """A camera that cannot start or deliver a frame."""


class RealSenseCamera:
    """An Intel RealSense (the paper's L515) through pyrealsense2."""

    def __init__(self, config: CameraConfig, clock: Callable[[], float], *, timeout_ms: int = 2000) -> None:
        try:
            import pyrealsense2 as rs
        except ImportError:
            raise BackendError("the RealSense camera needs pyrealsense2: pip install 'leobt[robot]'") from None
        self._clock = clock
        self._timeout_ms = timeout_ms
        self._T_box_camera = config.T_box_camera
        stream = rs.config()
        if config.serial:
            stream.enable_device(config.serial)
        stream.enable_stream(rs.stream.depth, config.width, config.height, rs.format.z16, config.fps)
        stream.enable_stream(rs.stream.color, rs.format.rgb8, config.fps)
        self._pipeline = rs.pipeline()
        try:
            profile = self._pipeline.start(stream)
        except RuntimeError as error:
            raise CameraError(f"cannot start the RealSense{f' {config.serial}' if config.serial else ''}: {error}") from None
        self._depth_scale = profile.get_device().first_depth_sensor().get_depth_scale()
        intrinsics = profile.get_stream(rs.stream.depth).as_video_stream_profile().get_intrinsics()
        self._K = np.array([[intrinsics.fx, 0.0, intrinsics.ppx], [0.0, intrinsics.fy, intrinsics.ppy], [0.0, 0.0, 1.0]])
        self._align = rs.align(rs.stream.depth)

    def capture(self) -> DepthFrame:
        """The next depth frame in metres (0 where there was no return), colour aligned onto it."""
        try:
            frames = self._align.process(self._pipeline.wait_for_frames(self._timeout_ms))
        except RuntimeError as error:
            raise CameraError(f"the RealSense delivered no frame: {error}") from None
        depth = np.asanyarray(frames.get_depth_frame().get_data()).astype(float) * self._depth_scale
        color = frames.get_color_frame()
        rgb = np.asanyarray(color.get_data()).copy() if color else None
        return DepthFrame(depth, self._K, self._T_box_camera, rgb, self._clock())

    def close(self) -> None:
        self._pipeline.stop()


class RecordedFramesCamera:
    """Plays back the ``*.npz`` frames of a folder in name order; asked for more than it has,
    it repeats the last one and becomes ``exhausted``."""

    def __init__(self, folder: str | Path) -> None:
        folder = Path(folder)
        if not folder.is_dir():
            raise CameraError(f"{folder}: no such folder of recorded frames")
        self.paths = sorted(folder.glob("*.npz"))
        if not self.paths:
            raise CameraError(f"{folder}: holds no .npz frames (record some with --record-frames)")
        self.folder = folder
        self.exhausted = False
        self._next = 0

    def capture(self) -> DepthFrame:
        if self._next >= len(self.paths):
            self.exhausted = True
            return DepthFrame.load_npz(self.paths[-1])
        self._next += 1
        return DepthFrame.load_npz(self.paths[self._next - 1])

    def close(self) -> None:
        """Files are read whole on capture; nothing stays open."""


class FrameRecorder:
    """Saves every captured frame as ``frame_0000.npz``, ``frame_0001.npz``, … in a folder."""

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)
        self.count = 0

    def save(self, frame: DepthFrame) -> None:
        frame.save_npz(self.folder / f"frame_{self.count:04d}.npz")
        self.count += 1
