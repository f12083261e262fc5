"""Grippers above the object: a closed gripper pressing the rod inside the box and one holding
it outside, rendered like the PyBullet grippers; P, P^O, the split and l_O must not change."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from leobt.backends.pybullet.gripper import FINGER_THICKNESS_M, PALM_HEIGHT_M, GripperGeometry
from leobt.geometry.correspondence import cumulative_length
from leobt.geometry.template import spiral_template
from leobt.perception import HybridModel, PerceptionConfig, perceive
from leobt.perception.synthetic import Block, Rod, render, resample, top_view_camera

from .conftest import BOX, SHAPE


def _off_rod(points: np.ndarray, line: np.ndarray, width_m: float) -> np.ndarray:
    """How far each point lies outside the rod's surface (m): its distance from the centre line
    (densely sampled) less the radius."""
    return cKDTree(resample(line, 0.001)).query(points)[0] - width_m / 2


def _margin(width_m: float) -> float:
    """How far above the object's top ``perceive`` keeps points (m)."""
    config = PerceptionConfig()
    return config.ceiling_margin_m + config.ceiling_margin_ratio * width_m


def press_palm_half_length(width_m: float) -> float:
    """Half the palm's length along the rod (m)."""
    return GripperGeometry.for_width(width_m).jaws.length_m / 2 + 0.005


def gripper_blocks(tool: np.ndarray, gap_m: float, width_m: float) -> tuple[Block, ...]:
    """Palm and two fingers of the simulator's gripper at the tool point, jaws ``gap_m`` apart
    (across y, the rod running along x)."""
    geometry = GripperGeometry.for_width(width_m)
    jaws = geometry.jaws
    palm = Block((tool[0], tool[1], tool[2] + jaws.reach_above_m + PALM_HEIGHT_M / 2),
                 (press_palm_half_length(width_m), jaws.opening_m / 2 + FINGER_THICKNESS_M + 0.005, PALM_HEIGHT_M / 2))
    offset = gap_m / 2 + FINGER_THICKNESS_M / 2
    finger_z = tool[2] - jaws.reach_below_m + geometry.finger_height_m / 2
    fingers = tuple(
        Block((tool[0], tool[1] + side * offset, finger_z), (jaws.length_m / 2, FINGER_THICKNESS_M / 2, geometry.finger_height_m / 2))
        for side in (-1, 1)
    )
    return (palm, *fingers)


@pytest.fixture(scope="module")
def pressed_and_held(packed_scene):
    """The packed scene again with a closed gripper pressing the rod's top inside the box (x =
    −0.05 m) and one holding it outside (x = 0.45 m), fingers either side of it."""
    leo, line, _ = packed_scene
    d = leo.width_m
    reach_below = GripperGeometry.for_width(d).jaws.reach_below_m
    y = line[0, 1]
    press = gripper_blocks(np.array([-0.05, y, d + reach_below]), 0.0, d)
    hold = gripper_blocks(np.array([0.45, y, d / 2]), d, d)
    K, T = top_view_camera()
    frame = render(K, T, SHAPE, [Rod(line, leo.section)], BOX, seed=4, blocks=press + hold)
    return leo, line, frame


def test_grippers_do_not_join_the_object(packed_scene, pressed_and_held, box):
    leo, line, clear_frame = packed_scene
    _, _, frame = pressed_and_held
    clear, result = perceive(clear_frame, box), perceive(frame, box)
    assert result.ok, result.reason
    d = leo.width_m
    # No point of P or outside farther off the rod than the ceiling's margin (plus depth noise):
    # the palms stand 1.6 r + 10 mm (pressing) and 10 mm (holding) above its top; the fingers
    # touch its top (closed, pressing) and its sides (holding).
    assert _off_rod(result.inside_points, line, d).max() < _margin(d) + 0.003
    assert _off_rod(result.outside_points, line, d).max() < _margin(d) + 0.003
    # P^O, l_O and the split as without the grippers (their palms hide 40 mm of the rod each).
    outside = line[line[:, 0] >= box.length_m / 2]
    assert abs(result.outside_length_m / cumulative_length(outside)[-1] - 1) < 0.04
    assert abs(result.outside_length_m / clear.outside_length_m - 1) < 0.02
    # l_O: the packed part (its seen area over d_O) loses at most what the pressing palm hides.
    hidden = 2 * press_palm_half_length(d)
    assert -0.01 < clear.length_m - result.length_m < hidden + 0.01
    assert abs(result.width_m / d - 1) < 0.10
    assert abs(result.skeleton[0, 0] - box.length_m / 2) < 0.02 and abs(result.skeleton[-1, 0] - 0.60) < 0.01
    # The rod runs along y = const; the holder's finger on the camera side, seen beside the
    # part its palm hides, pulls one or two sections towards it by less than a finger's width.
    sideways = np.abs(result.skeleton[:, 1] - line[0, 1])
    assert np.mean(sideways) < 0.003 and np.max(sideways) < FINGER_THICKNESS_M
    template = spiral_template(box, leo)
    assert abs(HybridModel.build(result, template).s - HybridModel.build(clear, template).s) <= 1


def test_grippers_over_an_all_packed_rod_leave_nothing_outside(box, packed_scene):
    """A rod wholly in the box with a gripper pressing it by the wall: the palm reaching over
    the rim must not look like object outside the box."""
    leo, _, _ = packed_scene
    d = leo.width_m
    y = -(box.width_m - d) / 2 + 0.005
    line = np.column_stack([np.linspace(-0.12, 0.12, 61), np.full(61, y), np.full(61, d / 2)])
    reach_below = GripperGeometry.for_width(d).jaws.reach_below_m
    press = gripper_blocks(np.array([0.0, y, d + reach_below]), 0.0, d)
    assert press[0].centre[1] - press[0].half_extents[1] < -box.width_m / 2  # the palm overhangs the wall
    K, T = top_view_camera()
    result = perceive(render(K, T, SHAPE, [Rod(line, leo.section)], box, seed=5, blocks=press), box)
    assert result.ok and result.nothing_outside
    assert _off_rod(result.inside_points, line, d).max() < _margin(d) + 0.003
