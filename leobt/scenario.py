"""The packing cell, described once and engine-neutral: object, box, table, arms, camera, start.

Everything is in the box frame {F_B} (origin at the box bottom centre, x along its length,
z up; the table top is z = 0). Each simulator builds its own scene from a :class:`Scenario`;
the real-robot backend reads the same camera and arm placement from its calibration.
A scenario comes from the CLI's ``--object``/``--box`` or from a small YAML file (see
``docs/scenario.md``); engine-specific options live under the engine's own key.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from leobt.arms import Arm
from leobt.catalog import LEO, MATERIALS, WALL_THICKNESS_M, Box, Material, material_from_mapping, parse_box, parse_object
from leobt.errors import LeobtError, SpecError, did_you_mean
from leobt.geometry.pose import Pose4


class ScenarioError(LeobtError):
    """A scenario file that cannot be read."""


@dataclass(frozen=True)
class CameraSpec:
    """A top-view depth camera like the paper's RealSense L515, looking straight down.

    The default intrinsics give the L515's 70° x 55° depth field of view at its full 1024 x 768;
    1.6 m above the table it sees 2.2 x 1.7 m there, and at 0.6 m above the box still 1.3 m
    wide, where a stiff rod's tail, levered up over the rim, stands. Noise is
    a seeded Gaussian of ``noise_m`` at 1 m growing with depth², and ``dropout`` is the share of
    pixels with no return (L515: about 1 mm and a few % on foam).
    """

    width: int = 1024
    height: int = 768
    horizontal_fov_deg: float = 70.0
    position_m: tuple[float, float, float] = (-0.1, 0.0, 1.6)
    noise_m: float = 0.001
    dropout: float = 0.02

    @property
    def K(self) -> np.ndarray:
        fx = (self.width / 2) / math.tan(math.radians(self.horizontal_fov_deg) / 2)
        return np.array([[fx, 0.0, self.width / 2], [0.0, fx, self.height / 2], [0.0, 0.0, 1.0]])

    @property
    def T_box_camera(self) -> np.ndarray:
        """Camera (OpenCV: x right, y down, z forward) to box frame: looking down, x along i_B."""
        transform = np.eye(4)
        transform[:3, :3] = np.diag([1.0, -1.0, -1.0])
        transform[:3, 3] = self.position_m
        return transform


@dataclass(frozen=True)
class ArmSpec:
    """One arm: where its base stands and x(t0), its initial pose above the cell."""

    arm: Arm
    base_m: tuple[float, float, float]
    home: Pose4


@dataclass(frozen=True)
class TableSpec:
    """The table top (z = 0) as a thick slab: soft bodies ignore planes."""

    center_xy_m: tuple[float, float] = (-0.25, -0.10)
    size_xy_m: tuple[float, float] = (2.0, 1.1)
    thickness_m: float = 0.05
    yaw_rad: float = 0.0


@dataclass(frozen=True)
class StartSpec:
    """The object's seeded initial configuration on the table beside the box.

    ``straight``: from ``first_end_m`` along ``heading_rad``; ``arc``: the same with a constant
    ``curvature_per_m``; ``points``: the centre line given (its length wins over the spec's).
    ``jitter_m``/``jitter_rad`` perturb position and heading by the seed.
    """

    shape: str = "straight"
    first_end_m: tuple[float, float] | None = None  # None: in front of the box, at its +x end
    heading_rad: float = math.pi
    curvature_per_m: float = 0.0
    points_m: tuple[tuple[float, float], ...] = ()
    jitter_m: float = 0.01
    jitter_rad: float = 0.03


@dataclass(frozen=True)
class Scenario:
    """The whole cell; ``engine`` holds per-engine options, e.g. ``{"pybullet": {...}}``."""

    leo: LEO
    box: Box
    seed: int = 0
    arm_model: str = "floating"  # "floating" (grippers only) or "ur3"
    object_model: str = "rod"  # "rod" (discrete elastic rod) or "softbody"
    wall_thickness_m: float = WALL_THICKNESS_M
    table: TableSpec = TableSpec()
    camera: CameraSpec = CameraSpec()
    start: StartSpec = StartSpec()
    arms: tuple[ArmSpec, ArmSpec] | None = None  # None: the default placement for the box
    engine: dict[str, dict[str, Any]] = field(default_factory=dict)
    materials: dict[str, Material] = field(default_factory=lambda: dict(MATERIALS))  # the catalog and the file's own

    def arm_specs(self) -> tuple[ArmSpec, ArmSpec]:
        """The arms, by default on either side of the box along i_B, homes above its short ends."""
        if self.arms is not None:
            return self.arms
        half = self.box.length_m / 2
        home_z = self.box.height_m + 0.20
        return (
            ArmSpec(Arm.LEFT, (-half - 0.30, -0.05, 0.0), Pose4(-half - 0.06, 0.0, home_z, 0.0)),
            ArmSpec(Arm.RIGHT, (half + 0.30, -0.05, 0.0), Pose4(half + 0.06, 0.0, home_z, 0.0)),
        )

    def arm_spec(self, arm: Arm) -> ArmSpec:
        return next(spec for spec in self.arm_specs() if spec.arm is arm)

    def start_centreline(self, count: int) -> np.ndarray:
        """(count, 3) centre-line points of the object's seeded start, from its first end."""
        rng = np.random.default_rng(self.seed)
        d, length = self.leo.width_m, self.leo.length_m
        start = self.start
        if start.shape == "points":
            xy = np.asarray(start.points_m, dtype=float)
            steps = np.linalg.norm(np.diff(xy, axis=0), axis=1)
            along = np.concatenate([[0.0], np.cumsum(steps)])
            s = np.linspace(0.0, along[-1], count)
            xy = np.column_stack([np.interp(s, along, xy[:, 0]), np.interp(s, along, xy[:, 1])])
            return np.column_stack([xy, np.full(count, d / 2)])
        first = start.first_end_m or (
            self.box.length_m / 2,
            -(self.box.width_m / 2 + self.wall_thickness_m + 0.04 + d / 2),
        )
        origin = np.asarray(first) + rng.normal(0.0, start.jitter_m, 2)
        heading = start.heading_rad + rng.normal(0.0, start.jitter_rad)
        s = np.linspace(0.0, length, count)
        angle = heading + start.curvature_per_m * s
        if abs(start.curvature_per_m) < 1e-12:
            xy = origin + s[:, None] * np.array([math.cos(heading), math.sin(heading)])
        else:
            r = 1.0 / start.curvature_per_m
            xy = origin + r * np.column_stack(
                [np.sin(angle) - math.sin(heading), -np.cos(angle) + math.cos(heading)]
            )
        return np.column_stack([xy, np.full(count, d / 2)])


_TOP_KEYS = {
    "object", "box", "materials", "seed", "arms", "model", "wall_thickness_mm", "start", "camera",
    "table", "pybullet", "mujoco", "ur_rtde",
}
_START_KEYS = {"shape", "first_end_mm", "heading_deg", "curvature_per_m", "points_mm", "jitter_mm", "jitter_deg"}
_CAMERA_KEYS = {"width", "height", "horizontal_fov_deg", "position_mm", "noise_mm", "dropout"}
_TABLE_KEYS = {"center_mm", "size_mm", "thickness_mm", "yaw_deg"}


def _check_keys(data: Any, allowed: set[str], where: str) -> dict:
    if not isinstance(data, dict):
        raise ScenarioError(f"{where}: expected a mapping of {', '.join(sorted(allowed))}")
    for key in data:
        if key not in allowed:
            raise ScenarioError(f"{where}: unknown key {key!r}{did_you_mean(str(key), allowed)}")
    return data


def _number(data: dict, key: str, where: str, default: float) -> float:
    value = data.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(f"{where}: {key!r} must be a number, got {value!r}")
    return float(value)


def _pair_mm(data: dict, key: str, where: str, default: tuple | None, size: int = 2) -> tuple | None:
    value = data.get(key)
    if value is None:
        return default
    if not (isinstance(value, list) and len(value) == size and all(isinstance(v, (int, float)) for v in value)):
        raise ScenarioError(f"{where}: {key!r} must be a list of {size} numbers in mm, got {value!r}")
    return tuple(float(v) / 1e3 for v in value)


def scenario_from_mapping(data: Any, where: str = "scenario") -> Scenario:
    """A Scenario from a parsed YAML mapping; every error names ``where`` and the key."""
    data = _check_keys(data, _TOP_KEYS, where)
    materials: dict[str, Material] = dict(MATERIALS)
    for code, entry in _check_keys(data.get("materials", {}), set(data.get("materials", {}) or {}), f"{where}: materials").items():
        materials[str(code)] = material_from_mapping(str(code), entry, f"{where}: materials")
    for key in ("object", "box"):
        if key not in data:
            raise ScenarioError(f"{where}: missing {key!r} (e.g. object: PEF-972, box: 270x207x80)")
    try:
        leo = parse_object(str(data["object"]), materials)
        box = parse_box(str(data["box"]))
    except SpecError as error:
        raise ScenarioError(f"{where}: {error}") from None
    seed = data.get("seed", 0)
    if isinstance(seed, bool) or not isinstance(seed, int):
        raise ScenarioError(f"{where}: 'seed' must be an integer, got {seed!r}")
    arms = data.get("arms", "floating")
    if arms not in ("floating", "ur3"):
        raise ScenarioError(f"{where}: 'arms' is {arms!r}; accepted: floating, ur3")
    model = data.get("model", "rod")
    if model not in ("rod", "softbody"):
        raise ScenarioError(f"{where}: 'model' is {model!r}; accepted: rod, softbody")
    start_data = _check_keys(data.get("start", {}), _START_KEYS, f"{where}: start")
    shape = start_data.get("shape", "straight")
    if shape not in ("straight", "arc", "points"):
        raise ScenarioError(f"{where}: start: 'shape' is {shape!r}; accepted: straight, arc, points")
    points = start_data.get("points_mm", [])
    if shape == "points" and not (isinstance(points, list) and len(points) >= 2):
        raise ScenarioError(f"{where}: start: shape 'points' needs 'points_mm', a list of at least two [x, y]")
    start = StartSpec(
        shape=shape,
        first_end_m=_pair_mm(start_data, "first_end_mm", f"{where}: start", None),
        heading_rad=math.radians(_number(start_data, "heading_deg", f"{where}: start", 180.0)),
        curvature_per_m=_number(start_data, "curvature_per_m", f"{where}: start", 0.0),
        points_m=tuple(_pair_mm({"p": p}, "p", f"{where}: start: points_mm", None) for p in points),
        jitter_m=_number(start_data, "jitter_mm", f"{where}: start", 10.0) / 1e3,
        jitter_rad=math.radians(_number(start_data, "jitter_deg", f"{where}: start", math.degrees(0.03))),
    )
    camera_data = _check_keys(data.get("camera", {}), _CAMERA_KEYS, f"{where}: camera")
    default_camera = CameraSpec()
    camera = CameraSpec(
        width=int(_number(camera_data, "width", f"{where}: camera", default_camera.width)),
        height=int(_number(camera_data, "height", f"{where}: camera", default_camera.height)),
        horizontal_fov_deg=_number(camera_data, "horizontal_fov_deg", f"{where}: camera", default_camera.horizontal_fov_deg),
        position_m=_pair_mm(camera_data, "position_mm", f"{where}: camera", default_camera.position_m, 3),
        noise_m=_number(camera_data, "noise_mm", f"{where}: camera", default_camera.noise_m * 1e3) / 1e3,
        dropout=_number(camera_data, "dropout", f"{where}: camera", default_camera.dropout),
    )
    table_data = _check_keys(data.get("table", {}), _TABLE_KEYS, f"{where}: table")
    default_table = TableSpec()
    table = TableSpec(
        center_xy_m=_pair_mm(table_data, "center_mm", f"{where}: table", default_table.center_xy_m),
        size_xy_m=_pair_mm(table_data, "size_mm", f"{where}: table", default_table.size_xy_m),
        thickness_m=_number(table_data, "thickness_mm", f"{where}: table", default_table.thickness_m * 1e3) / 1e3,
        yaw_rad=math.radians(_number(table_data, "yaw_deg", f"{where}: table", 0.0)),
    )
    engine = {}
    for name in ("pybullet", "mujoco", "ur_rtde"):
        if name in data:
            engine[name] = _check_keys(data[name], set(data[name] or {}), f"{where}: {name}")
    return Scenario(
        leo=leo,
        box=box,
        seed=seed,
        arm_model=arms,
        object_model=model,
        wall_thickness_m=_number(data, "wall_thickness_mm", where, WALL_THICKNESS_M * 1e3) / 1e3,
        table=table,
        camera=camera,
        start=start,
        engine=engine,
        materials=materials,
    )


def load_scenario(path: str | Path) -> Scenario:
    """Read a scenario YAML file (``yaml.safe_load``); errors name the file and the key."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ScenarioError(f"{path}: no such scenario file") from None
    except (OSError, UnicodeDecodeError) as error:
        raise ScenarioError(f"{path}: cannot read the scenario file ({error})") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise ScenarioError(f"{path}: not valid YAML ({error})".replace("\n", " ")) from None
    return scenario_from_mapping(data, str(path))


def with_seed(scenario: Scenario, seed: int) -> Scenario:
    """The same cell with another seed (another start jitter, another camera noise)."""
    return replace(scenario, seed=seed)
