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

from leobt.backends.pybullet.scene import TABLE_RGB
from leobt.scenario import CameraSpec, TableSpec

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


def table_depth(K: np.ndarray, T_box_camera: np.ndarray, width: int, height: int, table: TableSpec) -> np.ndarray:
    """(H, W) depth z of the table top z = 0 along each pixel's ray, 0 off the table's footprint."""
    u, v = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
    rays = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)], axis=-1)  # z = 1
    rotation, origin = T_box_camera[:3, :3], T_box_camera[:3, 3]
    directions = rays @ rotation.T
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = -origin[2] / directions[..., 2]
    hits = origin[:2] + depth[..., None] * directions[..., :2]
    c, s = np.cos(table.yaw_rad), np.sin(table.yaw_rad)
    relative = hits - np.asarray(table.center_xy_m)
    local = np.stack([c * relative[..., 0] + s * relative[..., 1], -s * relative[..., 0] + c * relative[..., 1]], axis=-1)
    on_table = (np.abs(local) <= np.asarray(table.size_xy_m) / 2).all(axis=-1) & (depth > 0)
    return np.where(on_table, depth, 0.0)


class Camera:
    """Renders the scene from the scenario's camera; the table top comes from :func:`table_depth`."""

    def __init__(self, client: int, spec: CameraSpec, table: TableSpec, table_body: int) -> None:
        self.client, self.spec = client, spec
        self.K, self.T_box_camera = spec.K, spec.T_box_camera
        self._view = view_matrix(self.T_box_camera)
        self._projection = projection_matrix(self.K, spec.width, spec.height)
        self._table_depth = table_depth(self.K, self.T_box_camera, spec.width, spec.height, table)
        on_table = self._table_depth > 0
        self._table_rgb = np.where(on_table[..., None], np.array(TABLE_RGB, dtype=np.uint8), np.uint8(0))
        self._table_ids = np.where(on_table, table_body, -1)

    def render(self) -> Render:
        """Ideal depth, colour and segmentation from PyBullet's CPU renderer."""
        width, height = self.spec.width, self.spec.height
        _, _, rgba, depth_buffer, segmentation = p.getCameraImage(
            width, height, self._view, self._projection, renderer=p.ER_TINY_RENDERER,
            physicsClientId=self.client,
        )
        buffer = np.reshape(depth_buffer, (height, width))
        background = buffer >= 1.0
        depth = np.where(background, self._table_depth, FAR_M * NEAR_M / (FAR_M - (FAR_M - NEAR_M) * buffer))
        rgb = np.where(background[..., None], self._table_rgb, np.reshape(rgba, (height, width, 4))[:, :, :3])
        body_ids = np.where(background, self._table_ids, np.reshape(segmentation, (height, width)))
        return Render(depth, rgb.astype(np.uint8), body_ids)
