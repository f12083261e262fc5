"""The template frames {F} and object frames {F_O}: z down, x along the tangent, right-handed."""

import numpy as np
import pytest

from leobt.catalog import parse_box, parse_object
from leobt.geometry.frames import frame_yaw, object_frames, template_frames
from leobt.geometry.template import spiral_template


def test_template_frames_are_right_handed_with_z_down_and_x_to_the_next_point():
    template = spiral_template(parse_box("270x207x80"), parse_object("PEF-972"))
    frames = template_frames(template.points)
    assert frames.shape == (template.count - 1, 3, 3)
    for i, frame in enumerate(frames):
        x, y, z = frame[:, 0], frame[:, 1], frame[:, 2]
        assert np.allclose(frame.T @ frame, np.eye(3))
        assert np.linalg.det(frame) == pytest.approx(1.0)
        assert np.allclose(z, [0, 0, -1])
        step = template.points[i + 1] - template.points[i]
        assert np.allclose(x, step / np.linalg.norm(step))


def test_object_frames_keep_k_vertical_when_the_tangent_rises():
    skeleton = np.array([[0.0, 0.0, 0.02], [0.1, 0.0, 0.07], [0.2, 0.1, 0.07]])
    frames = object_frames(skeleton)
    for frame in frames:
        assert np.allclose(frame[:, 2], [0, 0, -1])
        assert np.linalg.det(frame) == pytest.approx(1.0)
    # the first tangent rises: i is its horizontal projection, j is orthogonal to the k–î plane
    assert np.allclose(frames[0][:, 0], [1, 0, 0])
    tangent = skeleton[1] - skeleton[0]
    assert abs(frames[0][:, 1] @ tangent) < 1e-12
    assert frame_yaw(frames[1]) == pytest.approx(np.pi / 4)


def test_vertical_tangent_is_refused():
    with pytest.raises(ValueError):
        object_frames(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.1]]))
