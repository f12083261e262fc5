"""Benchmark: how faithful and how fast the simulated LEO is, per engine and object model.

Printed, for each engine and model:

- statics: the tip droop of a horizontal cantilever of free length CANTILEVER_M for each of the
  four catalog materials, as a ratio to the small-droop formula w·L⁴/(8·E·I) and to the
  elastica solved with scipy's solve_bvp (leobt.backends.sim.elastica). The small-droop ratio
  drifts from 1 wherever the droop is large (PUF, SCF, NL at 0.6 m): the elastica is the
  reference; the target is within 10 % of it.
- the real-time factor (simulated s per wall s) of a scripted U-fold of FOLD_OBJECT into
  FOLD_BOX: grasp, lift, drag, lower, press, release, through the Backend protocol only, with
  leobt.motion trajectories and the true centre line to find the grasp points; the share of
  the centre line that ended inside the box and any fault are printed too. The rod is folded
  by floating grippers and by grippers on UR3 arms. Target (rod, floating): >= 2.
- milliseconds per camera frame (capture(): render, noise, dropout), median of CAMERA_FRAMES.
  Target: <= 50 ms at 640 x 480.

Engines plug in through ENGINES: a name for the backend registry and, per object model, the
function that runs the cantilever (MuJoCo adds its entry there).

Run: ``python bench/fidelity.py [--engine NAME] [--model rod|softbody]``
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from leobt.arms import Arm
from leobt.backends.base import Backend, CommandState
from leobt.backends.registry import create_backend
from leobt.backends.sim.elastica import elastica_droop_m, small_droop_m
from leobt.catalog import LEO, parse_box, parse_object
from leobt.geometry.pose import gripper_yaw
from leobt.motion import through_waypoints
from leobt.scenario import Scenario

CANTILEVER_M = 0.6
FOLD_OBJECT = "PEF-600"
FOLD_BOX = "314x232x80"
CAMERA_FRAMES = 10
JAW_CLEARANCE = 0.75
"""How far from a wall (in object widths d_O, plus 2 cm) the script puts the object, so the
open jaws of a parallel gripper across it stay clear of the wall."""


def _pybullet_cantilever(model: str) -> Callable[[LEO], float]:
    def droop(leo: LEO) -> float:
        from leobt.backends.pybullet import cantilever

        return getattr(cantilever, f"{model}_cantilever")(leo).droop_m

    return droop


def _mujoco_cantilever(leo: LEO) -> float:
    from leobt.backends.mujoco.cantilever import cantilever

    return cantilever(leo).droop_m


@dataclass(frozen=True)
class Engine:
    """A backend name in the registry and, per object model, its cantilever droop function."""

    backend: str
    cantilever: dict[str, Callable[[LEO], float]]


ENGINES: dict[str, Engine] = {
    "pybullet": Engine("pybullet", {model: _pybullet_cantilever(model) for model in ("rod", "softbody")}),
    "mujoco": Engine("mujoco", {"rod": _mujoco_cantilever}),
}


class FoldFailed(Exception):
    """A step of the scripted fold did not succeed."""


@dataclass(frozen=True)
class FoldReport:
    simulated_s: float
    wall_s: float
    inside_share: float
    problem: str

    @property
    def real_time_factor(self) -> float:
        return self.simulated_s / self.wall_s


def _run(backend: Backend, arm: Arm, what: str) -> None:
    while backend.command_status(arm).state is CommandState.RUNNING:
        backend.step()
    status = backend.command_status(arm)
    if status.state is CommandState.FAILED:
        raise FoldFailed(f"{what}: {status.reason}")


def _move(backend: Backend, arm: Arm, waypoints: list, what: str) -> None:
    path = np.vstack([backend.pose(arm).as_array(), np.asarray(waypoints, dtype=float)])
    backend.start_motion(arm, through_waypoints(path, backend.motion_limits))
    _run(backend, arm, what)


def _point_at(backend: Backend, s: float) -> tuple[np.ndarray, float]:
    """The centre-line point at arc length s from the first end, and the gripper yaw there."""
    line = backend.true_centreline()
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))])
    point = np.array([np.interp(s, along, line[:, axis]) for axis in range(3)])
    k = int(np.clip(np.searchsorted(along, s), 1, len(line) - 1))
    return point, gripper_yaw(line[k, :2] - line[k - 1, :2])


def _carry(backend: Backend, arm: Arm, s: float, route: list, up: float, what: str, release: bool = True) -> None:
    """Grasp the object at arc length s, lift it, carry it along ``route`` (x, y, z, θ), lower it."""
    point, yaw = _point_at(backend, s)
    here = backend.pose(arm).as_array()
    _move(backend, arm, [[here[0], here[1], up, here[3]], [point[0], point[1], up, yaw],
                         [point[0], point[1], point[2], yaw]], f"{what}: approach")
    backend.start_gripper(arm, close=True)
    _run(backend, arm, f"{what}: close")
    if not backend.holding(arm):
        raise FoldFailed(f"{what}: the {arm.value} gripper closed on nothing")
    _move(backend, arm, [[point[0], point[1], up, yaw], *route], f"{what}: carry")
    if release:
        backend.start_gripper(arm, close=False)
        _run(backend, arm, f"{what}: open")
        here = backend.pose(arm).as_array()
        _move(backend, arm, [[here[0], here[1], up, here[3]]], f"{what}: leave")


def scripted_fold(backend: Backend, scenario: Scenario) -> FoldReport:
    """A U-fold into the box along its −y wall, round its −x end and back along its +y wall."""
    box, radius = scenario.box, scenario.leo.width_m / 2
    margin = JAW_CLEARANCE * scenario.leo.width_m + 0.02
    hl, low, high = box.length_m / 2, -box.width_m / 2 + margin, box.width_m / 2 - margin
    up, down = box.height_m + 0.08, radius + 0.004
    started, t0, problem = time.perf_counter(), backend.time(), ""
    try:
        # The first end into the box's +x, −y corner, held 60 mm from the end.
        end_x = hl - radius - 0.01 - 0.06
        _carry(backend, Arm.RIGHT, 0.06, [[end_x, low, up, 0.0], [end_x, low, down, 0.0]], up, "first end")
        # The next part along the −y wall, held there.
        _carry(backend, Arm.LEFT, 0.30, [[-hl + margin, low, up, 0.0], [-hl + margin, low, down, 0.0]], up, "along −y",
               release=False)
        # Fix: the right gripper, closed on nothing, presses the rod in the box's middle.
        backend.start_gripper(Arm.RIGHT, close=True)
        _run(backend, Arm.RIGHT, "presser closes")
        _move(backend, Arm.RIGHT, [[0.0, low, up, 0.0], [0.0, low, 2 * radius, 0.0]], "press")
        backend.start_gripper(Arm.LEFT, close=False)
        _run(backend, Arm.LEFT, "release along −y")
        here = backend.pose(Arm.LEFT).as_array()
        _move(backend, Arm.LEFT, [[here[0], here[1], up, here[3]]], "leave −y")
        # The rest round the −x end and along the +y wall.
        length = scenario.leo.length_m
        _carry(backend, Arm.LEFT, length - 0.05,
               [[-hl + margin, 0.0, up, math.pi / 2], [-hl + 2 * margin, high, up, 0.0], [0.02, high, up, 0.0],
                [0.02, high, down, 0.0]], up, "round the −x end")
        here = backend.pose(Arm.RIGHT).as_array()
        _move(backend, Arm.RIGHT, [[here[0], here[1], up, here[3]]], "presser leaves")
        for _ in range(round(1.0 / backend.control_period_s)):
            backend.step()
    except FoldFailed as failure:
        problem = str(failure)
    wall = time.perf_counter() - started
    line = backend.true_centreline()
    inside = (np.abs(line[:, 0]) < hl) & (np.abs(line[:, 1]) < box.width_m / 2) & (line[:, 2] < box.height_m)
    fault = backend.fault()
    return FoldReport(backend.time() - t0, wall, float(np.mean(inside)), str(fault) if fault else problem)


def fold_scenario(model: str, arms: str = "floating") -> Scenario:
    return Scenario(leo=parse_object(FOLD_OBJECT), box=parse_box(FOLD_BOX), object_model=model, arm_model=arms)


def camera_ms(engine: Engine) -> float:
    backend = create_backend(engine.backend, fold_scenario("rod"))
    try:
        backend.capture()
        times = []
        for _ in range(CAMERA_FRAMES):
            started = time.perf_counter()
            backend.capture()
            times.append(time.perf_counter() - started)
        return statistics.median(times) * 1e3
    finally:
        backend.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--engine", choices=sorted(ENGINES), action="append")
    parser.add_argument("--model", choices=("rod", "softbody"), action="append")
    args = parser.parse_args()
    for name in args.engine or sorted(ENGINES):
        engine = ENGINES[name]
        print(f"== {name}")
        for model in args.model or sorted(engine.cantilever, key=lambda m: m != "rod"):
            print(f"-- model {model}: cantilever of {CANTILEVER_M * 1e3:.0f} mm, droop ratio to theory")
            print(f"   {'material':<9}{'droop mm':>10}{'/small':>9}{'/elastica':>10}")
            for code in ("PEF", "PUF", "SCF", "NL"):
                leo = parse_object(f"{code}-{CANTILEVER_M * 1e3:.0f}")
                droop = engine.cantilever[model](leo)
                print(f"   {code:<9}{droop * 1e3:>10.1f}{droop / small_droop_m(leo, CANTILEVER_M):>9.3f}"
                      f"{droop / elastica_droop_m(leo, CANTILEVER_M):>10.3f}")
            for arms in ("floating", "ur3") if model == "rod" else ("floating",):
                backend = create_backend(engine.backend, fold_scenario(model, arms))
                try:
                    report = scripted_fold(backend, fold_scenario(model, arms))
                finally:
                    backend.close()
                print(f"   fold {FOLD_OBJECT} into {FOLD_BOX}, {arms} arms: {report.simulated_s:.1f} s simulated "
                      f"in {report.wall_s:.1f} s, RTF {report.real_time_factor:.2f}, {report.inside_share:.0%} of "
                      f"the centre line in the box{'; ' + report.problem if report.problem else ''}")
        print(f"-- camera: {camera_ms(engine):.1f} ms per 640 x 480 frame")


if __name__ == "__main__":
    main()
