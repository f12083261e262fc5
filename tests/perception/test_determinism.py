"""perceive is a function of its frame: the same frame gives bit-identical results on every
call, in every process and with any thread count, so that runs sharing a seed do not diverge.

The table-plane RANSAC was open3d's, whose TBB workers raced for one random generator: on 2
cores about one call in five found another plane on the seed-5 frame below (the race needs more
than one core to show).
"""

import os
import subprocess
import sys

import numpy as np

from leobt.catalog import parse_object
from leobt.perception import perceive
from leobt.perception.cloud import fit_table_plane
from leobt.perception.config import PerceptionConfig
from leobt.perception.synthetic import arc_centreline

from .conftest import frame_of

# Child process: perceive the frame saved at argv[1], save what it found to argv[2].
_CHILD = """
import sys
import numpy as np
from leobt.catalog import parse_box
from leobt.perception import DepthFrame, perceive
result = perceive(DepthFrame.load_npz(sys.argv[1]), parse_box("270x207x80"))
np.savez(sys.argv[2], skeleton=result.skeleton, length_m=result.length_m, width_m=result.width_m, table_plane=result.table_plane)
"""


def _arc_frame(seed: int):
    """PEF-972 in an arc about the box, rendered with L515-like noise from ``seed``."""
    leo = parse_object("PEF-972")
    radius = 0.25 + leo.width_m / 2
    line = arc_centreline(leo.length_m, radius, -np.pi / 2 - leo.length_m / radius / 2, leo.width_m / 2)
    return frame_of(line, "PEF-972", seed=seed)


def test_the_table_plane_is_the_same_on_every_call(box):
    for seed in (1, 5, 6):
        frame = _arc_frame(seed)
        valid = np.isfinite(frame.depth) & (frame.depth > 0)
        planes = np.array([fit_table_plane(frame, valid, box, PerceptionConfig()) for _ in range(25)])
        assert np.all(planes == planes[0]), f"seed {seed}"
        # The rendered table is z = 0 of the box frame: normal along z, through the origin.
        assert np.degrees(np.arccos(planes[0][2])) < 0.2 and abs(planes[0][3]) < 0.001


def test_repeated_calls_give_identical_results(box):
    frame = _arc_frame(5)
    first, *others = [perceive(frame, box) for _ in range(12)]
    assert first.ok, first.reason
    for other in others:
        assert np.array_equal(other.skeleton, first.skeleton)
        assert other.length_m == first.length_m and other.width_m == first.width_m
        assert np.array_equal(other.table_plane, first.table_plane)


def test_fresh_processes_with_default_or_one_thread_agree(box, tmp_path):
    frame = _arc_frame(5)
    frame.save_npz(tmp_path / "frame.npz")
    here = perceive(frame, box)
    inherited = {key: value for key, value in os.environ.items() if key != "OMP_NUM_THREADS"}
    for name, env in (("default threads", inherited), ("OMP_NUM_THREADS=1", {**inherited, "OMP_NUM_THREADS": "1"})):
        out = tmp_path / "child.npz"
        subprocess.run([sys.executable, "-c", _CHILD, str(tmp_path / "frame.npz"), str(out)], check=True, env=env)
        child = np.load(out)
        assert np.array_equal(child["skeleton"], here.skeleton), name
        assert float(child["length_m"]) == here.length_m and float(child["width_m"]) == here.width_m, name
        assert np.array_equal(child["table_plane"], here.table_plane), name
