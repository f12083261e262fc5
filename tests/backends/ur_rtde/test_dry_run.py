"""The dry run: no robot contacted, one printed line per command, the loop closed by frames or a twin."""

import io
import json
import re
from pathlib import Path

import numpy as np
import py_trees
import pytest

from leobt.arms import Arm
from leobt.backends.base import Capability, CommandState
from leobt.backends.registry import BackendError, backend_capabilities, create_backend
from leobt.backends.ur_rtde.poses import tcp_to_pose4
from leobt.behaviors.context import RunContext
from leobt.motion import point_to_point
from leobt.perception.synthetic import Rod, render
from leobt.tree.builder import build_tree
from leobt.tree.loader import load_tree

from ur_test_doubles import FakeCamera, run_until_done

TREES = Path(__file__).resolve().parents[3] / "trees"
LINE = re.compile(r"^t=(\d+\.\d{3}) (left|right) (servoL \[[-0-9. ]+\] .*|servoStop a=\S+|stopL a=\S+|moveL .*|robotiq SET [A-Z]{3} \d+|io .*|stopScript)$")


def no_robot(config, frequency_hz):
    raise AssertionError(f"a dry run connected to {config.host}")


@pytest.fixture
def frames(tmp_path, scenario):
    """One recorded frame of the scenario's start: the rod on the table beside the box."""
    camera = scenario.camera
    rod = Rod(scenario.start_centreline(200), scenario.leo.section)
    frame = render(camera.K, camera.T_box_camera, (camera.height, camera.width), [rod], box=scenario.box)
    frame.save_npz(tmp_path / "frame_0000.npz")
    return tmp_path


def test_the_registry_gives_a_dry_run_that_prints_one_line_per_command_and_contacts_no_robot(scenario, frames):
    out = io.StringIO()
    backend = create_backend("ur_rtde", scenario, dry_run=True, frames=frames, echo=out, connect=no_robot)
    start = backend.pose(Arm.RIGHT).as_array()
    trajectory = point_to_point(start, start + [-0.05, 0.0, -0.1, 0.2], backend.motion_limits)
    backend.start_motion(Arm.RIGHT, trajectory)
    backend.start_gripper(Arm.LEFT, True)
    while any(backend.command_status(arm).state is CommandState.RUNNING for arm in Arm):
        backend.step()
    backend.close()
    lines = out.getvalue().splitlines()
    assert all(LINE.match(line) for line in lines), [line for line in lines if not LINE.match(line)][:3]
    servo = [line for line in lines if " right servoL " in line]
    assert len(servo) == len(trajectory.sample_times(backend.cell.motion.frequency_hz))
    assert [line.split()[2:] for line in lines if " left " in line][:4] == [
        ["robotiq", "SET", "SPE", "255"], ["robotiq", "SET", "FOR", "50"], ["robotiq", "SET", "POS", "255"], ["robotiq", "SET", "GTO", "1"],
    ]
    times = [float(LINE.match(line).group(1)) for line in lines]
    assert times == sorted(times)
    # kinematic arms arrive where they were sent
    np.testing.assert_allclose(backend.pose(Arm.RIGHT).as_array(), trajectory.goal, atol=1e-6)
    assert backend.holding(Arm.LEFT)
    assert backend_capabilities("ur_rtde") == {Capability.MOTION, Capability.GRIPPER, Capability.CAMERA}


def test_frames_play_in_order_and_running_out_ends_the_run_with_a_fault(scenario, tmp_path):
    for k in range(2):
        frame = FakeCamera().capture()
        frame.time_s = float(k)
        frame.save_npz(tmp_path / f"frame_{k:04d}.npz")
    recorded = tmp_path / "recorded"
    backend = create_backend("ur_rtde", scenario, dry_run=True, frames=tmp_path, echo=io.StringIO(), record_frames=recorded)
    assert [backend.capture().time_s for _ in range(2)] == [0.0, 1.0]
    assert backend.fault() is None
    backend.capture()
    assert "the recorded frames are exhausted: all 2" in backend.fault().message
    assert "exhausted" in backend.command_status(Arm.LEFT).reason
    backend.close()
    assert sorted(p.name for p in recorded.glob("*.npz")) == ["frame_0000.npz", "frame_0001.npz", "frame_0002.npz"]


def test_a_real_run_needs_a_calibration_and_frames_need_a_dry_run(scenario, tmp_path):
    with pytest.raises(BackendError, match="needs the cell's calibration"):
        create_backend("ur_rtde", scenario)
    with pytest.raises(BackendError, match="drive a dry run only: add --dry-run"):
        create_backend("ur_rtde", scenario, calibration="cell.yaml", frames=tmp_path)


def test_pack_tree_dry_run_on_recorded_frames_streams_a_plausible_cycle(scenario, frames):
    out = io.StringIO()
    backend = create_backend("ur_rtde", scenario, dry_run=True, frames=frames, echo=out)
    tree = build_tree(load_tree(TREES / "pack.yaml"))
    tree.setup(context=RunContext(backend=backend, scenario=scenario))
    for _ in range(20000):
        tree.tick()
        if tree.root.status is not py_trees.common.Status.RUNNING:
            break
        backend.step()
    backend.close()
    # one frame: the first look, then the next observation finds the recording over
    assert tree.root.status is py_trees.common.Status.FAILURE
    assert "recorded frames are exhausted" in backend.fault().message
    lines = out.getvalue().splitlines()
    assert all(LINE.match(line) for line in lines)
    servo = [line for line in lines if " servoL " in line]
    assert len(servo) > 100
    safety = backend.cell.safety
    for arm in Arm:
        config = backend.cell.arms[arm]
        poses = np.array([
            tcp_to_pose4(np.array(line.split("[")[1].split("]")[0].split(), dtype=float), config.T_box_base).as_array()
            for line in servo if f" {arm.value} servoL " in line
        ])
        if len(poses):
            safety.workspace.check(poses)
            steps = np.linalg.norm(np.diff(poses[:, :3], axis=0), axis=1)
            # each motion starts where the last ended, so no step exceeds the speed cap times the
            # period (beyond the printed 0.1 mm rounding)
            assert steps.max() <= safety.max_speed_m_s * backend.control_period_s + 2e-4
    closes = [line for line in lines if "robotiq SET POS 255" in line]
    assert closes, "a packing cycle grasps the rod"


@pytest.mark.parametrize("twin", [None, "pybullet"])
def test_dry_run_on_a_simulated_twin_closes_the_loop_through_its_arms(scenario, twin):
    engine = twin or "mujoco"  # without --twin, the simulator a run takes (registry.DEFAULT_SIMULATOR)
    pytest.importorskip(f"leobt.backends.{engine}.backend")
    out = io.StringIO()
    options = {} if twin is None else {"twin": twin}
    backend = create_backend("ur_rtde", scenario, dry_run=True, echo=out, connect=no_robot, **options)
    try:
        assert type(backend._twin).__module__ == f"leobt.backends.{engine}.backend"
        start = backend.pose(Arm.LEFT).as_array()
        trajectory = point_to_point(start, start + [0.03, 0.0, -0.05, 0.0], backend.motion_limits)
        backend.start_motion(Arm.LEFT, trajectory)
        run_until_done(backend)
        assert backend.command_status(Arm.LEFT).state is CommandState.SUCCEEDED, backend.command_status(Arm.LEFT)
        assert backend.pose(Arm.LEFT).z == pytest.approx(start[2] - 0.05, abs=0.002)
        assert backend.capture().depth.shape == (scenario.camera.height, scenario.camera.width)
    finally:
        backend.close()


def test_a_press_the_twin_stops_on_the_object_is_done_where_it_stopped(scenario):
    # the twin's drive gives way on the rod it presses, where a real UR would press on: the
    # twin's end of the motion ends it (it failed the 2 mm arrival check, after 2 s, before)
    pytest.importorskip("leobt.backends.pybullet.backend")
    backend = create_backend("ur_rtde", scenario, dry_run=True, twin="pybullet", echo=io.StringIO(), connect=no_robot)
    try:
        line = backend._twin.true_centreline()
        middle, radius = line[len(line) // 2], scenario.leo.width_m / 2
        backend.start_gripper(Arm.LEFT, close=True)
        run_until_done(backend)
        for z in (middle[2] + 0.1, radius):  # over the rod, then closed jaws down to its centre line
            start = backend.pose(Arm.LEFT).as_array()
            backend.start_motion(Arm.LEFT, point_to_point(start, [middle[0], middle[1], z, 0.0], backend.motion_limits))
            run_until_done(backend)
            assert backend.command_status(Arm.LEFT).state is CommandState.SUCCEEDED, backend.command_status(Arm.LEFT)
        assert backend.pose(Arm.LEFT).z > radius + 0.01  # it stopped on the rod
    finally:
        backend.close()


def test_leobt_run_dry_run_on_recorded_frames_from_the_command_line(frames, tmp_path, capsys):
    from leobt.cli.main import main

    out = tmp_path / "run"
    argv = ["run", str(TREES / "pack.yaml"), "--backend", "ur_rtde", "--dry-run", "--frames", str(frames),
            "--object", "PEF-972", "--box", "270x207x80", "--out", str(out), "--quiet"]
    assert main(argv) == 1  # the task cannot finish on one recorded frame
    printed = capsys.readouterr().out.splitlines()
    stream = [line for line in printed if line.startswith("t=")]
    assert len(stream) > 100 and all(LINE.match(line) for line in stream)
    report = json.loads((out / "report.json").read_text())
    assert "recorded frames are exhausted" in report["reason"]
    assert report["backend"] == "ur_rtde" and "ground_truth" not in report  # a real cell has no ground truth
