"""Camera frames show the rod where its segments are, at the scenario's intrinsics and pose."""

import numpy as np

from leobt.perception.frame import DepthFrame


def _project(frame: DepthFrame, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pixel (u, v) and camera depth of box-frame points, through T_box_camera and K."""
    camera = (np.linalg.inv(frame.T_box_camera) @ np.column_stack([points, np.ones(len(points))]).T).T[:, :3]
    pixels = (frame.K @ camera.T).T
    return pixels[:, :2] / pixels[:, 2:], camera[:, 2]


def test_the_rod_appears_on_top_of_its_centre_line(make_backend):
    backend = make_backend("PEF-360")
    spec = backend.scenario.camera
    frame = backend.capture()
    truth = backend.camera_truth()
    assert frame.depth.shape == (spec.height, spec.width) == truth.object_mask.shape
    radius = backend.scenario.leo.width_m / 2
    top = truth.centreline + [0.0, 0.0, radius]
    pixels, depth = _project(frame, top[1:-1])
    columns, rows = np.floor(pixels).astype(int).T
    # Every inner centre-line point is inside the object's mask, and the measured depth there
    # is the top of the rod (noise 1 mm at 1 m, growing with the range; dropout pixels read 0).
    assert truth.object_mask[rows, columns].all()
    measured = frame.depth[rows, columns]
    seen = measured > 0
    assert seen.sum() >= len(measured) - 2
    assert np.allclose(measured[seen], depth[seen], atol=4 * spec.noise_m * spec.position_m[2])


def test_the_table_and_the_dropout(make_backend):
    backend = make_backend("PEF-360")
    frame = backend.capture()
    truth = backend.camera_truth()
    # The camera looks straight down: the table top z = 0 is at the camera's height in depth z.
    height = backend.scenario.camera.position_m[2]
    pixel, _ = _project(frame, np.array([[-0.6, -0.4, 0.0]]))  # on the table, beside the rod
    u, v = np.floor(pixel[0]).astype(int)
    assert not truth.object_mask[v, u]
    assert abs(truth.depth_m[v, u] - height) < 1e-3
    # Where something is in view, the share of pixels without a return is the dropout.
    seen = truth.depth_m > 0
    share = np.mean(frame.depth[seen] == 0.0)
    assert abs(share - backend.scenario.camera.dropout) < 0.005
    noise = frame.depth[seen] - truth.depth_m[seen]
    returned = frame.depth[seen] > 0
    assert np.std(noise[returned]) < 2 * backend.scenario.camera.noise_m * height


def test_a_saved_frame_reads_back_for_perceive(make_backend, tmp_path):
    backend = make_backend("PEF-360")
    path = tmp_path / "frame.npz"
    saved = backend.save_frame(path)
    loaded = DepthFrame.load_npz(path)
    assert np.array_equal(loaded.depth, saved.depth)
    assert np.allclose(loaded.K, backend.scenario.camera.K)
    assert np.allclose(loaded.T_box_camera, backend.scenario.camera.T_box_camera)
    assert loaded.rgb.shape == (*saved.depth.shape, 3)
