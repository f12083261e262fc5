"""A whole packing run on each simulator, with the same tree file: trees/pack.yaml.

A short rod (SCF-250, the silicone foam tube, d_O = 34 mm) in the larger box of the paper
(314x232x80): the
template needs one cycle for it, perhaps two (the first cycle always drags the first end in
at the first crossing; a tail short enough falls in with it). The run must really pack: the
report's success, at most the planned cycles, e within the tree's tolerance of e* = d_O/2,
and the engine's true centre line inside the box (the report's ground truth).
"""

import json
from pathlib import Path

import pytest

from leobt.catalog import parse_box, parse_object
from leobt.cli.main import main
from leobt.cli.template import planned_placements
from leobt.geometry.reference_points import ReferenceParameters
from leobt.geometry.template import spiral_template
from leobt.run.session import RunOptions, run_packing
from leobt.scenario import Scenario

TREE = Path(__file__).resolve().parents[2] / "trees" / "pack.yaml"
OBJECT, BOX = "SCF-250", "314x232x80"
# A round section, so e* is the paper's d_O/2 (checked below as such); PUF-250, square, ends
# 20 mm off the template at its end (p^L's inset for the fingers) and reads e 18.4-19.7 mm
# against its e* of 17.2 mm, SCF-250 within 6 % of its e*.
E_TOLERANCE = 0.25  # pack.yaml's e_converged tolerance: |e − e*| ≤ 25 % of e*
MAX_SIM_TIME_S = 60.0  # the run needs ~30 s of simulated time; a stuck run ends here

ENGINES = ["mujoco", "pybullet"]


@pytest.mark.parametrize("engine", ENGINES)
def test_a_short_rod_is_packed_into_the_box(engine, tmp_path):
    pytest.importorskip(f"leobt.backends.{engine}")  # the engine, set up by leobt (MuJoCo reads MUJOCO_GL on import)
    leo, box = parse_object(OBJECT), parse_box(BOX)
    result = run_packing(RunOptions(tree=TREE, scenario=Scenario(leo=leo, box=box), backend=engine, out_dir=tmp_path,
                                    max_sim_time_s=MAX_SIM_TIME_S, progress=False))
    report = json.loads((tmp_path / "report.json").read_text())
    assert result.success and report["success"], report["reason"]
    planned = planned_placements(spiral_template(box, leo), ReferenceParameters())
    assert 1 <= report["cycles"] <= len(planned)
    e_star_mm = leo.width_m / 2 * 1e3
    assert report["e_star_mm"] == pytest.approx(e_star_mm)
    assert abs(report["e_final_mm"] - e_star_mm) <= E_TOLERANCE * e_star_mm
    assert report["ground_truth"]["max_outside_box_mm"] == pytest.approx(0.0, abs=1.0)


def test_a_run_without_backend_takes_mujoco(tmp_path, capsys):
    # the engine the paper's experiment packs on is the default (registry.DEFAULT_SIMULATOR);
    # two simulated seconds are enough to see which engine ran: the run stops at its budget
    argv = ["run", str(TREE), "--object", OBJECT, "--box", BOX, "--out", str(tmp_path), "--quiet", "--max-sim-time", "2"]
    assert main(argv) == 1
    report = json.loads((tmp_path / "report.json").read_text())
    assert report["backend"] == "mujoco" and "budget" in report["reason"]
    assert report["versions"]["mujoco"]
