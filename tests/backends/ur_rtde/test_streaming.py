"""The command stream the backend sends to test doubles of the RTDE interfaces."""

import math

import numpy as np
import pytest
import yaml
from ur_test_doubles import EXAMPLE, run_until_done

from leobt.arms import Arm
from leobt.backends.base import CommandState
from leobt.backends.ur_rtde.poses import tcp_to_pose4
from leobt.motion import MotionLimits, point_to_point, through_waypoints

RUNNING = CommandState.RUNNING


def move(backend, arm, offset, limits=None):
    start = backend.pose(arm).as_array()
    trajectory = point_to_point(start, start + np.asarray(offset), limits or backend.motion_limits)
    backend.start_motion(arm, trajectory)
    return trajectory


@pytest.mark.parametrize(("controller", "rate_hz"), [("cb3", 125.0), ("e-series", 500.0)])
def test_servo_stream_is_the_trajectory_sampled_at_the_controller_rate_within_the_caps(real_backend, controller, rate_hz):
    backend, fakes = real_backend({"controller": controller})
    assert fakes.frequencies == [rate_hz, rate_hz]
    trajectory = move(backend, Arm.LEFT, [0.06, -0.04, -0.12, 0.6])
    run_until_done(backend)
    assert backend.command_status(Arm.LEFT).state is CommandState.SUCCEEDED
    control = fakes.arms[Arm.LEFT].control
    servo = control.args("servoL")
    assert len(servo) == len(trajectory.sample_times(rate_hz))
    config, safety = backend.cell.arms[Arm.LEFT], backend.cell.safety
    poses = np.array([tcp_to_pose4(args[0], config.T_box_base).as_array() for args in servo])
    np.testing.assert_allclose(poses[0], trajectory.start, atol=1e-9)
    np.testing.assert_allclose(poses[-1], trajectory.goal, atol=1e-9)
    for _, _, _, dt, lookahead, gain in servo:
        assert dt == pytest.approx(1.0 / rate_hz) and 0.03 <= lookahead <= 0.2 and 100 <= gain <= 2000
    step_lengths = np.linalg.norm(np.diff(poses[:, :3], axis=0), axis=1)
    assert step_lengths.max() <= safety.max_speed_m_s / rate_hz * (1 + 1e-6)
    safety.workspace.check(poses)
    assert control.names()[-1] == "servoStop"  # servo mode ends once the arm arrived
    assert "servoL" not in fakes.arms[Arm.RIGHT].control.names()


def test_a_trajectory_faster_than_the_caps_is_refused_before_anything_is_sent(real_backend):
    backend, fakes = real_backend()
    move(backend, Arm.LEFT, [0.1, 0.1, -0.1, 0.0], limits=MotionLimits())  # 0.25 m/s per axis: 0.43 m/s diagonally
    status = backend.command_status(Arm.LEFT)
    assert status.state is CommandState.FAILED
    assert "refused before sending" in status.reason and "tool speed" in status.reason and "250.0 mm/s" in status.reason
    backend.step()
    assert fakes.arms[Arm.LEFT].control.args("servoL") == []


def test_a_target_outside_the_workspace_is_refused_before_anything_is_sent(real_backend):
    backend, fakes = real_backend()
    move(backend, Arm.LEFT, [0.0, 0.0, -0.29, 0.0])  # home z 280 mm: 10 mm below the table
    status = backend.command_status(Arm.LEFT)
    assert status.state is CommandState.FAILED
    assert "outside the workspace: axis z" in status.reason and "below the bound 0.0 mm" in status.reason
    for _ in range(3):
        backend.step()
    assert fakes.arms[Arm.LEFT].control.args("servoL") == []


def test_the_wrist_is_tracked_as_wound_and_a_turn_past_its_range_is_refused(real_backend):
    backend, fakes = real_backend()
    home = backend.home_pose(Arm.LEFT)
    for _ in range(2):  # a move turns the short way: two of 100°
        move(backend, Arm.LEFT, [0.0, 0.0, 0.0, math.radians(-100.0)])
        run_until_done(backend)
    # the rotation vector reads +160°; the pose keeps the wound −200°, so the next move plans from it
    assert math.degrees(backend.pose(Arm.LEFT).theta - home.theta) == pytest.approx(-200.0, abs=1.0)
    sent = len(fakes.arms[Arm.LEFT].control.args("servoL"))
    move(backend, Arm.LEFT, [0.0, 0.0, 0.0, math.radians(-170.0)])  # to 370° from home: past 360°
    status = backend.command_status(Arm.LEFT)
    assert status.state is CommandState.FAILED
    assert "refused before sending" in status.reason and "from its home turn" in status.reason
    backend.step()
    assert len(fakes.arms[Arm.LEFT].control.args("servoL")) == sent
    move(backend, Arm.LEFT, [0.0, 0.0, 0.0, math.radians(150.0)])  # unwinding is allowed
    assert backend.command_status(Arm.LEFT).state is RUNNING


def test_the_first_read_is_taken_at_the_home_turn(real_backend):
    arms = yaml.safe_load(EXAMPLE.read_text())["arms"]
    for arm in arms.values():
        arm["gripper"] = {"type": "digital_output", "output": 2, "actuation_time_s": 0.01}
    arms["left"]["home"]["yaw_deg"] = 190  # the rotation vector reads it as −170°
    backend, _ = real_backend({"arms": arms})
    backend.step()
    assert math.degrees(backend.pose(Arm.LEFT).theta) == pytest.approx(190.0, abs=0.5)
    move(backend, Arm.LEFT, [0.0, 0.0, 0.0, math.radians(90.0)])
    assert backend.command_status(Arm.LEFT).state is RUNNING  # 90° from home, not 450°


def test_a_trajectory_that_does_not_start_at_the_arm_is_refused(real_backend):
    backend, fakes = real_backend()
    start = backend.pose(Arm.LEFT).as_array() + [0.03, 0.0, 0.0, 0.0]
    backend.start_motion(Arm.LEFT, point_to_point(start, start + [0.0, 0.05, 0.0, 0.0], backend.motion_limits))
    assert "starts 30.0 mm from the arm's measured pose" in backend.command_status(Arm.LEFT).reason


def test_halting_each_arm_stops_each_arm_with_its_deceleration(real_backend):
    backend, fakes = real_backend()
    for arm in Arm:
        move(backend, arm, [0.0, 0.05, -0.05, 0.0])
    for _ in range(10):
        backend.step()
    backend.halt(Arm.LEFT)
    assert backend.command_status(Arm.LEFT).state is CommandState.FAILED
    assert backend.command_status(Arm.RIGHT).state is RUNNING
    backend.step()
    backend.halt(Arm.RIGHT)
    deceleration = backend.cell.safety.stop_deceleration_m_s2
    for arm in Arm:
        control = fakes.arms[arm].control
        assert control.args("servoStop") == [(deceleration,)]
        assert backend.command_status(arm).reason == "halted"
    # after its halt the left arm was sent nothing more, while the right arm kept streaming
    left, right = fakes.arms[Arm.LEFT].control.names(), fakes.arms[Arm.RIGHT].control.names()
    assert left[-1] == "servoStop" and right.count("servoL") == left.count("servoL") + 1


def test_a_protective_stop_on_one_arm_stops_every_arm_and_fails_every_command(real_backend):
    backend, fakes = real_backend()
    for arm in Arm:
        move(backend, arm, [0.0, 0.05, -0.05, 0.0])
    for _ in range(5):
        backend.step()
    fakes.arms[Arm.RIGHT].receive.protective_stop = True
    backend.step()
    for arm in Arm:
        assert fakes.arms[arm].control.names()[-1] == "servoStop"
        status = backend.command_status(arm)
        assert status.state is CommandState.FAILED and "protective stop on the right arm (192.168.1.102)" in status.reason
    assert "protective stop on the right arm" in backend.fault().message
    sent = len(fakes.arms[Arm.LEFT].control.calls)
    move(backend, Arm.LEFT, [0.0, 0.0, 0.01, 0.0])  # once faulted, nothing more is sent
    backend.step()
    assert len(fakes.arms[Arm.LEFT].control.calls) == sent
    assert backend.command_status(Arm.LEFT).reason == str(backend.fault())


@pytest.mark.parametrize("how", ["flag", "exception"])
def test_a_lost_connection_stops_the_other_arm_and_names_the_lost_one(real_backend, how):
    backend, fakes = real_backend()
    for arm in Arm:
        move(backend, arm, [0.0, 0.05, -0.05, 0.0])
    backend.step()
    if how == "flag":
        fakes.arms[Arm.LEFT].control.connected = False
    else:
        fakes.arms[Arm.LEFT].receive.raise_on_read = True
    backend.step()
    assert "lost the connection to the left arm (192.168.1.101)" in backend.fault().message
    assert fakes.arms[Arm.RIGHT].control.names()[-1] == "servoStop"
    assert backend.command_status(Arm.RIGHT).state is CommandState.FAILED


def test_ctrl_c_stops_every_arm_and_a_second_one_interrupts(real_backend):
    import signal

    # Python's own Ctrl-C handler, as in a terminal: a shell starts a background job with
    # SIGINT ignored, and the backend would then hand a second Ctrl-C back to "ignore"
    before = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        backend, fakes = real_backend()
        for arm in Arm:
            move(backend, arm, [0.0, 0.05, -0.05, 0.0])
        backend.step()
        signal.raise_signal(signal.SIGINT)
        assert "interrupted by Ctrl-C" in backend.fault().message
        for arm in Arm:
            assert fakes.arms[arm].control.names()[-1] == "servoStop"
            assert "interrupted by Ctrl-C" in backend.command_status(arm).reason
        with pytest.raises(KeyboardInterrupt):
            signal.raise_signal(signal.SIGINT)
    finally:
        signal.signal(signal.SIGINT, before)


def test_close_ends_the_scripts_and_restores_the_ctrl_c_handler(real_backend):
    import signal

    before = signal.getsignal(signal.SIGINT)
    backend, fakes = real_backend()
    assert signal.getsignal(signal.SIGINT) != before
    backend.close()
    backend.close()
    assert signal.getsignal(signal.SIGINT) == before
    for arm in Arm:
        names = fakes.arms[arm].control.names()
        assert names.count("stopScript") == 1 and names[-1] == "disconnect"


def test_path_mode_sends_one_blended_movel_through_the_waypoints_and_halts_with_stopl(real_backend):
    backend, fakes = real_backend({"motion": {"mode": "path", "blend_mm": 5}}, path_cycles=400)
    start = backend.pose(Arm.LEFT).as_array()
    waypoints = start + np.array([[0, 0, 0, 0], [0.05, 0.0, -0.05, 0], [0.1, 0.02, -0.05, 0], [0.12, 0.02, -0.1, 0]])
    trajectory = through_waypoints(waypoints, backend.motion_limits)
    backend.start_motion(Arm.LEFT, trajectory)
    for _ in range(5):
        backend.step()
    control = fakes.arms[Arm.LEFT].control
    (path, asynchronous), = control.args("moveL")
    assert asynchronous and len(path) == len(trajectory.waypoints)
    blends = [entry[8] for entry in path]
    assert blends[0] == 0.0 and blends[-1] == 0.0 and 0 < max(blends) <= 0.005
    assert all(entry[6] <= backend.cell.safety.max_speed_m_s for entry in path)
    config = backend.cell.arms[Arm.LEFT]
    np.testing.assert_allclose(tcp_to_pose4(path[-1][:6], config.T_box_base).as_array(), trajectory.goal, atol=1e-9)
    backend.halt(Arm.LEFT)
    assert control.names()[-1] == "stopL"


def test_path_mode_succeeds_once_the_path_finished_at_the_goal(real_backend):
    backend, fakes = real_backend({"motion": {"mode": "path"}}, path_cycles=3)
    move(backend, Arm.LEFT, [0.05, 0.0, -0.05, 0.3])
    run_until_done(backend)
    assert backend.command_status(Arm.LEFT).state is CommandState.SUCCEEDED
    assert backend.pose(Arm.LEFT).theta == pytest.approx(backend.home_pose(Arm.LEFT).theta + 0.3)


def test_an_arm_that_stops_short_fails_after_the_settle_timeout(real_backend):
    backend, fakes = real_backend({"motion": {"settle_timeout_s": 0.1}})
    control = fakes.arms[Arm.LEFT].control
    trajectory = move(backend, Arm.LEFT, [0.0, 0.0, -0.05, 0.0])
    stuck = control.target.copy()
    control.servoL = lambda pose, *args: control.calls.append(("servoL", (pose, *args))) or True  # the arm does not move
    run_until_done(backend)
    status = backend.command_status(Arm.LEFT)
    assert status.state is CommandState.FAILED and "stopped 50.0 mm away" in status.reason
    np.testing.assert_allclose(control.target, stuck)
    assert len(control.args("servoL")) == len(trajectory.sample_times(125.0))  # nothing sent past the goal


def test_digital_output_gripper_switches_its_output_and_holds_when_closed(real_backend):
    backend, fakes = real_backend()
    backend.start_gripper(Arm.RIGHT, True)
    run_until_done(backend, (Arm.RIGHT,))
    assert fakes.arms[Arm.RIGHT].io.outputs == [(2, True)]
    assert backend.gripper_closed(Arm.RIGHT) and backend.holding(Arm.RIGHT)
    backend.start_gripper(Arm.RIGHT, False)
    run_until_done(backend, (Arm.RIGHT,))
    assert fakes.arms[Arm.RIGHT].io.outputs == [(2, True), (2, False)]
    assert not backend.gripper_closed(Arm.RIGHT) and not backend.holding(Arm.RIGHT)


def test_capture_and_the_cell_geometry_come_from_the_camera_and_the_calibration(real_backend):
    backend, _ = real_backend()
    frame = backend.capture()
    assert frame.depth.shape == (48, 64)
    # the grippers where the arms measure them, for perception's self-filter
    assert frame.tools.shape == (2, 7)
    for row, arm in zip(frame.tools, backend.cell.arms):
        assert row[:4] == pytest.approx(backend.pose(arm).as_array())
        assert row[4] == row[5] == backend.cell.arms[arm].gripper.radius_m and row[6] == 0.0
    assert backend.base_xy(Arm.LEFT) == pytest.approx([-0.435, -0.05])
    assert math.isclose(backend.home_pose(Arm.RIGHT).x, 0.195)


def surface(backend, arm, height_m, stiffness_n_m, bias_n=0.0):
    """A TCP force reading (base frame) from a surface at box height ``height_m`` pushing the
    tool up in proportion to how far below it the tool is, plus a constant sensor offset."""
    config = backend.cell.arms[arm]
    up = np.linalg.inv(config.T_box_base)[:3, :3] @ np.array([0.0, 0.0, 1.0])  # box z in the base frame

    def force_at(tcp):
        depth = max(0.0, height_m - tcp_to_pose4(tcp, config.T_box_base).z)
        return [*(up * (stiffness_n_m * depth + bias_n)), 0.0, 0.0, 0.0]

    return force_at


def test_a_descent_stops_on_contact_at_the_press_force_bound(real_backend):
    backend, fakes = real_backend()
    home = backend.home_pose(Arm.LEFT)
    fakes.arms[Arm.LEFT].receive.force_at = surface(backend, Arm.LEFT, home.z - 0.05, 3000.0)
    trajectory = move(backend, Arm.LEFT, [0.0, 0.0, -0.1, 0.0])  # 50 mm into the surface
    run_until_done(backend)
    status = backend.command_status(Arm.LEFT)
    assert status.state is CommandState.SUCCEEDED and "stopped on contact" in status.reason
    # 30 N on 3 N/mm: 10 mm into it, give or take the last control period's travel
    assert backend.pose(Arm.LEFT).z == pytest.approx(home.z - 0.06, abs=0.002)
    control = fakes.arms[Arm.LEFT].control
    assert control.names()[-1] == "servoStop"
    assert len(control.args("servoL")) < len(trajectory.sample_times(125.0))  # the rest is never sent


def test_an_offset_force_and_a_motion_that_does_not_go_down_do_not_stop(real_backend):
    backend, fakes = real_backend()
    home = backend.home_pose(Arm.LEFT)
    receive = fakes.arms[Arm.LEFT].receive
    receive.force_at = surface(backend, Arm.LEFT, 0.0, 3000.0, bias_n=50.0)  # the sensor reads 50 N all along
    backend.step()
    move(backend, Arm.LEFT, [0.0, 0.0, -0.1, 0.0])
    run_until_done(backend)
    assert backend.command_status(Arm.LEFT).state is CommandState.SUCCEEDED
    assert backend.pose(Arm.LEFT).z == pytest.approx(home.z - 0.1, abs=1e-6)
    # sideways and up, the arm carries on through a 60 N change (the UR's own protective stop guards it)
    receive.force_at = surface(backend, Arm.LEFT, home.z, 3000.0)  # 300 N where it stands, falling as it rises
    backend.step()
    move(backend, Arm.LEFT, [0.05, 0.0, 0.08, 0.0])
    run_until_done(backend)
    assert backend.command_status(Arm.LEFT).state is CommandState.SUCCEEDED
    assert backend.pose(Arm.LEFT).z == pytest.approx(home.z - 0.02, abs=1e-6)
    # and so does a move down and sideways (a Hover): stopped, it would report arriving where it did not
    receive.force_at = surface(backend, Arm.LEFT, home.z - 0.03, 3000.0)
    move(backend, Arm.LEFT, [0.05, 0.0, -0.06, 0.0])
    run_until_done(backend)
    assert backend.command_status(Arm.LEFT).state is CommandState.SUCCEEDED
    assert backend.pose(Arm.LEFT).z == pytest.approx(home.z - 0.08, abs=1e-6)
