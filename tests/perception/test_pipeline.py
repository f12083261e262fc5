"""perceive on rendered frames of known rods: order, centre line, l_O, d_O, the split, failures."""

import numpy as np

from leobt.catalog import parse_object
from leobt.geometry.correspondence import cumulative_length
from leobt.perception import DepthFrame, PerceptionConfig, perceive
from leobt.perception.graph import arc_length_on
from leobt.perception.synthetic import (
    Rod, arc_centreline, climb_along_wall, end_over_wall, render, resample, straight_centreline, top_view_camera,
)

from .conftest import frame_of


def _distance_to_line(points_xy: np.ndarray, line_xy: np.ndarray) -> np.ndarray:
    """Distance of points to a densely sampled polyline (its vertices)."""
    return np.min(np.linalg.norm(points_xy[:, None] - line_xy[None], axis=2), axis=1)


def _heading_error_deg(skeleton: np.ndarray, heading_rad: float) -> float:
    """Angle between a skeleton's first-to-last chord and a heading."""
    chord = skeleton[-1, :2] - skeleton[0, :2]
    return float(np.degrees(np.arccos(np.dot(chord / np.linalg.norm(chord), [np.cos(heading_rad), np.sin(heading_rad)]))))


def _check_skeleton(result, leo, line, box):
    """The skeleton follows the true centre line, in order, ending at the end farther from the box."""
    assert result.ok, result.reason
    assert abs(result.length_m / leo.length_m - 1) < 0.03
    assert abs(result.width_m / leo.width_m - 1) < 0.10
    xy = result.skeleton[:, :2]
    assert np.mean(_distance_to_line(xy, line[:, :2])) < 0.004
    step = np.diff(arc_length_on(xy, line[:, :2]))
    assert np.all(step > -0.002) or np.all(step < 0.002), "skeleton out of order"
    # Centre-line height: the rod lies on the table, its axis at d_O/2.
    assert np.median(np.abs(result.skeleton[1:-1, 2] - leo.width_m / 2)) < 0.005
    box_gap = lambda p: np.linalg.norm(np.maximum(np.abs(p) - [box.length_m / 2, box.width_m / 2], 0))  # noqa: E731
    assert box_gap(xy[-1]) >= box_gap(xy[0])


def test_arc_uses_the_polar_method(arc_scene, box):
    leo, line, frame = arc_scene
    result = perceive(frame, box)
    assert result.method == "polar" and result.polar_unfit == ""
    _check_skeleton(result, leo, line, box)
    assert len(result.inside_points) == 0 and result.nothing_outside is False


def test_straight_rod_beside_the_box_falls_back_to_the_graph(straight_scene, box):
    leo, line, frame = straight_scene
    result = perceive(frame, box)
    assert result.method == "graph" and result.polar_unfit
    _check_skeleton(result, leo, line, box)


def test_s_shape_is_ordered_by_the_graph(s_scene, box):
    leo, line, frame = s_scene
    result = perceive(frame, box)
    assert result.method == "graph"
    _check_skeleton(result, leo, line, box)


def test_the_method_can_be_forced(arc_scene, box):
    leo, line, frame = arc_scene
    result = perceive(frame, box, PerceptionConfig(method="graph"))
    assert result.method == "graph"
    _check_skeleton(result, leo, line, box)


def test_partly_packed_rod_is_split_at_the_wall(packed_scene, box):
    leo, line, frame = packed_scene
    result = perceive(frame, box)
    assert result.ok, result.reason
    inside = result.inside_points
    assert len(inside) > 100
    assert np.all(np.abs(inside[:, 0]) < box.length_m / 2) and np.all(np.abs(inside[:, 1]) < box.width_m / 2)
    out = np.abs(result.outside_points[:, :2])
    assert np.all((out[:, 0] >= box.length_m / 2) | (out[:, 1] >= box.width_m / 2))
    assert np.all(result.outside_points[:, 0] > 0.1)  # the rod leaves over the +x wall
    # P^O starts where the rod leaves the box and ends at its free end (x = 0.60 m).
    assert abs(result.skeleton[0, 0] - box.length_m / 2) < 0.02
    assert abs(result.skeleton[-1, 0] - 0.60) < 0.01
    outside = line[line[:, 0] >= box.length_m / 2]
    assert abs(result.outside_length_m / cumulative_length(outside)[-1] - 1) < 0.04
    assert abs(result.length_m / cumulative_length(line)[-1] - 1) < 0.06  # packed part from its area


def test_occlusion_gap_is_bridged(arc_scene, box):
    leo, line, frame = arc_scene
    depth = frame.depth.copy()
    depth[:, 300:330] = 0.0  # a band with no return across the rod, as a gripper's shadow
    result = perceive(DepthFrame(depth, frame.K, frame.T_box_camera), box)
    assert result.ok, result.reason
    assert np.mean(_distance_to_line(result.skeleton[:, :2], line[:, :2])) < 0.006


def test_failures_are_results(arc_scene, box):
    _, _, frame = arc_scene
    nan = perceive(DepthFrame(np.full(frame.shape, np.nan), frame.K, frame.T_box_camera), box)
    assert not nan.ok and "no valid depth" in nan.reason
    table = np.where(frame.depth > 0, frame.T_box_camera[2, 3], 0.0)  # a flat table 1.1 m below
    empty = perceive(DepthFrame(table, frame.K, frame.T_box_camera), box)
    assert not empty.ok and empty.reason == "no object in view"
    cut = perceive(frame, box, PerceptionConfig(workspace_half_m=(0.2, 0.5)))  # the arc reaches |x| = 0.29 m
    assert not cut.ok and "cut by the workspace" in cut.reason


def test_object_cut_by_the_image_border(box):
    leo = parse_object("PEF-558")
    line = straight_centreline(leo.length_m, (0.1, -0.3), 0.0, leo.width_m / 2)  # runs past x = 0.66
    result = perceive(frame_of(line, "PEF-558", camera={"height_m": 0.8}), box)
    assert not result.ok and result.reason == "object cut by the image border"


def test_wide_pillow_centre_line_lies_on_its_axis(box):
    """NL-600 (98 mm): the section means lean ~8 mm towards the camera and the graph's slices
    wander; the skeleton on the top ridge follows the axis, so the arc about the box is not short
    and the straight pillow not long."""
    leo = parse_object("NL-600")
    radius = 0.25 + leo.width_m / 2
    arc = arc_centreline(leo.length_m, radius, -np.pi / 2 - leo.length_m / radius / 2, leo.width_m / 2)
    straight = straight_centreline(leo.length_m, (-leo.length_m / 2, -0.19 - leo.width_m / 2), 0.02, leo.width_m / 2)
    for seed, line in enumerate((arc, straight)):
        result = perceive(frame_of(line, "NL-600", seed=seed), box)
        assert result.ok, result.reason
        assert np.mean(_distance_to_line(result.skeleton[:, :2], resample(line, 0.001)[:, :2])) < 0.003
        assert abs(result.length_m / leo.length_m - 1) < 0.015


def test_a_short_end_left_outside_is_a_straight_stub(box):
    """PEF-972 packed but for its last 45 mm, which leaves over the −x wall 17° off the wall's
    normal, propped up on the rim: a blob about as long as it is wide, along the polar rays.
    Its skeleton runs from the wall out to the free end along the rod (within 8°)."""
    leo = parse_object("PEF-972")
    heading = np.radians(163.0)
    wall_x = -box.length_m / 2
    root = np.array([wall_x + 0.01, -0.01])
    inside = np.column_stack([np.linspace(0.10, root[0], 60), np.full(60, root[1])])
    out = root + np.outer(np.linspace(0, 0.065, 30), [np.cos(heading), np.sin(heading)])
    path = np.vstack([inside, out[1:]])
    rise = np.clip((0.0 - path[:, 0]) / (0.0 - wall_x), 0, None) ** 3  # on the floor, up onto the rim
    line = np.column_stack([path, leo.width_m / 2 + (box.height_m + 0.02) * np.minimum(rise, 1.3)])
    result = perceive(frame_of(line, "PEF-972", seed=5), box)
    assert result.ok, result.reason
    assert result.method == "stub"
    assert _heading_error_deg(result.skeleton, heading) < 8.0
    assert np.linalg.norm(result.skeleton[-1, :2] - line[-1, :2]) < 0.012


def test_an_end_lying_along_a_rim_is_a_stub_along_the_rim_to_its_free_end(box):
    """PUF-700's end climbs along the +x wall onto its rim: what the camera sees beyond the wall
    is a sliver 40-50 mm along the rim and 9 mm out, too few sections for the graph. It is a
    stub sliced along the rod around it: along the rim, ordered to the object's free end."""
    line = climb_along_wall(box, parse_object("PUF-700").width_m)
    for seed in (1, 2):
        result = perceive(frame_of(line, "PUF-700", seed=seed), box)
        assert result.ok, result.reason
        assert result.method == "stub"
        chord = result.skeleton[-1, :2] - result.skeleton[0, :2]
        assert chord[1] > 2 * abs(chord[0])  # along the rim, towards +y
        assert np.linalg.norm(result.skeleton[-1, :2] - line[-1, :2]) < 0.015


def test_an_end_pushed_over_a_rim_is_a_stub_across_the_wall(box):
    """PUF-700's end runs into the +x wall and is bent up it, 12 mm over the rim: a sliver
    about as wide as the rod and less far out, whose root and tip bands alone swung its axis
    58° and put the grasp on its flank. Sliced along the rod around it, the skeleton runs out
    across the wall, on the rod's centre line, to the end, and its width is about d_O."""
    leo = parse_object("PUF-700")
    line = end_over_wall(box, leo.width_m)
    for seed in (1, 2):
        result = perceive(frame_of(line, "PUF-700", seed=seed), box)
        assert result.ok, result.reason
        assert result.method == "stub"
        chord = result.skeleton[-1, :2] - result.skeleton[0, :2]
        assert chord[0] > 3 * abs(chord[1])  # out across the +x wall
        assert np.all(np.abs(result.skeleton[:, 1] - line[-1, 1]) < 0.006)
        # Seen from above, the end face, tilted with the climb, reaches d_O/2·sin(tilt) past the
        # centre line's end; the skeleton's end goes to the farthest points seen (within a voxel
        # and the 2 mm the other end tests allow).
        tilt = np.arctan2(line[-1, 2] - line[-2, 2], line[-1, 0] - line[-2, 0])
        reach = leo.width_m / 2 * np.sin(tilt) + PerceptionConfig().voxel_m + 0.002
        assert np.linalg.norm(result.skeleton[-1, :2] - line[-1, :2]) < reach
        assert abs(result.width_m / leo.width_m - 1) < 0.3


def test_a_tail_over_a_rim_beside_a_turn_on_the_floor_keeps_its_own_direction(box):
    """PEF-972's tail crosses the −x rim at 150°, 43 mm out and 50 mm along the wall, over the
    outer loop's −x turn lying on the floor along the wall: a sliver by its spread, whose axis
    comes from the rod climbing to the rim, not from the turn below it (with the turn's points,
    42° off)."""
    leo = parse_object("PEF-972")
    lx = box.length_m / 2
    heading = np.radians(150.0)
    start = np.array([-0.04, -0.045])
    reach = (lx + 0.043 + start[0]) / -np.cos(heading)  # to 43 mm beyond the wall's inner face
    tail = straight_centreline(reach, tuple(start), heading, leo.width_m / 2)
    tail[:, 2] += 0.9 * np.maximum(-0.06 - tail[:, 0], 0.0)  # climbing from x = −60 mm (MuJoCo: 0.9)
    turn = straight_centreline(0.16, (-lx + leo.width_m / 2 + 0.002, -0.08), np.pi / 2, leo.width_m / 2)
    K, T = top_view_camera()
    for seed in (1, 2):
        frame = render(K, T, (480, 640), [Rod(turn, leo.section), Rod(tail, leo.section)], box, seed=seed)
        result = perceive(frame, box)
        assert result.ok, result.reason
        assert result.method == "stub"
        assert _heading_error_deg(result.skeleton, heading) < 10.0
