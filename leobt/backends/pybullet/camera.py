"""The top-view RGB-D camera: PyBullet's renderer seen through the scenario's K and camera pose.

The view and projection matrices are built from ``T_box_camera`` (OpenCV axes: x right, y down,
z forward) and the intrinsics K, so a box-frame point p lands on pixel K·(R⁻¹(p − t)) exactly
as leobt.perception assumes. The OpenGL depth buffer is turned back into metric z, then the
L515 model (leobt.backends.sim.depth_noise) adds seeded noise and dropout. The segmentation
buffer gives the ground-truth mask of the object.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet as p

from leobt.scenario import CameraSpec

NEAR_M, FAR_M = 0.05, 5.0


@dataclass(frozen=True)
class Render:
    """One rendered view: ideal metric depth (H, W), RGB (H, W, 3) uint8, body ids per pixel."""

    depth_m: np.ndarray
    rgb: np.ndarray
    body_ids: np.ndarray


def view_matrix(T_box_camera: np.ndarray) -> list[float]:
    """The OpenGL view matrix (column-major) of a camera with OpenCV axes at T_box_camera."""
    camera_to_gl = np.diag([1.0, -1.0, -1.0, 1.0])  # OpenGL looks along −z with y up
    world_to_camera = np.linalg.inv(T_box_camera)
    return (camera_to_gl @ world_to_camera).T.reshape(-1).tolist()


def projection_matrix(K: np.ndarray, width: int, height: int) -> list[float]:
    """The OpenGL projection (column-major) whose pixels match the pinhole K (row 0 at the top)."""
    fx, fy, cx, cy = K[0, 0], K[1, 1], K[0, 2], K[1, 2]
    n, f = NEAR_M, FAR_M
    projection = np.array([
        [2 * fx / width, 0.0, 1 - 2 * cx / width, 0.0],
        [0.0, 2 * fy / height, 2 * cy / height - 1, 0.0],
        [0.0, 0.0, -(f + n) / (f - n), -2 * f * n / (f - n)],
        [0.0, 0.0, -1.0, 0.0],
    ])
    return projection.T.reshape(-1).tolist()


class Camera:
    """Renders the scene from the scenario's camera."""

    def __init__(self, client: int, spec: CameraSpec) -> None:
        self.client, self.spec = client, spec
        self.K, self.T_box_camera = spec.K, spec.T_box_camera
        self._view = view_matrix(self.T_box_camera)
        self._projection = projection_matrix(self.K, spec.width, spec.height)

    def render(self) -> Render:
        """Ideal depth, colour and segmentation from PyBullet's CPU renderer."""
        width, height = self.spec.width, self.spec.height
        _, _, rgba, depth_buffer, segmentation = p.getCameraImage(
            width, height, self._view, self._projection, renderer=p.ER_TINY_RENDERER,
            physicsClientId=self.client,
        )
        buffer = np.reshape(depth_buffer, (height, width))
        depth = FAR_M * NEAR_M / (FAR_M - (FAR_M - NEAR_M) * buffer)
        depth[buffer >= 1.0] = 0.0  # nothing rendered: no return
        rgb = np.reshape(rgba, (height, width, 4))[:, :, :3].astype(np.uint8)
        return Render(depth, rgb, np.reshape(segmentation, (height, width)))
