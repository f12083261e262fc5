"""Room for the open jaws at a grasp beside a wall: footprints, their separation, the shift."""

import math

import numpy as np
import pytest

from leobt.arms import Arm
from leobt.catalog import parse_box, parse_object
from leobt.geometry.grasp_room import grasp_clear_of_walls, rectangle_corners, separation, wall_room
from leobt.geometry.pose import Pose4
from leobt.geometry.reference_points import ReferenceParameters, reference_points
from leobt.geometry.template import spiral_template

BOX = parse_box("270x207x80")
WALL_T, D, SPARE, FINGER, JAW = 0.005, 0.034, 0.010, 0.008, 0.030
OUTER_FACE_Y = -(BOX.width_m / 2 + WALL_T)  # the −y wall's outer face


def square(x: float, y: float, half: float = 0.01) -> np.ndarray:
    return rectangle_corners(np.array([x, y]), np.array([1.0, 0.0]), half, half)


def test_separation_is_the_gap_between_disjoint_squares_and_minus_the_overlap_of_crossing_ones():
    assert separation(square(0, 0), square(0.03, 0)) == pytest.approx(0.01)
    assert separation(square(0, 0), square(0.03, 0.03)) == pytest.approx(math.hypot(0.01, 0.01))
    assert separation(square(0, 0), square(0.015, 0)) == pytest.approx(-0.005)
    turned = rectangle_corners(np.array([0.0, 0.0]), np.array([1.0, 1.0]) / math.sqrt(2), 0.01, 0.01)
    assert separation(turned, square(0.03, 0)) == pytest.approx(0.02 - 0.01 * math.sqrt(2))


def rod_beside_wall(gap_m: float, theta: float = 0.0) -> Pose4:
    """A grasp on a rod lying on the table, its surface ``gap_m`` from the −y wall's outer face."""
    return Pose4(0.0, OUTER_FACE_Y - gap_m - D / 2, D / 2, theta)


def test_the_open_jaws_beside_a_wall_have_the_room_left_after_spare_and_finger():
    assert wall_room(rod_beside_wall(0.030), BOX, WALL_T, D, SPARE, FINGER, JAW) == pytest.approx(0.030 - SPARE - FINGER)
    assert wall_room(rod_beside_wall(0.009), BOX, WALL_T, D, SPARE, FINGER, JAW) == pytest.approx(0.009 - SPARE - FINGER)


def test_jaws_above_the_rim_have_room_however_near_the_wall():
    grasp = rod_beside_wall(0.0)
    assert wall_room(Pose4(grasp.x, grasp.y, BOX.height_m + D, grasp.theta), BOX, WALL_T, D, SPARE, FINGER, JAW) == math.inf


@pytest.mark.parametrize("theta", [0.0, math.pi])
def test_a_grasp_near_a_wall_slides_across_the_rod_away_from_it_by_the_least_that_clears(theta):
    gap, clearance = 0.015, 0.003  # the centred jaws 3 mm into the wall
    grasp = rod_beside_wall(gap, theta)
    moved = grasp_clear_of_walls(grasp, BOX, WALL_T, D, SPARE, FINGER, JAW, clearance_m=clearance, finger_gap_m=0.002)
    assert moved.x == pytest.approx(grasp.x) and moved.z == grasp.z and moved.theta == grasp.theta
    assert grasp.y - moved.y == pytest.approx(SPARE + FINGER - gap + clearance, abs=0.0006)  # the 0.5 mm search step
    assert wall_room(moved, BOX, WALL_T, D, SPARE, FINGER, JAW) >= 0.003 - 1e-9


def test_the_slide_is_at_most_the_spare_less_the_finger_gap():
    grasp = rod_beside_wall(0.0)  # 18 mm into the wall: no slide within the jaws clears it
    moved = grasp_clear_of_walls(grasp, BOX, WALL_T, D, SPARE, FINGER, JAW, clearance_m=0.003, finger_gap_m=0.002)
    assert grasp.y - moved.y == pytest.approx(SPARE - 0.002)


def test_a_grasp_with_room_is_left_where_it_is():
    grasp = rod_beside_wall(0.040)
    assert grasp_clear_of_walls(grasp, BOX, WALL_T, D, SPARE, FINGER, JAW, clearance_m=0.003, finger_gap_m=0.002) == grasp


def test_the_reference_points_slide_a_first_grasp_off_the_wall_the_rod_lies_against():
    scf = parse_object("SCF-558")
    template = spiral_template(BOX, scf, points=150)
    y = OUTER_FACE_Y - 0.009 - scf.width_m / 2  # seed 6 of the benches: 9 mm from the outer face
    x = np.linspace(0.135, 0.135 - scf.length_m, 200)
    skeleton = np.column_stack([x, np.full(200, y), np.full(200, scf.width_m / 2)])
    params = ReferenceParameters()
    refs = reference_points(template, 0, skeleton, Arm.LEFT, params)
    assert refs.grasping.y == pytest.approx(y - (params.jaw_spare_m - params.finger_gap_m), abs=1e-3)  # the most it may
    centred = Pose4(refs.grasping.x, y, refs.grasping.z, refs.grasping.theta)
    assert wall_room(centred, BOX, params.wall_thickness_m, scf.width_m, params.jaw_spare_m,
                     params.finger_thickness_m, params.jaw_length_m) < 0


def test_without_room_across_the_grasp_and_the_placing_point_move_along_to_where_the_rod_leaves_the_wall():
    pef = parse_object("PEF-600")
    template = spiral_template(BOX, pef, points=150)
    params = ReferenceParameters()
    x = np.linspace(0.135, 0.135 - pef.length_m, 200)  # touching the wall's outer face at x = −0.05, 8° off it
    y = OUTER_FACE_Y - pef.width_m / 2 - np.abs(x + 0.05) * math.tan(math.radians(8.0))
    skeleton = np.column_stack([x, y, np.full(200, pef.width_m / 2)])
    straight = np.column_stack([x, np.full(200, OUTER_FACE_Y - 0.06), np.full(200, pef.width_m / 2)])
    planned = reference_points(template, 0, straight, Arm.LEFT, params)
    refs = reference_points(template, 0, skeleton, Arm.LEFT, params)
    assert refs.k != planned.k
    assert abs(template.arclength[refs.k] - template.arclength[planned.k]) <= params.grasp_slide_m + 1e-9
    room = wall_room(refs.grasping, BOX, params.wall_thickness_m, pef.width_m, params.jaw_spare_m,
                     params.finger_thickness_m, params.jaw_length_m)
    assert room >= 0
    along = np.cumsum(np.r_[0, np.linalg.norm(np.diff(skeleton[:, :2], axis=0), axis=1)])
    held = np.interp(along[-1] - template.length_to_end[refs.k], along, x)
    assert refs.grasping.x == pytest.approx(held, abs=0.003)  # p^G is still p̂_k' of the new k'
