"""``leobt bench``'s matrix on the scripted cell: worker processes, refusals, tables beside the paper's."""

import json
from pathlib import Path

import numpy as np
import pytest

from scripted_backend import ScriptedBackend
from test_behaviors import frames
from test_session import NO_TRUTH

from leobt.backends import registry
from leobt.bench.matrix import failures_by_ending, markdown, run_matrix, write_results
from leobt.bench.plot import plot_success, success_grid
from leobt.cli.main import main


def scripted_cell(scenario, gui=False):
    """A scripted cell that shows the three synthetic frames of a packing in turn."""
    return ScriptedBackend(scenario, frames=frames(scenario), capabilities=NO_TRUTH)


def test_matrix_runs_seeds_in_workers_refuses_over_capacity_and_writes_tables(tmp_path, monkeypatch):
    monkeypatch.setitem(registry.BUILTIN_BACKENDS, "scripted", f"{__name__}:scripted_cell")
    monkeypatch.setitem(registry.BUILTIN_CAPABILITIES, "scripted", NO_TRUTH)
    trees = Path(__file__).resolve().parents[2] / "trees"
    result = run_matrix(["PEF-972", "NL-600"], ["270x207x80"], seeds=2, workers=2, out_dir=tmp_path,
                        tree=trees / "pack.yaml", backend="scripted", max_sim_time_s=300)
    assert result["refused"] == [{"object": "NL-600", "box": "270x207x80"}]  # 600 mm > 579 mm capacity
    (row,) = result["rows"]
    assert (row["object"], row["runs"], row["successes"]) == ("PEF-972", 2, 2)
    assert sorted(r["seed"] for r in result["runs"]) == [0, 1]
    assert row["length_pct"][0] == pytest.approx(100, abs=2)
    write_results(result, tmp_path, "leobt bench --objects PEF-972 NL-600")
    table = (tmp_path / "bench.md").read_text()
    assert "| PEF-972 | 270x207x80 | 2/2 |" in table and "98.80 ± 0.81" in table  # the paper's length figure beside ours
    wrist = max(max(r["max_wrist_turn_deg"].values()) for r in result["runs"])
    assert row["max_wrist_turn_deg"] == wrist and table.split("| PEF-972 | 270x207x80 |")[2].rstrip().split("\n")[0].endswith(f"| {wrist:.0f} |")
    assert "NL-600 in 270x207x80" in table
    assert f"numpy {np.__version__}" in table  # the versions the figures were made with
    assert json.loads((tmp_path / "bench.json").read_text())["rows"][0]["successes"] == 2
    assert all((tmp_path / "runs" / f"PEF-972_270x207x80_seed{seed}" / "report.json").is_file() for seed in (0, 1))
    assert (tmp_path / "bench.png").read_bytes()[:4] == b"\x89PNG"
    objects, boxes, packed, runs = success_grid(result)
    assert (objects, boxes) == (["PEF-972", "NL-600"], ["270x207x80"])
    assert packed.tolist() == [[2], [0]] and runs.tolist() == [[2], [0]]  # NL-600 refused: not run


def test_matrix_runs_the_seeds_from_the_first_one_asked_and_says_so(tmp_path, monkeypatch):
    monkeypatch.setitem(registry.BUILTIN_BACKENDS, "scripted", f"{__name__}:scripted_cell")
    monkeypatch.setitem(registry.BUILTIN_CAPABILITIES, "scripted", NO_TRUTH)
    trees = Path(__file__).resolve().parents[2] / "trees"
    result = run_matrix(["PEF-972"], ["270x207x80"], seeds=2, workers=1, out_dir=tmp_path,
                        tree=trees / "pack.yaml", backend="scripted", max_sim_time_s=300, first_seed=10)
    assert sorted(r["seed"] for r in result["runs"]) == [10, 11]
    assert result["first_seed"] == 10
    write_results(result, tmp_path, "leobt bench --objects PEF-972 --seeds 2 --first-seed 10")
    assert "2 seeds per combination, 10-11" in (tmp_path / "bench.md").read_text()
    assert (tmp_path / "runs" / "PEF-972_270x207x80_seed11" / "report.json").is_file()


def test_the_success_grid_keeps_the_benchs_order_and_counts_each_combination(tmp_path):
    result = {"rows": [{"object": "PUF-600", "box": "270x207x80", "runs": 3, "successes": 1},
                       {"object": "PUF-600", "box": "314x232x80", "runs": 3, "successes": 3}],
              "refused": [{"object": "NL-600", "box": "270x207x80"}], "backend": "mujoco", "seeds": 3}
    objects, boxes, packed, runs = success_grid(result)
    assert objects == ["PUF-600", "NL-600"] and boxes == ["270x207x80", "314x232x80"]
    assert packed.tolist() == [[1, 3], [0, 0]] and runs.tolist() == [[3, 3], [0, 0]]
    plot_success(result, tmp_path / "bench.png", "packed runs")  # one cell refused, one not run at all
    assert (tmp_path / "bench.png").read_bytes()[:4] == b"\x89PNG"


def test_a_negative_first_seed_is_refused_with_exit_2_before_anything_runs(tmp_path, capsys):
    assert main(["bench", "--objects", "PUF-250", "--first-seed", "-1", "--out", str(tmp_path / "b")]) == 2
    assert "--first-seed must be 0 or more, got -1" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()


def test_a_scenario_file_gives_every_run_its_cell_and_engine_options(tmp_path):
    """Each run takes the file's engine options with its own object, box and seed: a bad MuJoCo
    option in the file fails every run with its reason (and the bench still writes its tables)."""
    cell = tmp_path / "cell.yaml"
    cell.write_text("object: PEF-972\nbox: 270x207x80\nmujoco: {finger_contact: soft}\n")
    out = tmp_path / "b"
    assert main(["bench", "--objects", "PUF-250", "--boxes", "314x232x80", "--seeds", "1", "--workers", "1",
                 "--backend", "mujoco", "--scenario", str(cell), "--max-sim-time", "30", "--out", str(out)]) == 0
    (run,) = json.loads((out / "bench.json").read_text())["runs"]
    assert (run["object"], run["box"], run["success"]) == ("PUF-250-30", "314x232x80", False)
    assert "'finger_contact' is 'soft'; accepted: box, round" in run["reason"]
    assert f"--scenario {cell} --max-sim-time 30 --out" in (out / "bench.md").read_text()  # the command that made it


def test_a_missing_scenario_file_is_refused_with_exit_2_before_anything_runs(tmp_path, capsys):
    assert main(["bench", "--objects", "PUF-250", "--scenario", str(tmp_path / "none.yaml"), "--out", str(tmp_path / "b")]) == 2
    assert "no such scenario file" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()


def test_the_objects_may_use_the_scenario_files_materials(tmp_path, capsys):
    """A material the file defines is an object the bench can run, and its width decides what
    fits: EVA-250 runs (and fails on the file's bad option), a 210 mm wide WIDE-300 is refused
    by 270x207x80."""
    cell = tmp_path / "cell.yaml"
    cell.write_text("object: EVA-250\nbox: 270x207x80\nmujoco: {finger_contact: soft}\nmaterials:\n"
                    "  EVA: {density_kg_m3: 30, youngs_modulus_mpa: 0.5, section: circle, width_mm: 40}\n"
                    "  WIDE: {density_kg_m3: 30, youngs_modulus_mpa: 0.5, section: square, width_mm: 210}\n")
    out = tmp_path / "b"
    assert main(["bench", "--objects", "EVA-250", "WIDE-300", "--boxes", "270x207x80", "--seeds", "1", "--workers", "1",
                 "--backend", "mujoco", "--scenario", str(cell), "--out", str(out)]) == 0
    result = json.loads((out / "bench.json").read_text())
    (run,) = result["runs"]
    assert (run["object"], run["success"]) == ("EVA-250-40", False)
    assert "'finger_contact' is 'soft'" in run["reason"]
    assert result["refused"] == [{"object": "WIDE-300", "box": "270x207x80"}]


def test_an_object_of_a_material_nobody_defined_is_refused_with_exit_2(tmp_path, capsys):
    assert main(["bench", "--objects", "EVA-250", "--out", str(tmp_path / "b")]) == 2
    assert "unknown material 'EVA'" in capsys.readouterr().err
    assert not (tmp_path / "b").exists()


def test_the_failed_runs_are_grouped_by_what_ended_them():
    runs = [
        {"success": True, "object": "PEF-972-38", "box": "270x207x80"},
        {"success": False, "object": "SCF-972-34", "box": "270x207x80",
         "reason": "pack/rounds/round/cycles/cycle/next_cycle: cycle 7 would exceed max_cycles = 6: the object is still not packed"},
        {"success": False, "object": "SCF-972-34", "box": "270x207x80",
         "reason": "pack/rounds/round/cycles/cycle/next_cycle: cycle 7 would exceed max_cycles = 6: the object is still not packed"},
        {"success": False, "object": "NL-600-98", "box": "314x232x80",
         "reason": "pack/rounds/round/cycles/cycle/next_cycle: cycle 7 would exceed max_cycles = 6: the object is still not packed"},
        {"success": False, "object": "NL-600-98", "box": "314x232x80",
         "reason": "pack/.../release/leave/leave: right: backend fault: the left gripper's palm went 7.9 mm into the right gripper"},
    ]
    endings = failures_by_ending(runs)
    assert [(e["node"], e["runs"]) for e in endings] == [("next_cycle", 3), ("backend fault", 1)]
    assert endings[0]["pairs"] == {"SCF-972-34 in 270x207x80": 2, "NL-600-98 in 314x232x80": 1}
    table = markdown({"backend": "scripted", "seeds": 2, "wall_time_s": 1.0, "rows": [], "refused": [], "runs": runs}, "leobt bench")
    assert "| next_cycle | 3 | SCF-972-34 in 270x207x80 (2), NL-600-98 in 314x232x80 (1) | cycle 7 would exceed" in table
