"""``leobt template`` as a user runs it: text, JSON, plot and one-line errors with exit code 2."""

import json
import subprocess
import sys

import numpy as np
import pytest

from leobt.catalog import parse_box
from leobt.cli.main import main
from leobt.geometry.template import capacity_m


def test_json_output(capsys):
    assert main(["template", "--box", "270x207x80", "--object", "PEF-972", "--points", "120", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["capacity_mm"] == round(capacity_m(parse_box("270x207x80"), 0.038) * 1e3, 2)
    assert data["semicircles"] == 3
    points = np.array(data["points_mm"])
    assert points.shape == (120, 3)
    assert np.linalg.norm(np.diff(points, axis=0), axis=1).sum() == pytest.approx(972.0, rel=0.005)
    assert data["cycles"] == len(data["placements"]) >= data["semicircles"]


def test_plot_is_written(tmp_path, capsys):
    path = tmp_path / "template.png"
    assert main(["template", "--box", "314x232x80", "--object", "SCF-830", "--plot", str(path)]) == 0
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "cycles" in capsys.readouterr().out


def test_too_long_object_is_refused_with_both_lengths_and_exit_2():
    result = subprocess.run(
        [sys.executable, "-m", "leobt", "template", "--box", "270x207x80", "--object", "NL-600"],
        capture_output=True, text=True,
    )
    assert result.returncode == 2
    assert "600 mm" in result.stderr and "579 mm" in result.stderr
    assert "Traceback" not in result.stderr and len(result.stderr.strip().splitlines()) == 1
