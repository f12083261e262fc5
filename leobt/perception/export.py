"""The perceived clouds as a PLY file, for a look in any point-cloud viewer (MeshLab, CloudCompare,
open3d): P inside the box in blue, the points outside in orange, the skeleton P^O in red."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from leobt.errors import LeobtError
from leobt.perception.pipeline import Perception

COLOURS = {"inside": (0.12, 0.47, 0.71), "outside": (1.0, 0.5, 0.05), "skeleton": (0.84, 0.15, 0.16)}


def write_ply(perception: Perception, path: str | Path) -> int:
    """Write P, the outside points and P^O (box frame, metres) to ``path``; returns the point count."""
    import open3d as o3d  # loaded only here: a few hundred ms that perceiving never needs

    parts = {name: np.asarray(points, dtype=float).reshape(-1, 3) for name, points in
             (("inside", perception.inside_points), ("outside", perception.outside_points), ("skeleton", perception.skeleton))}
    points = np.concatenate(list(parts.values()))
    colours = np.concatenate([np.tile(COLOURS[name], (len(part), 1)) for name, part in parts.items()])
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(points))
    cloud.colors = o3d.utility.Vector3dVector(colours)
    if not o3d.io.write_point_cloud(str(path), cloud):
        raise LeobtError(f"{path}: could not write the point cloud (is the folder there and writable?)")
    return len(points)
