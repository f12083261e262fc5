"""Every guard fires on the fault it is for, and stays quiet on a rod lying on the table."""

import numpy as np

from leobt.backends.sim.guards import (
    GuardLimits, box_walls, check_finite, check_speed, check_table, check_walls,
)
from leobt.catalog import parse_box
from leobt.scenario import TableSpec

BOX = parse_box("270x207x80")
WALLS = box_walls(BOX, 0.005)
R = 0.019
LIMITS = GuardLimits()


def _rod(z: float, x0: float = -0.1, x1: float = 0.1, y: float = 0.0) -> np.ndarray:
    return np.column_stack([np.linspace(x0, x1, 6), np.full(6, y), np.full(6, z)])


def test_a_rod_resting_inside_the_box_passes_every_guard():
    rod = _rod(R)
    assert check_finite(rod, np.zeros((5, 3))) is None
    assert check_speed(np.zeros((5, 3)), LIMITS) is None
    assert check_table(rod, R, TableSpec(), LIMITS) is None
    assert check_walls(rod, R, WALLS, LIMITS) is None


def test_nan_is_reported():
    rod = _rod(R)
    rod[3, 1] = np.nan
    assert "not finite" in check_finite(rod, np.zeros((5, 3)))


def test_exploding_speed_is_reported_with_the_segment():
    velocities = np.zeros((5, 3))
    velocities[2] = [0.0, 30.0, 0.0]
    message = check_speed(velocities, LIMITS)
    assert "segment 2" in message and "30.0 m/s" in message


def test_a_rod_sunk_into_the_table_is_reported_but_not_beyond_the_table_edge():
    assert "into the table" in check_table(_rod(0.0), R, TableSpec(), LIMITS)
    far = TableSpec(center_xy_m=(5.0, 5.0))
    assert check_table(_rod(0.0), R, far, LIMITS) is None


def test_a_rod_through_a_thin_wall_is_caught_between_its_nodes():
    # Nodes 90 mm apart on either side of the 5 mm +x wall at x = 135 mm.
    rod = np.array([[0.09, 0.0, 0.04], [0.18, 0.0, 0.04]])
    assert "+x wall" in check_walls(rod, R, WALLS, LIMITS)
    above = rod + [0.0, 0.0, 0.1]
    assert check_walls(above, R, WALLS, LIMITS) is None


def test_a_rod_end_standing_close_to_a_wall_is_not_inside_it():
    # The rod's end 5 mm from the +x wall's inner face (x = 135 mm): its rounded end is clear.
    rod = np.array([[-0.1, 0.0, R], [0.13, 0.0, R]])
    assert check_walls(rod, R, WALLS, LIMITS) is None
    # 11.5 mm past the face, the end is in the wall.
    assert "+x wall" in check_walls(rod + [0.007 + R / 2, 0.0, 0.0], R, WALLS, LIMITS)


def test_a_rod_end_square_against_a_wall_is_read_as_deep_as_it_is_pressed_in():
    # The end of a rod along x pressed 2 mm past the +x wall's inner face (x = 135 mm): its
    # rounded end is 2 mm in the wall, under the tolerance; 10 mm past the face is over it.
    rod = np.array([[-0.1, 0.0, R], [0.137, 0.0, R]])
    assert check_walls(rod, R, WALLS, LIMITS) is None
    assert "went 10.0 mm into the box's +x wall" in check_walls(rod + [0.008, 0.0, 0.0], R, WALLS, LIMITS)
