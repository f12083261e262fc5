"""Reading and placing the rod chain in a MuJoCo model: nodes, velocities, a start shape.

Segment k is body ``rod_k``; its frame sits at the segment's first end with x along the
segment. The first body hangs on a free joint, the others on ball joints whose quaternions are
relative to their parent, so placing the rod on a centre line is: the first frame absolutely,
then each joint as the rotation from the previous segment to the next.
"""

from __future__ import annotations

import mujoco
import numpy as np
from scipy.spatial.transform import Rotation

from leobt.backends.mujoco.mjcf import rod_body


class Chain:
    """The rod's bodies and joints in one compiled model."""

    def __init__(self, model: mujoco.MjModel, segments: int, segment_length_m: float) -> None:
        self.segments = segments
        self.segment_length_m = segment_length_m
        self.body_ids = np.array([model.body(rod_body(k)).id for k in range(segments)])
        joint_ids = [model.body_jntadr[b] for b in self.body_ids]
        self.qpos_addresses = np.array([model.jnt_qposadr[j] for j in joint_ids])
        self.dof_addresses = np.array([model.jnt_dofadr[j] for j in joint_ids])

    def nodes(self, data: mujoco.MjData) -> np.ndarray:
        """(n+1, 3) segment end points: each segment's first end, then the last segment's far end."""
        origins = data.xpos[self.body_ids]
        axes = data.xmat[self.body_ids][:, [0, 3, 6]]
        return np.vstack([origins, origins[-1] + axes[-1] * self.segment_length_m])

    def centres(self, data: mujoco.MjData) -> np.ndarray:
        """(n, 3) segment centres."""
        nodes = self.nodes(data)
        return (nodes[1:] + nodes[:-1]) / 2

    def velocities(self, model: mujoco.MjModel, data: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
        """(n, 3) linear velocities of the segment centres and (n, 3) angular velocities (world).

        MuJoCo's ``cvel`` is each body's spatial velocity about its tree's centre of mass; the
        centre of a segment (its ``xipos``) moves with v + ω × (centre − that point).
        """
        bodies = self.body_ids
        angular = data.cvel[bodies, :3]
        reference = data.subtree_com[model.body_rootid[bodies]]
        linear = data.cvel[bodies, 3:] + _cross_rows(angular, data.xipos[bodies] - reference)
        return linear, angular.copy()

    def bends(self, data: mujoco.MjData) -> np.ndarray:
        """(n−1, 3) each ball joint's rotation from its parent segment, as a rotation vector."""
        quaternions = np.stack([data.qpos[a : a + 4] for a in self.qpos_addresses[1:]])
        return Rotation.from_quat(quaternions[:, [1, 2, 3, 0]]).as_rotvec()

    def set_spring_rests(self, model: mujoco.MjModel, bends: np.ndarray) -> None:
        """Rest each ball joint's spring at the rotation vector of ``bends`` (n−1, 3)."""
        quaternions = Rotation.from_rotvec(bends).as_quat()[:, [3, 0, 1, 2]]
        for address, quaternion in zip(self.qpos_addresses[1:], quaternions):
            model.qpos_spring[address : address + 4] = quaternion

    def apply_drag(self, model: mujoco.MjModel, data: mujoco.MjData, rate_per_s: float) -> None:
        """Air and internal friction as a drag force −c·m·v on every segment (PyBullet's linear damping)."""
        linear, _ = self.velocities(model, data)
        data.xfrc_applied[self.body_ids, :3] = -rate_per_s * model.body_mass[self.body_ids, None] * linear

    def place(self, model: mujoco.MjModel, data: mujoco.MjData, nodes: np.ndarray) -> None:
        """Set the chain on (n+1, 3) nodes spaced by ℓ, at rest, each segment level across."""
        frames = [_frame(nodes[k + 1] - nodes[k]) for k in range(self.segments)]
        quaternion = np.zeros(4)
        mujoco.mju_mat2Quat(quaternion, frames[0].flatten())
        first = self.qpos_addresses[0]
        data.qpos[first : first + 3] = nodes[0]
        data.qpos[first + 3 : first + 7] = quaternion
        for k in range(1, self.segments):
            mujoco.mju_mat2Quat(quaternion, (frames[k - 1].T @ frames[k]).flatten())
            address = self.qpos_addresses[k]
            data.qpos[address : address + 4] = quaternion
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)


def _cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a × b of two (n, 3) arrays, written out: the drag needs it at every physics
    step, and ``np.cross`` spends most of its ~50 µs on checking and moving axes."""
    (a1, a2, a3), (b1, b2, b3) = a.T, b.T
    product = np.empty_like(a)
    product[:, 0] = a2 * b3 - a3 * b2
    product[:, 1] = a3 * b1 - a1 * b3
    product[:, 2] = a1 * b2 - a2 * b1
    return product


def _frame(direction: np.ndarray) -> np.ndarray:
    """A rotation whose x-axis is ``direction`` and whose y-axis is horizontal."""
    x = direction / np.linalg.norm(direction)
    y = np.cross([0.0, 0.0, 1.0], x)
    if np.linalg.norm(y) < 1e-9:
        y = np.array([0.0, 1.0, 0.0])
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])
