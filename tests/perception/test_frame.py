"""DepthFrame: the npz format ``leobt perceive`` reads, and clear errors for what it is not."""

import numpy as np
import pytest

from leobt.perception.frame import DepthFrame, FrameError


def _frame() -> DepthFrame:
    K = np.array([[450.0, 0, 31.5], [0, 450.0, 23.5], [0, 0, 1]])
    return DepthFrame(np.full((48, 64), 1.1), K, np.eye(4), time_s=2.5)


def test_npz_round_trip(tmp_path):
    frame = _frame()
    frame.save_npz(tmp_path / "f.npz")
    back = DepthFrame.load_npz(tmp_path / "f.npz")
    assert np.array_equal(back.depth, frame.depth)
    assert np.array_equal(back.K, frame.K)
    assert back.time_s == 2.5 and back.rgb is None


def test_missing_key_is_named(tmp_path):
    np.savez(tmp_path / "f.npz", depth=np.ones((4, 4)), K=np.eye(3))
    with pytest.raises(FrameError, match="T_box_camera"):
        DepthFrame.load_npz(tmp_path / "f.npz")


def test_wrong_shapes_and_not_npz(tmp_path):
    np.savez(tmp_path / "f.npz", depth=np.ones(5), K=np.eye(3), T_box_camera=np.eye(4))
    with pytest.raises(FrameError, match="H x W"):
        DepthFrame.load_npz(tmp_path / "f.npz")
    (tmp_path / "text.npz").write_text("not a zip")
    with pytest.raises(FrameError, match="not a readable"):
        DepthFrame.load_npz(tmp_path / "text.npz")
    with pytest.raises(FrameError, match="rotation"):
        DepthFrame(np.ones((4, 4)), np.eye(3), np.diag([2.0, 1, 1, 1]))
