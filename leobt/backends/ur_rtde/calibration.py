"""The real cell's configuration: where each arm and the camera stand, grippers, safety, motion.

Read from a calibration YAML (see ``docs/real-robot.md`` and ``docs/examples/calibration.yaml``);
lengths in the file are millimetres (``_mm``) and angles degrees (``_deg``), as the paper and
the CLI speak, and become SI here. A pose in the file is either ``{position_mm, yaw_deg}`` (an
arm standing upright, or a camera looking straight down with its image x-axis at the yaw) or a
full ``matrix`` (4 x 4, metres). For a dry run without a file, :func:`cell_from_scenario` places
the arms as the simulators do.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from leobt.arms import Arm
from leobt.errors import LeobtError, did_you_mean
from leobt.geometry.pose import Pose4
from leobt.motion import MotionError, MotionLimits, Workspace
from leobt.backends.ur_rtde.poses import TOOL_DOWN, base_transform, yaw_matrix
from leobt.scenario import Scenario

CONTROLLER_RATES_HZ = {"cb3": 125.0, "e-series": 500.0}
"""RTDE rates: CB3 controllers run 125 Hz, e-Series 500 Hz."""

ROBOTIQ_PORT = 63352
"""The Robotiq URCap's socket on the robot controller."""


class CalibrationError(LeobtError):
    """A calibration file that cannot be read: a missing or unknown key, a bad value."""


@dataclass(frozen=True)
class GripperConfig:
    """A Robotiq 2F over its URCap socket, or a fixture driven by one digital output.

    Robotiq: positions, speed and force are the gripper's 0–255 registers; ``holding`` is
    ``contact`` (an object stopped the jaws) or ``closed`` (a fixture that closes fully).
    Digital output: ``output`` 0–7 is set to ``close_level`` to close, and the jaws are taken
    to have moved ``actuation_time_s`` later (no feedback). Both fail after ``timeout_s``.
    """

    kind: str
    host: str
    port: int = ROBOTIQ_PORT
    open_position: int = 0
    close_position: int = 255
    speed: int = 255
    force: int = 50
    holding: str = "contact"
    output: int = 0
    close_level: bool = True
    actuation_time_s: float = 0.5
    timeout_s: float = 5.0
    radius_m: float = 0.075
    height_m: float = 0.17
    """The gripper's body around the TCP (Backend.gripper_size_m) as a vertical cylinder:
    about a Robotiq 2F-85 with its coupling (its open fingers span ~150 mm, so a 75 mm radius;
    ~0.16 m from the fingertips to the flange)."""


@dataclass(frozen=True)
class ArmConfig:
    """One arm: its controller's address, base pose in the box frame, x(t0) and gripper."""

    arm: Arm
    host: str
    T_box_base: np.ndarray
    home: Pose4
    gripper: GripperConfig


@dataclass(frozen=True)
class CameraConfig:
    """The RealSense: which one, its stream, and its pose in the box frame (OpenCV axes)."""

    serial: str | None
    width: int
    height: int
    fps: int
    T_box_camera: np.ndarray


@dataclass(frozen=True)
class SafetyConfig:
    """Checked before anything is sent: every target inside ``workspace``, the tool's linear
    and angular speed and acceleration within the caps, a motion starting where the arm is
    (``start_tolerance_m``), the tool within ``max_tilt_rad`` of straight down at connection,
    its θ within ``max_wrist_turn_rad`` of its home turn (a gripper's cable, a UR5's ±360° wrist
    3). Stops decelerate at ``stop_deceleration_m_s2``. While it runs, a motion straight down
    stops where it stands once the TCP force has changed by ``max_press_force_n`` since it
    started: a stiff UR driven to a press's target (6 mm below the centre line) would squeeze
    the rod, where the simulated drives stop on it (PyBullet at 20 N, MuJoCo at 60 N)."""

    workspace: Workspace
    max_speed_m_s: float = 0.25
    max_acceleration_m_s2: float = 1.0
    max_angular_speed_rad_s: float = math.radians(85.0)
    max_angular_acceleration_rad_s2: float = math.radians(170.0)
    stop_deceleration_m_s2: float = 2.0
    start_tolerance_m: float = 0.005
    max_tilt_rad: float = math.radians(5.0)
    max_wrist_turn_rad: float = math.radians(360.0)
    max_press_force_n: float = 30.0

    def motion_limits(self) -> MotionLimits:
        """Per-axis planning limits whose worst case (all three axes at once) stays within the caps."""
        v = self.max_speed_m_s / math.sqrt(3.0)
        a = self.max_acceleration_m_s2 / math.sqrt(3.0)
        defaults = MotionLimits()
        jerk_ratio = defaults.jerk[0] / defaults.acceleration[0]
        angular_jerk_ratio = defaults.jerk[3] / defaults.acceleration[3]
        return MotionLimits(
            velocity=(v, v, v, self.max_angular_speed_rad_s),
            acceleration=(a, a, a, self.max_angular_acceleration_rad_s2),
            jerk=(jerk_ratio * a,) * 3 + (angular_jerk_ratio * self.max_angular_acceleration_rad_s2,),
        )


@dataclass(frozen=True)
class MotionConfig:
    """How trajectories reach the controller: ``servo`` streams servoL every control period
    (``lookahead_s`` in [0.03, 0.2], ``gain`` in [100, 2000]); ``path`` sends one blended moveL
    through the trajectory's waypoints (``blend_m``). A command is done when the measured pose
    is within the tolerances of the goal, and fails ``settle_timeout_s`` after the trajectory's
    end otherwise."""

    mode: str = "servo"
    frequency_hz: float = 125.0
    lookahead_s: float = 0.1
    gain: float = 300.0
    blend_m: float = 0.005
    position_tolerance_m: float = 0.002
    angle_tolerance_rad: float = math.radians(1.0)
    settle_timeout_s: float = 2.0


@dataclass(frozen=True)
class CellConfig:
    """The whole real cell."""

    arms: dict[Arm, ArmConfig]
    camera: CameraConfig
    safety: SafetyConfig
    motion: MotionConfig
    controller: str = "cb3"


class _Reader:
    """Typed access to one mapping of the file; every error names the file, section and key."""

    def __init__(self, data: Any, where: str, allowed: set[str]) -> None:
        if not isinstance(data, dict):
            raise CalibrationError(f"{where}: expected a mapping of {', '.join(sorted(allowed))}")
        for key in data:
            if key not in allowed:
                raise CalibrationError(f"{where}: unknown key {key!r}{did_you_mean(str(key), allowed)}")
        self.data, self.where = data, where

    def has(self, key: str) -> bool:
        return key in self.data

    def section(self, key: str, allowed: set[str], required: bool = False) -> _Reader:
        if required and key not in self.data:
            raise CalibrationError(f"{self.where}: missing {key!r}")
        return _Reader(self.data.get(key, {}), f"{self.where}: {key}", allowed)

    def number(self, key: str, default: float | None = None, low: float | None = None, high: float | None = None) -> float:
        if key not in self.data:
            if default is None:
                raise CalibrationError(f"{self.where}: missing {key!r}")
            return float(default)
        value = self.data[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise CalibrationError(f"{self.where}: {key!r} must be a number, got {value!r}")
        if (low is not None and value < low) or (high is not None and value > high):
            raise CalibrationError(f"{self.where}: {key!r} is {value}; accepted: {low} to {high}")
        return float(value)

    def positive(self, key: str, default: float) -> float:
        value = self.number(key, default)
        if value <= 0:
            raise CalibrationError(f"{self.where}: {key!r} must be positive, got {value}")
        return value

    def integer(self, key: str, default: int, low: int, high: int) -> int:
        value = self.data.get(key, default)
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
            raise CalibrationError(f"{self.where}: {key!r} must be an integer from {low} to {high}, got {value!r}")
        return value

    def choice(self, key: str, choices: tuple[str, ...], default: str) -> str:
        value = self.data.get(key, default)
        if value not in choices:
            raise CalibrationError(f"{self.where}: {key!r} is {value!r}; accepted: {', '.join(choices)}")
        return str(value)

    def text(self, key: str, default: str | None = None) -> str | None:
        value = self.data.get(key, default)
        if value is None:
            return None
        if not isinstance(value, (str, int)) or isinstance(value, bool):
            raise CalibrationError(f"{self.where}: {key!r} must be a string, got {value!r}")
        return str(value)

    def vector_mm(self, key: str, size: int = 3) -> np.ndarray:
        value = self.data.get(key)
        if not (isinstance(value, list) and len(value) == size and all(_is_number(v) for v in value)):
            raise CalibrationError(f"{self.where}: {key!r} must be a list of {size} numbers in mm, got {value!r}")
        return np.array(value, dtype=float) / 1e3

    def transform(self, key: str, looking_down: bool) -> np.ndarray:
        """A 4 x 4 pose from ``{position_mm, yaw_deg}`` or ``{matrix}``."""
        pose = self.section(key, {"position_mm", "yaw_deg", "matrix"}, required=True)
        if pose.has("matrix"):
            if pose.has("position_mm") or pose.has("yaw_deg"):
                raise CalibrationError(f"{pose.where}: give either 'matrix' or 'position_mm' and 'yaw_deg', not both")
            matrix = np.array(pose.data["matrix"], dtype=float) if _is_matrix(pose.data["matrix"]) else None
            if matrix is None or not np.allclose(matrix[3], [0, 0, 0, 1]):
                raise CalibrationError(f"{pose.where}: 'matrix' must be 4 rows of 4 numbers (metres), the last [0, 0, 0, 1]")
            rotation = matrix[:3, :3]
            if not np.allclose(rotation @ rotation.T, np.eye(3), atol=1e-4) or np.linalg.det(rotation) < 0:
                raise CalibrationError(f"{pose.where}: the matrix's upper-left 3 x 3 block is not a rotation")
            return matrix
        transform = base_transform(pose.vector_mm("position_mm"), math.radians(pose.number("yaw_deg", 0.0)))
        if looking_down:
            transform[:3, :3] = yaw_matrix(math.radians(pose.number("yaw_deg", 0.0))) @ TOOL_DOWN
        return transform


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _is_matrix(value: Any) -> bool:
    return isinstance(value, list) and len(value) == 4 and all(
        isinstance(row, list) and len(row) == 4 and all(_is_number(v) for v in row) for row in value
    )


_GRIPPER_KEYS = {
    "type", "host", "port", "open_position", "close_position", "speed", "force", "holding",
    "output", "close_level", "actuation_time_s", "timeout_s", "radius_mm", "height_mm",
}


def _gripper(reader: _Reader, arm_host: str) -> GripperConfig:
    kind = reader.choice("type", ("robotiq", "digital_output"), "robotiq")
    close_level = reader.data.get("close_level", True)
    if not isinstance(close_level, bool):
        raise CalibrationError(f"{reader.where}: 'close_level' must be true or false, got {close_level!r}")
    return GripperConfig(
        kind=kind,
        host=reader.text("host", arm_host) or arm_host,
        port=reader.integer("port", ROBOTIQ_PORT, 1, 65535),
        open_position=reader.integer("open_position", 0, 0, 255),
        close_position=reader.integer("close_position", 255, 0, 255),
        speed=reader.integer("speed", 255, 0, 255),
        force=reader.integer("force", 50, 0, 255),
        holding=reader.choice("holding", ("contact", "closed"), "contact"),
        output=reader.integer("output", 0, 0, 7),
        close_level=close_level,
        actuation_time_s=reader.positive("actuation_time_s", 0.5),
        timeout_s=reader.positive("timeout_s", 5.0),
        radius_m=reader.positive("radius_mm", 75.0) / 1e3,
        height_m=reader.positive("height_mm", 170.0) / 1e3,
    )


def _arm(reader: _Reader, arm: Arm) -> ArmConfig:
    host = reader.text("host")
    if not host:
        raise CalibrationError(f"{reader.where}: missing 'host' (the controller's IP address)")
    home = reader.section("home", {"position_mm", "yaw_deg"}, required=True)
    return ArmConfig(
        arm=arm,
        host=host,
        T_box_base=reader.transform("base", looking_down=False),
        home=Pose4(*home.vector_mm("position_mm"), math.radians(home.number("yaw_deg", 0.0))),
        gripper=_gripper(reader.section("gripper", _GRIPPER_KEYS), host),
    )


def _safety(reader: _Reader) -> SafetyConfig:
    box = reader.section("workspace_mm", {"lower", "upper"}, required=True)
    try:
        workspace = Workspace(tuple(box.vector_mm("lower")), tuple(box.vector_mm("upper")))
    except MotionError as error:
        raise CalibrationError(f"{box.where}: {error}") from None
    return SafetyConfig(
        workspace=workspace,
        max_speed_m_s=reader.positive("max_speed_mm_s", 250.0) / 1e3,
        max_acceleration_m_s2=reader.positive("max_acceleration_mm_s2", 1000.0) / 1e3,
        max_angular_speed_rad_s=math.radians(reader.positive("max_angular_speed_deg_s", 85.0)),
        max_angular_acceleration_rad_s2=math.radians(reader.positive("max_angular_acceleration_deg_s2", 170.0)),
        stop_deceleration_m_s2=reader.positive("stop_deceleration_mm_s2", 2000.0) / 1e3,
        start_tolerance_m=reader.positive("start_tolerance_mm", 5.0) / 1e3,
        max_tilt_rad=math.radians(reader.positive("max_tilt_deg", 5.0)),
        max_wrist_turn_rad=math.radians(reader.positive("max_wrist_turn_deg", 360.0)),
        max_press_force_n=reader.positive("max_press_force_n", 30.0),
    )


def _motion(reader: _Reader, controller: str) -> MotionConfig:
    return MotionConfig(
        mode=reader.choice("mode", ("servo", "path"), "servo"),
        frequency_hz=reader.number("frequency_hz", CONTROLLER_RATES_HZ[controller], 1.0, 500.0),
        lookahead_s=reader.number("lookahead_s", 0.1, 0.03, 0.2),
        gain=reader.number("gain", 300.0, 100.0, 2000.0),
        blend_m=reader.number("blend_mm", 5.0, 0.0, 100.0) / 1e3,
        position_tolerance_m=reader.positive("position_tolerance_mm", 2.0) / 1e3,
        angle_tolerance_rad=math.radians(reader.positive("angle_tolerance_deg", 1.0)),
        settle_timeout_s=reader.positive("settle_timeout_s", 2.0),
    )


def cell_from_mapping(data: Any, where: str = "calibration") -> CellConfig:
    """A CellConfig from a parsed calibration YAML mapping."""
    top = _Reader(data, where, {"controller", "arms", "camera", "safety", "motion"})
    controller = top.choice("controller", tuple(CONTROLLER_RATES_HZ), "cb3")
    arms_reader = top.section("arms", {arm.value for arm in Arm}, required=True)
    arm_keys = {"host", "base", "home", "gripper"}
    arms = {arm: _arm(arms_reader.section(arm.value, arm_keys, required=True), arm) for arm in Arm}
    camera = top.section("camera", {"serial", "width", "height", "fps", "pose"}, required=True)
    return CellConfig(
        arms=arms,
        camera=CameraConfig(
            serial=camera.text("serial"),
            width=camera.integer("width", 640, 1, 4096),
            height=camera.integer("height", 480, 1, 4096),
            fps=camera.integer("fps", 30, 1, 300),
            T_box_camera=camera.transform("pose", looking_down=True),
        ),
        safety=_safety(top.section("safety", {
            "workspace_mm", "max_speed_mm_s", "max_acceleration_mm_s2", "max_angular_speed_deg_s",
            "max_angular_acceleration_deg_s2", "stop_deceleration_mm_s2", "start_tolerance_mm", "max_tilt_deg",
            "max_wrist_turn_deg", "max_press_force_n",
        }, required=True)),
        motion=_motion(top.section("motion", {
            "mode", "frequency_hz", "lookahead_s", "gain", "blend_mm", "position_tolerance_mm",
            "angle_tolerance_deg", "settle_timeout_s",
        }), controller),
        controller=controller,
    )


def load_calibration(path: str | Path) -> CellConfig:
    """Read a calibration YAML file; errors name the file, the section and the key."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise CalibrationError(f"{path}: no such calibration file") from None
    except (OSError, UnicodeDecodeError) as error:
        raise CalibrationError(f"{path}: cannot read the calibration file ({error})") from None
    except yaml.YAMLError as error:
        raise CalibrationError(f"{path}: not valid YAML ({error})".replace("\n", " ")) from None
    return cell_from_mapping(data, str(path))


def default_workspace(scenario: Scenario) -> Workspace:
    """A generous box around the box and the table beside it, for dry runs without a file."""
    box = scenario.box
    half_x = box.length_m / 2 + 0.45
    half_y = box.width_m / 2 + 0.35
    return Workspace((-half_x, -half_y, 0.0), (half_x, half_y, box.height_m + 0.45))


def cell_from_scenario(scenario: Scenario) -> CellConfig:
    """The cell as the simulators build it (arms facing the box, CB3 rates), for dry runs."""
    arms = {}
    for spec in scenario.arm_specs():
        yaw = 0.0 if spec.arm is Arm.LEFT else math.pi
        arms[spec.arm] = ArmConfig(
            arm=spec.arm,
            host=f"dry-run-{spec.arm.value}",
            T_box_base=base_transform(np.array(spec.base_m), yaw),
            home=spec.home,
            gripper=GripperConfig(kind="robotiq", host=f"dry-run-{spec.arm.value}"),
        )
    camera = scenario.camera
    return CellConfig(
        arms=arms,
        camera=CameraConfig(None, camera.width, camera.height, 30, camera.T_box_camera),
        safety=SafetyConfig(workspace=default_workspace(scenario)),
        motion=MotionConfig(),
    )
