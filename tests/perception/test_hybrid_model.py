"""HybridModel: the split s from the outside length, e, and P completed with the template."""

import json
from dataclasses import replace

import numpy as np

from leobt.catalog import parse_box
from leobt.cli.main import main
from leobt.geometry.correspondence import cumulative_length, split_index
from leobt.geometry.template import spiral_template
from leobt.perception import DepthFrame, HybridModel, perceive


def test_split_and_shape_difference(packed_scene, box):
    leo, line, frame = packed_scene
    result = perceive(frame, box)
    template = spiral_template(box, leo)
    model = HybridModel.build(result, template)
    # P ends on the template where the rod's inside part ends (it lies along the template's first
    # segment), give or take a spacing and the rounded end (d_O/2); the catalogue length (972 mm)
    # less the outside length over-reads it: the scene's rod is shorter than the catalogue's.
    inside = line[(np.abs(line[:, 0]) < box.length_m / 2) & (np.abs(line[:, 1]) < box.width_m / 2)]
    packed_length = cumulative_length(inside)[-1]
    assert abs(template.arclength[model.s - 1] - packed_length) < template.spacing_m + leo.width_m / 2
    by_outside = split_index(template.length_to_end, result.outside_length_m)
    assert model.s < by_outside
    # p̂_i exists where P^O is as long as p*_i's length to the end: from the outside split on.
    assert np.all(np.isnan(model.corresponding[:by_outside])) and np.all(np.isfinite(model.corresponding[by_outside:]))
    # p̂_M is the free end p^O_N.
    assert np.allclose(model.corresponding[-1], result.skeleton[-1])
    assert np.isfinite(model.difference.e) and model.difference.s == model.s
    assert not model.nothing_outside and model.outside_count == len(result.outside_points)


def _seeing(frame: DepthFrame, where) -> np.ndarray:
    """The pixels whose depth return lies where ``where(box-frame points)`` holds."""
    rows, cols = np.indices(frame.shape)
    rays = np.stack([cols, rows, np.ones(frame.shape)], axis=-1) @ np.linalg.inv(frame.K).T
    camera = rays * frame.depth[..., None]
    return where(camera @ frame.T_box_camera[:3, :3].T + frame.T_box_camera[:3, 3])


def test_occluded_packed_part_is_filled_from_the_template(packed_scene, box):
    leo, _, frame = packed_scene
    template = spiral_template(box, leo)
    clear = HybridModel.build(perceive(frame, box), template)
    # A shadow 100 mm long across the packed part's middle (a palm and its fingers, wider than a gripper) hides part of P.
    depth = frame.depth.copy()
    depth[_seeing(frame, lambda p: (p[..., 0] > -0.06) & (p[..., 0] < 0.04) & (np.abs(p[..., 1]) < box.width_m / 2))] = 0.0
    result = perceive(DepthFrame(depth, frame.K, frame.T_box_camera), box)
    model = HybridModel.build(result, template)
    assert model.s == clear.s  # P still ends where it did: the split walks across the unseen run
    packed = model.template.points[: model.s]
    assert model.occluded.any()
    assert np.all((packed[model.occluded, 0] > -0.06 + leo.width_m) & (packed[model.occluded, 0] < 0.04 - leo.width_m))
    assert len(model.completed_inside) == len(result.inside_points) + model.occluded.sum()


def test_split_is_where_p_ends_when_the_tail_is_out_of_view(packed_scene, box):
    # The far part of P^O unseen (a tail standing above the camera's view): the length outside
    # reads short, catalogue minus outside over-reads s, and P still says where the packed part ends.
    leo, _, frame = packed_scene
    result = perceive(frame, box)
    template = spiral_template(box, leo)
    along = cumulative_length(result.skeleton)
    cut = replace(result, skeleton=result.skeleton[along <= along[-1] - 0.2])
    seen, unseen_tail = HybridModel.build(result, template), HybridModel.build(cut, template)
    assert unseen_tail.s == seen.s
    assert split_index(template.length_to_end, cut.outside_length_m) > seen.s + 0.2 / template.spacing_m - 2
    assert np.isfinite(unseen_tail.difference.e)  # e_out over the template points with a p̂_i


def test_cli_reads_a_written_frame(arc_scene, tmp_path, capsys):
    leo, _, frame = arc_scene
    frame.save_npz(tmp_path / "frame.npz")
    code = main(["perceive", str(tmp_path / "frame.npz"), "--box", "270x207x80", "--json", "--plot", str(tmp_path / "p.png")])
    report = json.loads(capsys.readouterr().out)
    assert code == 0 and report["ok"]
    assert abs(report["length_mm"] / (leo.length_m * 1e3) - 1) < 0.03
    assert len(report["skeleton_mm"]) == report["skeleton_points"] > 10
    assert (tmp_path / "p.png").stat().st_size > 1000


def test_cli_writes_the_clouds_as_ply_for_a_viewer(arc_scene, tmp_path, capsys):
    import open3d as o3d

    leo, line, frame = arc_scene
    frame.save_npz(tmp_path / "frame.npz")
    assert main(["perceive", str(tmp_path / "frame.npz"), "--box", "270x207x80", "--ply", str(tmp_path / "c.ply")]) == 0
    cloud = o3d.io.read_point_cloud(str(tmp_path / "c.ply"))
    points, colours = np.asarray(cloud.points), np.asarray(cloud.colors)
    result = perceive(frame, parse_box("270x207x80"))
    assert len(points) == len(result.inside_points) + len(result.outside_points) + len(result.skeleton)
    red = np.all(np.isclose(colours, [0.84, 0.15, 0.16], atol=0.01), axis=1)
    assert np.allclose(points[red], result.skeleton, atol=1e-6)  # P^O in red, in metres, box frame


def test_cli_failure_exit_codes(arc_scene, tmp_path, capsys):
    _, _, frame = arc_scene
    DepthFrame(np.zeros(frame.shape), frame.K, frame.T_box_camera).save_npz(tmp_path / "empty.npz")
    assert main(["perceive", str(tmp_path / "empty.npz"), "--box", "270x207x80"]) == 1
    assert "no valid depth" in capsys.readouterr().out
    assert main(["perceive", str(tmp_path / "missing.npz"), "--box", "270x207x80"]) == 2
