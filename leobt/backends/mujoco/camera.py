"""The top-view depth camera, rendered offscreen (EGL on the CPU: no display needed).

MuJoCo's depth renderer gives the distance along the camera's viewing axis in metres, which is
OpenCV's z; pixels that hit nothing (the far plane) become 0, "no return", and the shared L515
noise model adds seeded depth noise and dropout. The image rows already run top to bottom as
OpenCV's v.
"""

from __future__ import annotations

import functools
import os
import warnings

import mujoco
import numpy as np

from leobt.backends.mujoco import MUJOCO_IMPORTED_FIRST
from leobt.backends.mujoco.mjcf import CAMERA_NAME
from leobt.backends.registry import BackendError
from leobt.backends.sim.depth_noise import NO_RETURN, noisy_depth
from leobt.perception.frame import DepthFrame
from leobt.scenario import CameraSpec


OFFSCREEN_HINT = (
    "install EGL (Debian/Ubuntu: apt-get install libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri), "
    "or set MUJOCO_GL=osmesa with libosmesa6, or run on --backend pybullet"
)


@functools.cache
def check_offscreen_rendering() -> None:
    """Render an empty scene once per process, so that a machine that cannot render offscreen
    is told so, with the fix, before anything moves, not by a traceback at the first look."""
    model = mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>")
    try:
        with warnings.catch_warnings():  # glfw warns of a missing display before it fails
            warnings.simplefilter("ignore")
            renderer = mujoco.Renderer(model, 8, 8)
            renderer.render()
            renderer.close()
    except Exception as error:  # the GL stack's own: mujoco.FatalError, PyOpenGL's errors, a missing library
        raise BackendError(offscreen_failure(error)) from None


def offscreen_failure(error: Exception) -> str:
    """What a failed offscreen render says: the platform, MuJoCo's error and the fix, which
    is the import order when mujoco was imported before leobt could choose EGL for it."""
    platform = f"MUJOCO_GL={os.environ['MUJOCO_GL']}" if "MUJOCO_GL" in os.environ else "MUJOCO_GL unset"
    what = f"MuJoCo cannot render its depth camera offscreen with {platform} ({type(error).__name__}: {error})"
    if MUJOCO_IMPORTED_FIRST:
        return (
            f"{what}; mujoco was imported before leobt, so it chose its default platform (glfw, which needs "
            f"a display) then: set MUJOCO_GL=egl before importing mujoco, or import leobt's backend first"
        )
    return f"{what}; {OFFSCREEN_HINT}"


class DepthCamera:
    """Renders DepthFrames of one model's camera; the GL context is made on the first frame."""

    def __init__(self, model: mujoco.MjModel, spec: CameraSpec, rng: np.random.Generator, rgb: bool = False) -> None:
        self._model = model
        self._spec = spec
        self._rng = rng
        self._rgb = rgb
        self._depth_renderer: mujoco.Renderer | None = None
        self._rgb_renderer: mujoco.Renderer | None = None
        self._far_m = float(model.vis.map.zfar * model.stat.extent)

    def ideal_depth(self, data: mujoco.MjData) -> np.ndarray:
        """The depth image without noise (m, 0 where nothing was hit)."""
        if self._depth_renderer is None:
            self._depth_renderer = mujoco.Renderer(self._model, self._spec.height, self._spec.width)
            self._depth_renderer.enable_depth_rendering()
        self._depth_renderer.update_scene(data, CAMERA_NAME)
        depth = np.array(self._depth_renderer.render(), dtype=float)
        depth[depth >= 0.999 * self._far_m] = NO_RETURN
        return depth

    def capture(self, data: mujoco.MjData, time_s: float, tools: np.ndarray) -> DepthFrame:
        """A frame as the L515 would give it: noisy depth, K, T_box_camera, optionally RGB, and
        the grippers in view (``tools``, see DepthFrame)."""
        depth = noisy_depth(self.ideal_depth(data), self._rng, self._spec.noise_m, self._spec.dropout)
        rgb = None
        if self._rgb:
            if self._rgb_renderer is None:
                self._rgb_renderer = mujoco.Renderer(self._model, self._spec.height, self._spec.width)
            self._rgb_renderer.update_scene(data, CAMERA_NAME)
            rgb = self._rgb_renderer.render().copy()
        return DepthFrame(depth=depth, K=self._spec.K, T_box_camera=self._spec.T_box_camera, rgb=rgb, time_s=time_s, tools=tools)

    def close(self) -> None:
        """Free the GL contexts; idempotent."""
        for renderer in (self._depth_renderer, self._rgb_renderer):
            if renderer is not None:
                renderer.close()
        self._depth_renderer = self._rgb_renderer = None
