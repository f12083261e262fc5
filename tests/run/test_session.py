"""A whole ``leobt run`` against the ScriptedBackend: report, plots, trace, replay, exit codes.

The real simulators are run end to end in tests/run/test_simulated_packing.py; here the
backend is scripted so the runner's own contract is checked exactly.
"""

import json
from pathlib import Path

import pytest
from scripted_backend import Outcome, ScriptedBackend
from test_behaviors import frames

from leobt.arms import Arm
from leobt.backends import registry
from leobt.backends.base import Capability, Fault
from leobt.catalog import parse_box, parse_object
from leobt.geometry.template import spiral_template
from leobt.perception.synthetic import Rod, render
from leobt.cli.main import main
from leobt.run.session import RunOptions, run_packing
from leobt.report.story import format_story, run_story
from leobt.run.trace import Trace, TraceEvent, read_trace
from leobt.tree import load_tree
from leobt.scenario import Scenario

TREES = Path(__file__).resolve().parents[2] / "trees"


NO_TRUTH = frozenset(Capability) - {Capability.GROUND_TRUTH}  # a scripted cell has no true centre line


def scripted(scenario, gui=False, frames=()):
    """The factory the registry calls, as for any backend."""
    return ScriptedBackend(scenario, frames=list(frames), capabilities=NO_TRUTH)


@pytest.fixture
def scenario():
    return Scenario(leo=parse_object("PEF-972"), box=parse_box("270x207x80"))


@pytest.fixture
def scripted_registered(monkeypatch):
    monkeypatch.setitem(registry.BUILTIN_BACKENDS, "scripted", f"{__name__}:scripted")
    monkeypatch.setitem(registry.BUILTIN_CAPABILITIES, "scripted", NO_TRUTH)


def test_a_run_writes_its_report_plots_and_trace(scenario, tmp_path, scripted_registered, capsys):
    result = run_packing(RunOptions(tree=TREES / "pack.yaml", scenario=scenario, backend="scripted", out_dir=tmp_path,
                                    backend_options={"frames": frames(scenario)}))
    assert result.success and result.exit_code == 0
    report = json.loads((tmp_path / "report.json").read_text())
    for key in ("success", "cycles", "e_star_mm", "e_final_mm", "history", "length_mm", "width_mm",
                "similarity_mean_mm", "similarity_var_mm2", "sim_time_s", "wall_time_s", "ticks", "seed", "versions"):
        assert key in report, key
    assert report["cycles"] == 2 and len(report["history"]) == 4  # before each cycle, after the last, with the view clear
    assert report["e_star_mm"] == pytest.approx(19.0)
    assert abs(report["e_final_mm"] - 19.0) <= 0.25 * 19.0
    assert report["history"][0]["e_in_mm"] == 0.0  # nothing packed at the start (the paper's figure)
    assert report["length_mm"] == pytest.approx(972, rel=0.02) and report["width_mm"] == pytest.approx(38, rel=0.1)
    assert report["similarity_mean_mm"] == pytest.approx(19.0, rel=0.15)  # the packed frame: P on the surface
    assert report["ticks"] > 0 and report["sim_time_s"] > 0
    # the carries turn the wrists, the empty moves and the Resets turn them back
    assert set(report["max_wrist_turn_deg"]) == {"left", "right"}
    assert 0 < max(report["max_wrist_turn_deg"].values()) <= 270
    for image in ("shape_difference.png", "final.png"):
        assert (tmp_path / image).read_bytes()[:4] == b"\x89PNG"
    trace = read_trace(tmp_path / "trace.jsonl")
    assert trace.header["object"] == "PEF-972-38"
    assert trace.events[-1].node == "pack" and trace.events[-1].status == "SUCCESS"
    ticks = [e.tick for e in trace.events]
    assert ticks == sorted(ticks) and ticks[-1] == report["ticks"]
    assert f"packed: PEF-972-38 in 270x207x80 on scripted after {report['cycles']} cycles" in capsys.readouterr().err


def test_replay_draws_the_tree_at_a_tick(scenario, tmp_path, scripted_registered, capsys):
    run_packing(RunOptions(tree=TREES / "pack.yaml", scenario=scenario, backend="scripted", out_dir=tmp_path,
                           progress=False, backend_options={"frames": frames(scenario)}))
    trace = read_trace(tmp_path / "trace.jsonl")
    assert main(["replay", str(tmp_path / "trace.jsonl"), "--tick", "3", "--ascii", "-o", str(tmp_path / "at3.svg")]) == 0
    out = capsys.readouterr().out
    assert "tick 3" in out and (tmp_path / "at3.svg").read_text().lstrip().startswith("<?xml")
    statuses = trace.statuses_at(3)
    running = [node for node, status in statuses.items() if status == "RUNNING"]
    assert "pack" in running and all(f"  {statuses[n]}" in out for n in ("pack",))
    assert main(["replay", str(tmp_path / "trace.jsonl"), "--tick", "999999", "--ascii"]) == 2


def test_replay_tells_the_runs_story_looks_plans_and_checks_not_the_motions(scenario, tmp_path, scripted_registered, capsys):
    run_packing(RunOptions(tree=TREES / "pack.yaml", scenario=scenario, backend="scripted", out_dir=tmp_path,
                           progress=False, backend_options={"frames": frames(scenario)}))
    assert main(["replay", str(tmp_path / "trace.jsonl"), "--story"]) == 0
    story = capsys.readouterr().out.splitlines()
    looks = [line for line in story if "/observe " in line]
    assert looks and "mm outside" in looks[0] and " SUCCESS " in looks[0]
    assert any("plan_references" in line and "p^L = p*_" in line for line in story)
    assert any("e_converged" in line and "SUCCESS" in line for line in story)
    assert not any(line.rstrip().endswith(": done") for line in story)  # the motions' "left: done" are left out
    ticks = [int(line.split()[0]) for line in story[1:] if line.split()[0].isdigit()]
    assert len(ticks) > 10 and ticks == sorted(ticks)


def test_a_trace_carries_its_tree_so_replay_works_after_the_tree_file_changed_or_went(scenario, tmp_path, scripted_registered,
                                                                                      capsys):
    trees = tmp_path / "trees"
    trees.mkdir()
    for source in TREES.glob("*.yaml"):
        (trees / source.name).write_text(source.read_text())
    out = tmp_path / "run"
    run_packing(RunOptions(tree=trees / "pack.yaml", scenario=scenario, backend="scripted", out_dir=out,
                           progress=False, backend_options={"frames": frames(scenario)}))
    (trees / "grasp.yaml").write_text("root: {success: {}}\n")  # a subtree edited since the run
    (trees / "pack.yaml").unlink()
    assert main(["replay", str(out / "trace.jsonl"), "--ascii"]) == 0
    assert "hover-grasp" in capsys.readouterr().out  # the grasp subtree as it was run


def test_a_story_tells_a_retried_node_once_with_its_count_and_a_failed_motion_with_its_reason():
    spec = load_tree(TREES / "pack.yaml")
    look = "pack/rounds/round/cycles/cycle/look/still-look/object_at_rest"
    hover = "pack/rounds/round/cycles/cycle/grasp-tries/plan-and-grasp/grasp/hover-grasp/hover"
    events = [TraceEvent(10 + k, 0.5 * k, look, "FAILURE", f"object moving: P^O moved {9 - k}.0 mm in 0.50 s") for k in range(4)]
    events += [TraceEvent(20, 5.0, hover, "SUCCESS", "left: done"), TraceEvent(30, 6.0, hover, "FAILURE", "left: protective stop")]
    lines = run_story(Trace({}, events), spec)
    assert [(line.node, line.status, line.repeats) for line in lines] == [(look, "FAILURE", 4), (hover, "FAILURE", 1)]
    assert lines[0].tick == 10 and lines[0].message.startswith("object moving: P^O moved 6.0 mm")  # the first tick, the last message
    assert "FAILURE×4" in format_story(lines)[1] and "protective stop" in format_story(lines)[2]


def test_replay_of_a_run_whose_e_did_not_converge_shows_that_not_a_loops_first_not_yet(scenario, tmp_path, capsys,
                                                                                        scripted_registered):
    """No action fails: the packed object is seen 25 mm above its layer all along, however often
    it is pressed, so e stays above tolerance. The replay shows the e_converged that ended the
    run (a loop's condition failing at tick 1, "972 mm still outside", is control flow)."""
    template = spiral_template(scenario.box, scenario.leo)
    raised = template.points.copy()
    raised[:, 2] += 0.025
    camera = scenario.camera
    views = frames(scenario)[:-3] + [render(camera.K, camera.T_box_camera, (camera.height, camera.width),
                                            [Rod(raised, scenario.leo.section)], box=scenario.box, seed=40)]
    result = run_packing(RunOptions(tree=TREES / "pack.yaml", scenario=scenario, backend="scripted", out_dir=tmp_path,
                                    progress=False, backend_options={"frames": views}))
    assert not result.success and "not converged" in result.report["reason"]
    assert main(["replay", str(tmp_path / "trace.jsonl"), "--ascii"]) == 0
    first = next(line for line in capsys.readouterr().out.splitlines() if line.startswith("first failure"))
    assert "pack/e_converged: not converged" in first


def failing(scenario, gui=False, frames=()):
    """A scripted cell whose Left arm stops in a protective stop at its first command and stays
    stopped (every later command fails too: a grasp tried again after a reset cannot move it)."""
    backend = ScriptedBackend(scenario, frames=list(frames), capabilities=NO_TRUTH)
    for _ in range(20):
        backend.then(Arm.LEFT, Outcome(steps=2, fail="protective stop"))
    return backend


class FaultsAfter(ScriptedBackend):
    """A scripted cell that faults (an object through a wall, say) 2 s into the run, while its
    commands go on as if nothing happened: the runner, not a node, notices it."""

    def fault(self) -> Fault | None:
        return Fault("the object went 30.0 mm into the box's +x wall", 2.0) if self.clock >= 2.0 else None


def faulting(scenario, gui=False, frames=()):
    return FaultsAfter(scenario, frames=list(frames), capabilities=NO_TRUTH)


def test_a_backend_fault_stops_the_run_naming_the_node_that_was_running(scenario, tmp_path, monkeypatch):
    monkeypatch.setitem(registry.BUILTIN_BACKENDS, "faulting", f"{__name__}:faulting")
    monkeypatch.setitem(registry.BUILTIN_CAPABILITIES, "faulting", NO_TRUTH)
    result = run_packing(RunOptions(tree=TREES / "pack.yaml", scenario=scenario, backend="faulting", out_dir=tmp_path,
                                    progress=False, backend_options={"frames": frames(scenario)}))
    assert not result.success and result.exit_code == 1
    # 2 s in, the first cycle's grasp is hovering over p^G
    assert result.report["reason"] == ("pack/rounds/round/cycles/cycle/grasp-tries/plan-and-grasp/grasp/hover-grasp/"
                                       "hover: backend fault: the object went 30.0 mm into the box's +x wall (at t = 2.000 s)")


def test_a_failed_action_fails_the_run_and_replay_shows_it(scenario, tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(registry.BUILTIN_BACKENDS, "failing", f"{__name__}:failing")
    monkeypatch.setitem(registry.BUILTIN_CAPABILITIES, "failing", NO_TRUTH)
    result = run_packing(RunOptions(tree=TREES / "pack.yaml", scenario=scenario, backend="failing", out_dir=tmp_path,
                                    progress=False, backend_options={"frames": frames(scenario)}))
    assert not result.success and result.exit_code == 1
    assert "protective stop" in result.report["reason"]
    assert main(["replay", str(tmp_path / "trace.jsonl"), "-o", str(tmp_path / "failure.png")]) == 0
    out = capsys.readouterr().out
    assert "first failure" in out and "protective stop" in out
    # the grasp's Hover failed first; its recovery's Reset, failing too, ended the run
    first = next(line for line in out.splitlines() if line.startswith("first failure"))
    ending = next(line for line in out.splitlines() if line.startswith("the run ended with"))
    assert "hover-grasp" in first and "grasp-tries/look-again/reset" in ending and "protective stop" in ending
    assert (tmp_path / "failure.png").read_bytes()[:4] == b"\x89PNG"


def failing_seen(scenario, gui=False):
    """The failing cell with the synthetic frames of a packing, for a run from the command line."""
    return failing(scenario, frames=frames(scenario))


def test_a_failed_run_says_how_to_see_why_and_that_command_works(tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(registry.BUILTIN_BACKENDS, "failing", f"{__name__}:failing_seen")
    monkeypatch.setitem(registry.BUILTIN_CAPABILITIES, "failing", NO_TRUTH)
    out = tmp_path / "run"
    argv = ["run", str(TREES / "pack.yaml"), "--object", "PEF-972", "--box", "270x207x80", "--backend", "failing",
            "--out", str(out), "--quiet"]
    assert main(argv) == 1
    hint = next(line for line in capsys.readouterr().out.splitlines() if line.startswith("why: leobt replay"))
    assert main(hint.split()[2:]) == 0
    told = capsys.readouterr().out
    assert "first failure" in told and (out / "why.svg").is_file()
    failed = [line for line in told.splitlines() if " FAILURE" in line and "nothing_outside_box" not in line]
    assert failed and all(line.rstrip().endswith("protective stop") for line in failed)  # once each, with the reason


@pytest.mark.parametrize(
    "argv, words",
    [
        (["run", "trees/pack.yaml", "--object", "NL-600", "--box", "270x207x80"], "holds at most 579 mm"),
        (["run", "trees/pack.yaml", "--object", "PEF-972"], "give --object and --box"),
        (["run", "trees/nope.yaml", "--object", "PEF-972", "--box", "270x207x80"], "no such tree file"),
        (["run", "trees/pack.yaml", "--object", "PEF-972", "--box", "270x207x80", "--backend", "pybulet"], "did you mean 'pybullet'"),
        (["run", "trees/pack.yaml", "--object", "PEF-972", "--box", "270x207x80", "--dry-run"], "only apply to --backend ur_rtde"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(argv, words, capsys, monkeypatch):
    monkeypatch.chdir(TREES.parent)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err
