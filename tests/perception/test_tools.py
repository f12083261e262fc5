"""Self-filtering: a frame that carries the grippers' poses (DepthFrame.tools) loses them, and
nothing else, however high the object rises."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

from leobt.backends.pybullet.gripper import PALM_OVERHANG_M, GripperGeometry
from leobt.catalog import parse_object
from leobt.geometry.correspondence import cumulative_length
from leobt.perception import perceive
from leobt.perception.frame import DepthFrame
from leobt.perception.synthetic import Rod, render, resample, top_view_camera
from leobt.perception.tools import on_tools

from .conftest import BOX
from .test_grippers import FINGER_THICKNESS_M, gripper_blocks

LEO = parse_object("PEF-972")
HIGH_VIEW = {"height_m": 1.6, "size_px": (1024, 768), "centre_xy_m": (0.1, 0.0)}


def tool_row(tool: np.ndarray, width_m: float) -> list[float]:
    """The frame's ``tools`` row of the simulator's gripper at a tool point, jaws along x."""
    jaws = GripperGeometry.for_width(width_m).jaws
    return [*tool, 0.0, jaws.length_m / 2 + PALM_OVERHANG_M, jaws.opening_m / 2 + FINGER_THICKNESS_M + PALM_OVERHANG_M,
            jaws.reach_below_m]


def test_points_within_a_turned_gripper_above_its_fingers_tips_are_its():
    tools = np.array([[0.1, 0.2, 0.05, np.pi / 2, 0.02, 0.04, 0.01]])  # turned: its length along y
    points = np.array([
        [0.1, 0.215, 0.30],   # above its footprint, high up: the arm behind it
        [0.135, 0.2, 0.05],   # 35 mm off along x, within its half width
        [0.1, 0.25, 0.05],    # 50 mm off along y: beyond its half length and the margin
        [0.1, 0.2, 0.035],    # under its fingers' tips (z − reach below − margin = 0.03): kept
        [0.1, 0.2, 0.025],
    ])
    assert on_tools(points, tools, margin_m=0.01).tolist() == [True, True, False, True, False]
    assert not on_tools(points, np.empty((0, 7)), 0.01).any()


def test_tools_survive_the_npz_round_trip(tmp_path):
    K, T = top_view_camera()
    tools = np.array([tool_row(np.array([0.0, 0.0, 0.05]), LEO.width_m)])
    frame = DepthFrame(np.ones((4, 5)), K, T, tools=tools)
    frame.save_npz(tmp_path / "f.npz")
    assert np.array_equal(DepthFrame.load_npz(tmp_path / "f.npz").tools, tools)


@pytest.fixture(scope="module")
def levered_tail():
    """PEF-972's state after its first cycle: packed along −y from the +x end, pressed there by
    the assistant's closed jaws, then levered up over the −x rim at 45° to 0.4 m, the active
    arm's open gripper left at z(t0) = 0.28 m right above where it rises off the floor."""
    d, y = LEO.width_m, -0.07
    floor = np.column_stack([np.linspace(0.11, -0.07, 40), np.full(40, y), np.full(40, d / 2)])
    rise = np.linspace(0.0, 0.42, 80)
    tail = np.column_stack([-0.07 - rise, np.full(80, y), d / 2 + rise])
    line = np.vstack([floor, tail[1:]])
    press_tool = np.array([0.06, y, d + GripperGeometry.for_width(d).jaws.reach_below_m - 0.006])
    left_tool = np.array([-0.07, y, 0.28])
    blocks = gripper_blocks(press_tool, 0.0, d) + gripper_blocks(left_tool, GripperGeometry.for_width(d).jaws.opening_m, d)
    K, T = top_view_camera(**HIGH_VIEW)
    frame = render(K, T, (768, 1024), [Rod(line, LEO.section)], BOX, seed=7, blocks=blocks)
    frame.tools = np.array([tool_row(press_tool, d), tool_row(left_tool, d)])
    return line, frame


def test_a_levered_tail_is_seen_whole_once_the_grippers_are_removed_by_their_poses(levered_tail):
    line, frame = levered_tail
    result = perceive(frame, BOX)
    assert result.ok, result.reason
    outside = line[line[:, 0] <= -BOX.length_m / 2]
    assert result.outside_length_m == pytest.approx(cumulative_length(outside)[-1], rel=0.05)
    assert result.skeleton[-1, 2] == pytest.approx(line[-1, 2], abs=0.02)  # its free end, 0.44 m up
    # nothing of the grippers is left: every point lies on the rod's surface (plus the noise at
    # 1.6 m, on a 45° slope), none on a palm (10 mm and more above the rod). Without the poses
    # the climb rule keeps ~700 points of the pressing palm here, up to 78 mm off the rod.
    dense = resample(line, 0.001)
    for points in (result.inside_points, result.outside_points):
        assert (cKDTree(dense).query(points)[0] - LEO.width_m / 2).max() < 0.008
