"""The Robotiq 2F driver against a loopback test-double server speaking the URCap protocol."""

import socket
import time

import pytest

from leobt.backends.ur_rtde.calibration import GripperConfig
from leobt.backends.ur_rtde.grippers import GripperError, RobotiqGripper

from ur_test_doubles import FakeRobotiqServer


@pytest.fixture
def server():
    made = []

    def make(**options):
        made.append(FakeRobotiqServer(**options))
        return made[-1]

    yield make
    for server in made:
        server.close()


def poll_until_done(gripper, max_polls=100):
    for k in range(max_polls):
        result = gripper.poll(now=float(k))
        if result is not None:
            return result
    raise AssertionError("the gripper never finished")


def test_connecting_activates_and_closing_sends_speed_force_position_go(server):
    fake = server(object_at=200)
    config = GripperConfig("robotiq", "127.0.0.1", port=fake.port, speed=128, force=40)
    gripper = RobotiqGripper(config, "left", timeout_s=1.0)
    gripper.start(close=True, now=0.0)
    result = poll_until_done(gripper)
    gripper.disconnect()
    assert fake.lines[:2] == ["GET STA", "SET ACT 1"]
    sets = [line for line in fake.lines if line.startswith("SET") and line != "SET ACT 1"]
    assert sets == ["SET SPE 128", "SET FOR 40", "SET POS 255", "SET GTO 1"]
    assert result.holding  # the jaws met the object at 200 before reaching 255


def test_closing_on_nothing_holds_nothing_unless_the_fixture_closes_fully(server):
    for holding, expected in (("contact", False), ("closed", True)):
        fake = server(object_at=None)
        config = GripperConfig("robotiq", "127.0.0.1", port=fake.port, holding=holding)
        gripper = RobotiqGripper(config, "right", timeout_s=1.0)
        gripper.start(close=True, now=0.0)
        assert poll_until_done(gripper).holding is expected
        gripper.disconnect()


def test_opening_releases_and_stop_sends_go_zero(server):
    fake = server()
    gripper = RobotiqGripper(GripperConfig("robotiq", "127.0.0.1", port=fake.port), "left", timeout_s=1.0)
    gripper.start(close=False, now=0.0)
    assert poll_until_done(gripper).holding is False
    gripper.stop()
    gripper.disconnect()
    assert "SET POS 0" in fake.lines and fake.lines[-1] == "SET GTO 0"


def test_a_silent_gripper_is_an_error_naming_the_arm_and_address(server):
    fake = server(silent=True)
    with pytest.raises(GripperError, match=rf"Robotiq gripper of the left arm \(127.0.0.1:{fake.port}\)"):
        RobotiqGripper(GripperConfig("robotiq", "127.0.0.1", port=fake.port), "left", timeout_s=0.2)


def test_no_urcap_listening_is_an_error_that_says_so():
    with socket.socket() as probe:  # a port nobody listens on
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    with pytest.raises(GripperError, match="is the Robotiq URCap installed"):
        RobotiqGripper(GripperConfig("robotiq", "127.0.0.1", port=port), "right", timeout_s=0.2)


def test_the_backend_drives_each_arms_robotiq_and_reports_the_grasp(server, scenario, write_calibration):
    import yaml

    from leobt.arms import Arm
    from leobt.backends.base import CommandState
    from leobt.backends.ur_rtde.backend import URRTDEBackend
    from leobt.backends.ur_rtde.calibration import load_calibration
    from leobt.backends.ur_rtde.poses import pose4_to_tcp

    from ur_test_doubles import EXAMPLE, FakeCamera
    from ur_test_doubles import FakeCell

    fakes_by_arm = {Arm.LEFT: server(object_at=200), Arm.RIGHT: server(object_at=None)}
    arms = yaml.safe_load(EXAMPLE.read_text())["arms"]
    for arm, fake in fakes_by_arm.items():
        arms[arm.value]["gripper"] = {"type": "robotiq", "host": "127.0.0.1", "port": fake.port}
    path = write_calibration({"arms": arms})
    cell = load_calibration(path)
    cell_doubles = FakeCell({arm: pose4_to_tcp(cell.arms[arm].home, cell.arms[arm].T_box_base) for arm in Arm})
    backend = URRTDEBackend(scenario, calibration=path, connect=cell_doubles, camera=FakeCamera())
    try:
        for arm in Arm:
            backend.start_gripper(arm, True)
        deadline = time.monotonic() + 20.0  # generous: the fake servers answer on a loaded CI machine too
        while time.monotonic() < deadline:
            backend.step()
            if all(backend.command_status(arm).state is CommandState.SUCCEEDED for arm in Arm):
                break
        assert backend.holding(Arm.LEFT) and not backend.holding(Arm.RIGHT)
        assert all(backend.gripper_closed(arm) for arm in Arm)
    finally:
        backend.close()
    assert all("SET POS 255" in fake.lines for fake in fakes_by_arm.values())
