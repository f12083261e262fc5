"""Room for the open jaws at a grasp beside a wall: the grasp slides across the object.

The open fingers stand d_O/2 + spare from the grasped centre line on each side (spare: what
the opening leaves beside the object, (opening − d_O)/2) and are a finger's thickness thick.
Lowered on an object lying a few millimetres from a wall, the finger on the wall's side lands
on the rim (seed 6 of the benches lays rods 8-9 mm from the −y wall's outer face where the
first grasp falls: the open jaws reach 8-10 mm over the wall). The jaws' centre may move
across the object, away from the wall, by up to spare − a small gap (the near finger must
still come down beside the object, not on it); closing then holds the object off-centre or
pushes it over.

Footprints are rectangles in the box's horizontal plane: the walls as the slabs outside the
inner faces (``Box.wall_slabs``), the open jaws as their length along the object by the span
of their fingers' outer faces across it, turned by the grasp's yaw.
"""

from __future__ import annotations

import numpy as np

from leobt.catalog import Box
from leobt.geometry.pose import Pose4

SHIFT_STEP_M = 0.0005
"""The resolution of the search for the smallest sideways shift that clears the walls."""


def rectangle_corners(centre: np.ndarray, axis: np.ndarray, half_along: float, half_across: float) -> np.ndarray:
    """(4, 2) corners of a rectangle with ``half_along`` along the unit ``axis`` and ``half_across`` across it."""
    normal = np.array([-axis[1], axis[0]])
    signs = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float)
    return centre + signs[:, :1] * half_along * axis + signs[:, 1:] * half_across * normal


def separation(a: np.ndarray, b: np.ndarray) -> float:
    """Signed distance between two convex polygons (corners in order): the gap between them,
    or minus the least overlap along their edge normals when they intersect."""
    overlaps = []
    for polygon in (a, b):
        edges = np.roll(polygon, -1, axis=0) - polygon
        for edge in edges:
            normal = np.array([-edge[1], edge[0]]) / np.linalg.norm(edge)
            pa, pb = a @ normal, b @ normal
            overlaps.append(min(pa.max() - pb.min(), pb.max() - pa.min()))
    if min(overlaps) <= 0:
        return _gap(a, b)
    return -min(overlaps)


def _gap(a: np.ndarray, b: np.ndarray) -> float:
    """Distance between two disjoint convex polygons: the nearest corner of one to an edge of the other."""
    def corner_to_edges(points: np.ndarray, polygon: np.ndarray) -> float:
        start, end = polygon, np.roll(polygon, -1, axis=0)
        edge = end - start
        t = np.clip(np.einsum("pek,ek->pe", points[:, None] - start[None], edge) / np.einsum("ek,ek->e", edge, edge), 0, 1)
        nearest = start[None] + t[..., None] * edge[None]
        return float(np.linalg.norm(points[:, None] - nearest, axis=2).min())

    return min(corner_to_edges(a, b), corner_to_edges(b, a))


def _box_corners(lower: tuple[float, ...], upper: tuple[float, ...]) -> np.ndarray:
    """(4, 2) corners of an axis-aligned solid's horizontal footprint, in order."""
    (x0, y0), (x1, y1) = lower[:2], upper[:2]
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])


def jaws_footprint(grasp: Pose4, width_m: float, spare_m: float, thickness_m: float, length_m: float) -> np.ndarray:
    """The open jaws' footprint at a grasp, outer face to outer face: d_O/2 + spare + t either
    side of its centre across them (a wall may be under neither finger nor between them)."""
    along = np.array([np.cos(grasp.theta), np.sin(grasp.theta)])
    return rectangle_corners(np.array([grasp.x, grasp.y]), along, length_m / 2, width_m / 2 + spare_m + thickness_m)


def wall_room(grasp: Pose4, box: Box, wall_thickness_m: float, width_m: float, spare_m: float,
              thickness_m: float, length_m: float) -> float:
    """The open jaws' least distance from the walls at a grasp (negative: that far into one);
    infinite when the fingertips stay above the rim (a grasp on an object in the air)."""
    if grasp.z - width_m / 2 >= box.height_m:
        return float("inf")
    walls = [_box_corners(lower, upper) for _, lower, upper in box.wall_slabs(wall_thickness_m)]
    jaws = jaws_footprint(grasp, width_m, spare_m, thickness_m, length_m)
    return min(separation(jaws, wall) for wall in walls)


def grasp_clear_of_walls(grasp: Pose4, box: Box, wall_thickness_m: float, width_m: float, spare_m: float,
                         thickness_m: float, length_m: float, clearance_m: float, finger_gap_m: float) -> Pose4:
    """The grasp moved across the object by the least shift (at most spare − ``finger_gap_m``)
    that gives the open fingers ``clearance_m`` from every wall; the one with the most room
    when no shift gives that much; the grasp itself when it already has it."""
    def room(shift: float) -> float:
        return wall_room(_slid(grasp, shift), box, wall_thickness_m, width_m, spare_m, thickness_m, length_m)

    if room(0.0) >= clearance_m:
        return grasp
    limit = max(spare_m - finger_gap_m, 0.0)
    steps = np.arange(SHIFT_STEP_M, limit + 1e-12, SHIFT_STEP_M)
    shifts = np.concatenate([[0.0], np.ravel(np.column_stack([steps, -steps]))])
    rooms = np.array([room(shift) for shift in shifts])
    enough = np.nonzero(rooms >= clearance_m)[0]
    return _slid(grasp, shifts[enough[0]] if len(enough) else shifts[int(np.argmax(rooms))])


def _slid(grasp: Pose4, shift: float) -> Pose4:
    """The grasp moved by ``shift`` across the jaws (along the tool's y, towards +y at θ = 0)."""
    return Pose4(grasp.x - shift * np.sin(grasp.theta), grasp.y + shift * np.cos(grasp.theta), grasp.z, grasp.theta)
