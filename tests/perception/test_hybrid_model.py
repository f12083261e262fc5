"""HybridModel: the split s from the outside length, e, and P completed with the template."""

import json

import numpy as np

from leobt.cli.main import main
from leobt.geometry.correspondence import split_index
from leobt.geometry.template import spiral_template
from leobt.perception import DepthFrame, HybridModel, perceive


def test_split_and_shape_difference(packed_scene, box):
    leo, _, frame = packed_scene
    result = perceive(frame, box)
    template = spiral_template(box, leo)
    model = HybridModel.build(result, template)
    assert model.s == split_index(template.length_to_end, result.outside_length_m)
    assert 0 < model.s < template.count
    assert np.all(np.isnan(model.corresponding[: model.s])) and np.all(np.isfinite(model.corresponding[model.s :]))
    # p̂_M is the free end p^O_N.
    assert np.allclose(model.corresponding[-1], result.skeleton[-1])
    assert np.isfinite(model.difference.e) and model.difference.s == model.s
    assert not model.nothing_outside and model.outside_count == len(result.outside_points)


def test_occluded_packed_part_is_filled_from_the_template(packed_scene, box):
    leo, _, frame = packed_scene
    depth = frame.depth.copy()
    depth[:, : depth.shape[1] // 2] = 0.0  # the −x half of the view (the packed end) unseen
    result = perceive(DepthFrame(depth, frame.K, frame.T_box_camera), box)
    model = HybridModel.build(result, spiral_template(box, leo))
    packed = model.template.points[: model.s]
    assert model.occluded.any()
    assert np.all(packed[model.occluded, 0] < 0.02)  # the unseen template points are the −x ones
    assert len(model.completed_inside) == len(result.inside_points) + model.occluded.sum()


def test_cli_reads_a_written_frame(arc_scene, tmp_path, capsys):
    leo, _, frame = arc_scene
    frame.save_npz(tmp_path / "frame.npz")
    code = main(["perceive", str(tmp_path / "frame.npz"), "--box", "270x207x80", "--json", "--plot", str(tmp_path / "p.png")])
    report = json.loads(capsys.readouterr().out)
    assert code == 0 and report["ok"]
    assert abs(report["length_mm"] / (leo.length_m * 1e3) - 1) < 0.03
    assert len(report["skeleton_mm"]) == report["skeleton_points"] > 10
    assert (tmp_path / "p.png").stat().st_size > 1000


def test_cli_failure_exit_codes(arc_scene, tmp_path, capsys):
    _, _, frame = arc_scene
    DepthFrame(np.zeros(frame.shape), frame.K, frame.T_box_camera).save_npz(tmp_path / "empty.npz")
    assert main(["perceive", str(tmp_path / "empty.npz"), "--box", "270x207x80"]) == 1
    assert "no valid depth" in capsys.readouterr().out
    assert main(["perceive", str(tmp_path / "missing.npz"), "--box", "270x207x80"]) == 2
