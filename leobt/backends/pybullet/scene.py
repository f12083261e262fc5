"""The static cell: the table as a thick box (soft bodies ignore planes) and the box's four walls."""

from __future__ import annotations

import math

import pybullet as p
from scipy.spatial.transform import Rotation

from leobt.backends.sim.guards import Slab, box_walls
from leobt.scenario import Scenario


def _static_box(client: int, lower, upper, color, yaw: float = 0.0, centre=None, friction: float = 0.8,
                visible: bool = True) -> int:
    half = [(u - l) / 2 for l, u in zip(lower, upper)]
    centre = centre or [(u + l) / 2 for l, u in zip(lower, upper)]
    collision = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
    if visible:
        visual = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=color, physicsClientId=client)
    else:  # without a visual shape PyBullet would draw the collision box; give it a speck inside
        visual = p.createVisualShape(p.GEOM_BOX, halfExtents=[1e-4] * 3, rgbaColor=color, physicsClientId=client)
    body = p.createMultiBody(0.0, collision, visual, basePosition=centre,
                             baseOrientation=Rotation.from_euler("z", yaw).as_quat().tolist(), physicsClientId=client)
    p.changeDynamics(body, -1, lateralFriction=friction, physicsClientId=client)
    return body


TABLE_RGB = (140, 115, 90)


def build_table(client: int, scenario: Scenario, friction: float, visible: bool) -> int:
    """The table top at z = 0, ``thickness`` deep, at the scenario's centre and yaw.

    Headless, it has no visual shape: the camera draws its top analytically (a plane), since
    PyBullet's CPU renderer spends ~45 ms shading a box that fills a 640 x 480 view.
    """
    table = scenario.table
    cx, cy = table.center_xy_m
    sx, sy = table.size_xy_m
    lower = [cx - sx / 2, cy - sy / 2, -table.thickness_m]
    upper = [cx + sx / 2, cy + sy / 2, 0.0]
    return _static_box(client, lower, upper, tuple(v / 255 for v in TABLE_RGB) + (1.0,), yaw=table.yaw_rad,
                       centre=[cx, cy, -table.thickness_m / 2], friction=friction, visible=visible)


def build_walls(client: int, scenario: Scenario, friction: float) -> tuple[tuple[Slab, ...], list[int]]:
    """The box's walls as static slabs; the floor is the table top."""
    slabs = box_walls(scenario.box, scenario.wall_thickness_m)
    bodies = [_static_box(client, s.lower.tolist(), s.upper.tolist(), (0.75, 0.6, 0.4, 1), friction=friction) for s in slabs]
    return slabs, bodies


def yaw_of(quaternion) -> float:
    """The rotation about z of an orientation that keeps z vertical."""
    x, y, z, w = quaternion
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
