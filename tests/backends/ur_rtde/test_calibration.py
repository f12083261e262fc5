"""The calibration file: the example reads, units become SI, errors name the key."""

import math

import numpy as np
import pytest
import yaml

from leobt.arms import Arm
from leobt.backends.ur_rtde.calibration import CalibrationError, cell_from_scenario, load_calibration

from ur_test_doubles import EXAMPLE


def test_the_example_file_reads_in_si_units():
    cell = load_calibration(EXAMPLE)
    left, right = cell.arms[Arm.LEFT], cell.arms[Arm.RIGHT]
    np.testing.assert_allclose(left.T_box_base[:3, 3], [-0.435, -0.05, 0.0])
    # the right arm is turned round: its base x-axis points along −i_B
    np.testing.assert_allclose(right.T_box_base[:3, 0], [-1.0, 0.0, 0.0], atol=1e-12)
    assert left.home.z == pytest.approx(0.28)
    assert left.gripper.kind == "robotiq" and left.gripper.host == "192.168.1.101" and left.gripper.port == 63352
    assert (left.gripper.radius_m, left.gripper.height_m) == pytest.approx((0.075, 0.17))  # a 2F-85 unless told
    assert cell.motion.frequency_hz == 125.0
    assert cell.safety.max_speed_m_s == pytest.approx(0.25)
    assert math.degrees(cell.safety.max_wrist_turn_rad) == pytest.approx(360.0)
    assert cell.safety.max_press_force_n == pytest.approx(30.0)
    # the camera looks straight down: its optical axis is −k_B
    np.testing.assert_allclose(cell.camera.T_box_camera[:3, 2], [0.0, 0.0, -1.0], atol=1e-12)


def test_the_wrist_turn_bound_is_read_in_degrees(write_calibration):
    cell = load_calibration(write_calibration({"safety": {"max_wrist_turn_deg": 270}}))
    assert cell.safety.max_wrist_turn_rad == pytest.approx(math.radians(270.0))


def test_the_press_force_bound_is_read_in_newtons(write_calibration):
    assert load_calibration(write_calibration({"safety": {"max_press_force_n": 12.5}})).safety.max_press_force_n == 12.5


def test_e_series_streams_at_500_hz(write_calibration):
    assert load_calibration(write_calibration({"controller": "e-series"})).motion.frequency_hz == 500.0


def test_planning_limits_keep_a_diagonal_motion_within_the_speed_and_acceleration_caps():
    cell = load_calibration(EXAMPLE)
    limits = cell.safety.motion_limits()
    assert np.linalg.norm(limits.velocity[:3]) == pytest.approx(cell.safety.max_speed_m_s)
    assert np.linalg.norm(limits.acceleration[:3]) == pytest.approx(cell.safety.max_acceleration_m_s2)
    assert limits.velocity[3] == pytest.approx(math.radians(85.0))


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"motion": {"gian": 300}}, "unknown key 'gian' (did you mean 'gain'?)"),
        ({"motion": {"gain": 50}}, "'gain' is 50; accepted: 100.0 to 2000.0"),
        ({"motion": {"lookahead_s": 0.5}}, "'lookahead_s' is 0.5; accepted: 0.03 to 0.2"),
        ({"controller": "cb2"}, "'controller' is 'cb2'; accepted: cb3, e-series"),
        ({"safety": {"max_wrist_turn_deg": 0}}, "'max_wrist_turn_deg'"),
        ({"safety": {"max_press_force_n": -5}}, "'max_press_force_n'"),
        ({"safety": {"workspace_mm": {"lower": [0, 0, 0], "upper": [100, 100]}}}, "'upper' must be a list of 3 numbers"),
        ({"safety": {"workspace_mm": {"lower": [0, 0, 0], "upper": [100, -100, 100]}}}, "workspace axis y"),
        ({"camera": {"pose": {"matrix": [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}}}, "not a rotation"),
    ],
)
def test_errors_name_the_file_section_and_key(write_calibration, changes, message):
    path = write_calibration(changes)
    with pytest.raises(CalibrationError) as error:
        load_calibration(path)
    assert message in str(error.value) and str(path) in str(error.value)


def test_a_real_cell_without_a_workspace_is_refused(write_calibration):
    path = write_calibration({"safety": {"max_speed_mm_s": 100}})
    data = yaml.safe_load(path.read_text())
    del data["safety"]["workspace_mm"]
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(CalibrationError, match="safety: missing 'workspace_mm'"):
        load_calibration(path)


def test_dry_run_cell_places_the_arms_as_the_scenario_does(scenario):
    cell = cell_from_scenario(scenario)
    for spec in scenario.arm_specs():
        np.testing.assert_allclose(cell.arms[spec.arm].T_box_base[:3, 3], spec.base_m)
        assert cell.arms[spec.arm].home == spec.home
        x, y, z = spec.home.position
        cell.safety.workspace.check(np.array([x, y, z, 0.0]))


def test_the_gripper_size_is_read_in_mm_and_must_be_positive(write_calibration):
    path = write_calibration()
    data = yaml.safe_load(path.read_text())
    data["arms"]["left"]["gripper"].update({"radius_mm": 60, "height_mm": 140})
    path.write_text(yaml.safe_dump(data))
    gripper = load_calibration(path).arms[Arm.LEFT].gripper
    assert (gripper.radius_m, gripper.height_m) == pytest.approx((0.06, 0.14))
    data["arms"]["left"]["gripper"]["radius_mm"] = 0
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(CalibrationError, match="'radius_mm' must be positive"):
        load_calibration(path)
