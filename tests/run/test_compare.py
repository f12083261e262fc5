"""``leobt compare``: two benches paired run by run, gains and losses named, bad input refused."""

import json

import pytest

from leobt.bench.compare import compare, load_bench, markdown
from leobt.cli.main import main
from leobt.errors import LeobtError


def run(obj, seed, success, e, cycles=3, ticks=3000, reason=""):
    """One run's report as bench.json holds it (the fields compare reads)."""
    return {"object": obj, "box": "270x207x80", "seed": seed, "success": success, "e_final_mm": e,
            "e_star_mm": 19.0, "cycles": cycles, "ticks": ticks, "reason": reason}


FAILED_E = "pack/e_converged: not converged: e = 31.6 mm, e* = 19.0 mm (tolerance 25%)"
FAILED_GRASP = "pack/rounds/round/cycles/cycle/grasp-tries/plan-and-grasp/grasp/leave/close: right: gripper closed on nothing"


def bench(runs, wall=100.0):
    return {"backend": "mujoco", "tree": "trees/pack.yaml", "seeds": 2, "first_seed": 0, "wall_time_s": wall,
            "versions": {"mujoco": "4.2.0"}, "rows": [], "refused": [], "runs": runs}


BEFORE = bench([
    run("PEF-600-38", 0, True, 20.0),                      # packed in both, same path
    run("PEF-600-38", 1, True, 20.5),                      # packed in both, another path
    run("PEF-900-38", 0, False, 31.6, reason=FAILED_E),    # gained
    run("PEF-900-38", 1, True, 19.9),                      # lost
    run("SCF-972-34", 0, False, 60.0, reason=FAILED_E),    # failed in both
    run("SCF-972-34", 1, True, 18.0),                      # only before
])
AFTER = bench([
    run("PEF-600-38", 0, True, 20.0),
    run("PEF-600-38", 1, True, 19.7, ticks=3100),
    run("PEF-900-38", 0, True, 20.4, cycles=4),
    run("PEF-900-38", 1, False, 300.0, reason=FAILED_GRASP),
    run("SCF-972-34", 0, False, 55.0, reason=FAILED_E),
    run("NL-600-98", 0, False, 390.0, reason=FAILED_GRASP),  # only after
], wall=130.0)


def test_runs_are_paired_by_object_box_and_seed_and_classified():
    comparison = compare(BEFORE, AFTER)
    outcome = {(p.object, p.seed): p.outcome for p in comparison.pairs}
    assert outcome == {
        ("PEF-600-38", 0): "packed in both", ("PEF-600-38", 1): "packed in both", ("PEF-900-38", 0): "gained",
        ("PEF-900-38", 1): "lost", ("SCF-972-34", 0): "failed in both", ("SCF-972-34", 1): "only before",
        ("NL-600-98", 0): "only after",
    }
    same = {(p.object, p.seed): p.same_path for p in comparison.common}
    assert same[("PEF-600-38", 0)] and not same[("PEF-600-38", 1)] and not same[("SCF-972-34", 0)]
    assert [round(p.e_change_mm, 3) for p in comparison.of("packed in both")] == [0.0, -0.8]


def test_the_markdown_counts_the_common_runs_and_names_each_gain_and_loss():
    text = markdown(compare(BEFORE, AFTER), "old", "new")
    assert "**3 → 3 of the 5 runs both ran pack**: 1 gained, 1 lost, 3 ending as before (2 of them on another path" in text
    assert "median -0.40 mm, largest change 0.80 mm" in text
    assert "Run by one bench only: 1 before, 1 after" in text
    assert "| PEF-900-38 in 270x207x80, seed 0 | e_converged: not converged: e = 31.6 mm" in text
    assert "| packed, 4 cycles, e 20.4 mm |" in text
    assert "| PEF-900-38 in 270x207x80, seed 1 | packed, 3 cycles, e 19.9 mm | close: right: gripper closed on nothing |" in text
    assert "before's)" not in text  # the two benches ran different runs: no time ratio
    assert "130 s (1.30× before's)" in markdown(compare(BEFORE, {**BEFORE, "wall_time_s": 130.0}), "old", "again")
    assert "| PEF-900-38 | 270x207x80 | 1/2 | 1/2 |" not in text  # one gained, one lost: the count did not move


def test_the_command_reads_bench_folders_and_writes_the_table_and_the_plot(tmp_path, capsys):
    for name, result in (("old", BEFORE), ("new", AFTER)):
        (tmp_path / name).mkdir()
        (tmp_path / name / "bench.json").write_text(json.dumps(result))
    out, plot = tmp_path / "diff.md", tmp_path / "diff.png"
    assert main(["compare", str(tmp_path / "old"), str(tmp_path / "new" / "bench.json"), "-o", str(out), "--plot", str(plot)]) == 0
    assert "1 gained, 1 lost" in out.read_text() and plot.read_bytes()[:4] == b"\x89PNG"
    assert main(["compare", str(tmp_path / "old"), str(tmp_path / "new")]) == 0
    assert "## Lost" in capsys.readouterr().out


@pytest.mark.parametrize("content, words", [(None, "no bench.json there"), ("{", "not a bench.json"), ('{"rows": []}', "no list of runs")])
def test_what_is_not_a_bench_is_refused_in_one_line(tmp_path, capsys, content, words):
    path = tmp_path / "bench.json"
    if content is not None:
        path.write_text(content)
    with pytest.raises(LeobtError, match=words):
        load_bench(path)
    assert main(["compare", str(path), str(path)]) == 2
    assert words in capsys.readouterr().err


def test_benches_with_no_run_in_common_are_refused():
    other = bench([run("PUF-558-30", 5, True, 17.0)])
    with pytest.raises(LeobtError, match="no run in common"):
        compare(BEFORE, other)
