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
- the packed Spiral at rest: each of REST_OBJECTS laid exactly on its template in REST_BOX
  and let go (leobt.backends.sim.template_rest), per contact model of the engine: at each of
  REST_AT_S, how far its centre line is from the template (mean, largest), how high it rose,
  how far it left the box. The paper's packed rods lie on their templates; a rod that does not
  rest there cannot be packed in that simulator. A material that relaxes (PEF and PUF, their
  catalog relaxing_fraction) is laid there linear-elastic too, to show what the relaxation does.
- the rod laid on its template, as the camera sees it: each of REST_OBJECTS in REST_BOX cut
  into each of LAID_SEGMENTS, LAID_S after it is laid: the similarity μ of its observed points
  to the template (the paper's table; e* if it lay exactly there), its centre line's mean
  distance from the template, and how high it rose. Segments much longer than the tightest
  turn's radius are chords that cut into the next turn: the rod cannot lie there at all.
- milliseconds per camera frame (capture(): render, noise, dropout), median of CAMERA_FRAMES.
  Target: <= 50 ms at 640 x 480.

Then the rod model's figures of every engine that ran, side by side in one table (droop to
the elastica, the folds' real-time factors and share in the box, camera ms per frame): the
engines' ratios measured in the same run.

Engines plug in through ENGINES: a name for the backend registry, per object model the
function that runs the cantilever, and the rod contact models to compare at rest.

Run: ``python bench/fidelity.py [--engine NAME ...] [--model rod|softbody]`` (every engine by default)
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from leobt.arms import Arm
from leobt.backends.base import Backend, CommandState
from leobt.backends.registry import create_backend
from leobt.backends.sim.elastica import elastica_droop_m, small_droop_m
from leobt.backends.sim.template_rest import measure_on_template, rest_on_template, template_scenario
from leobt.catalog import LEO, parse_box, parse_object
from leobt.geometry.pose import gripper_yaw
from leobt.geometry.shape_difference import ideal_shape_difference, similarity
from leobt.geometry.template import spiral_template
from leobt.motion import through_waypoints
from leobt.perception.pipeline import perceive
from leobt.scenario import CameraSpec, Scenario

CANTILEVER_M = 0.6
FOLD_OBJECT = "PEF-600"
FOLD_BOX = "314x232x80"
CAMERA_FRAMES = 10
REST_OBJECTS = ("PEF-972", "PUF-972", "SCF-972")
REST_BOX = "270x207x80"
REST_AT_S = (3.0, 10.0, 30.0, 60.0)
LAID_SEGMENTS = (20, 30)
LAID_S = 0.02
ARM_BASE_Y_M = 0.10
"""The fold's arm bases on the box's +y side: a rod laid straight along −y, as the first
carry lays it, reaches past the −x wall to where the default placement puts the left base."""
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
    """A backend name in the registry, per object model its cantilever droop function, and
    its rod contact models by name (the engine options that select them)."""

    backend: str
    cantilever: dict[str, Callable[[LEO], float]]
    contacts: dict[str, dict[str, object]]


ENGINES: dict[str, Engine] = {
    "pybullet": Engine("pybullet", {model: _pybullet_cantilever(model) for model in ("rod", "softbody")},
                       {"capsules": {}}),
    "mujoco": Engine("mujoco", {"rod": _mujoco_cantilever},
                     {"box contact": {"rod_contact": "box"}, "round contact": {"rod_contact": "round"}}),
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
    """The centre-line point at arc length s from the first end, and the heading of s there."""
    line = backend.true_centreline()
    along = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(line, axis=0), axis=1))])
    point = np.array([np.interp(s, along, line[:, axis]) for axis in range(3)])
    k = int(np.clip(np.searchsorted(along, s), 1, len(line) - 1))
    tangent = line[k, :2] - line[k - 1, :2]
    return point, math.atan2(tangent[1], tangent[0])


@dataclass(frozen=True)
class UPath:
    """The U the fold lays the object along, by arc length s from its first end: a leg along
    the box's −y side from the +x end, a half circle round the −x end, a leg back along +y."""

    first_end_x: float
    centre_x: float
    radius: float

    @property
    def turn_start_s(self) -> float:
        return self.first_end_x - self.centre_x

    @property
    def turn_end_s(self) -> float:
        return self.turn_start_s + math.pi * self.radius

    def at(self, s: float) -> tuple[float, float, float]:
        """(x, y, heading of increasing s) at arc length s."""
        if s <= self.turn_start_s:
            return self.first_end_x - s, -self.radius, math.pi
        if s >= self.turn_end_s:
            return self.centre_x + s - self.turn_end_s, self.radius, 0.0
        phi = -math.pi / 2 - (s - self.turn_start_s) / self.radius
        return self.centre_x + self.radius * math.cos(phi), self.radius * math.sin(phi), phi - math.pi / 2


def _grasp(backend: Backend, arm: Arm, s: float, up: float, what: str) -> float:
    """Approach the object at arc length s from above and close on it; the heading of s there."""
    point, heading = _point_at(backend, s)
    yaw = gripper_yaw(np.array([math.cos(heading), math.sin(heading)]))
    here = backend.pose(arm).as_array()
    _move(backend, arm, [[here[0], here[1], up, here[3]], [point[0], point[1], up, yaw],
                         [point[0], point[1], point[2], yaw]], f"{what}: approach")
    backend.start_gripper(arm, close=True)
    _run(backend, arm, f"{what}: close")
    if not backend.holding(arm):
        raise FoldFailed(f"{what}: the {arm.value} gripper closed on nothing")
    return heading


def _lay(backend: Backend, arm: Arm, s: float, path: UPath, via: list[float], up: float, down: float,
         what: str, lift: bool = True, before_lowering: Callable[[], None] | None = None) -> None:
    """Grasp arc length s, carry it (lifted to ``up``, or at the height it was grasped) over the
    path points ``via`` to its own place on the path, lower it there and keep holding; the yaw
    turns the object's tangent with the path. A part already in the box is not lifted: that
    would lever the rest of a stiff rod, lying over a wall, into the wall."""
    heading = _grasp(backend, arm, s, up, what)
    yaw0 = backend.pose(arm).theta
    targets = [path.at(v) for v in (*via, s)]
    turns = np.unwrap([heading, *(t[2] for t in targets)]) - heading
    here = backend.pose(arm).as_array()
    height = up if lift else here[2]
    route = [[here[0], here[1], height, yaw0]]
    route += [[x, y, height, yaw0 + turn] for (x, y, _), turn in zip(targets, turns[1:])]
    _move(backend, arm, route, f"{what}: carry")
    if before_lowering is not None:
        before_lowering()
    here = backend.pose(arm).as_array()
    _move(backend, arm, [[here[0], here[1], down, here[3]]], f"{what}: lower")


def _release(backend: Backend, arm: Arm, up: float, what: str) -> None:
    backend.start_gripper(arm, close=False)
    _run(backend, arm, f"{what}: open")
    here = backend.pose(arm).as_array()
    _move(backend, arm, [[here[0], here[1], up, here[3]]], f"{what}: leave")


def scripted_fold(backend: Backend, scenario: Scenario) -> FoldReport:
    """A U-fold into the box along its −y wall, round its −x end and back along its +y wall.

    The arms take turns, one holding the object where it was laid while the other lays the
    next part at its own arc length along the U (so no part is pushed along the rod): the
    first end into the +x, −y corner, the start of the turn, the end of the turn (carried
    round the −x end), the far end along +y; then one gripper presses the turn, the other
    still holds the far end, and the rod settles for a second.
    """
    box, radius = scenario.box, scenario.leo.width_m / 2
    margin = JAW_CLEARANCE * scenario.leo.width_m + 0.02
    hl = box.length_m / 2
    bend = box.width_m / 2 - margin - 0.01  # the legs 1 cm farther from the walls than a grasp needs
    path = UPath(first_end_x=hl - 0.01, centre_x=-hl + radius + 0.01 + bend, radius=bend)
    up, down = box.height_m + 0.08, radius + 0.004
    length = scenario.leo.length_m
    started, t0, problem = time.perf_counter(), backend.time(), ""
    try:
        _lay(backend, Arm.RIGHT, 0.06, path, [], up, down, "first end")
        _lay(backend, Arm.LEFT, path.turn_start_s, path, [], up, down, "turn start", lift=False)
        _release(backend, Arm.RIGHT, up, "first end")
        middle = 0.03  # beside the first end: a hold farther along is dragged by the turn
        _lay(backend, Arm.RIGHT, middle, path, [], up, down, "−y leg", lift=False)
        _release(backend, Arm.LEFT, up, "turn start")
        _lay(backend, Arm.LEFT, path.turn_end_s, path, [(path.turn_start_s + path.turn_end_s) / 2], up, down,
             "round the −x end")
        _release(backend, Arm.RIGHT, up, "−y leg")
        # The far end, grasped where the turn's hold left it (tilted up), is lowered only once
        # that hold is released, so the +y leg is not bent against it.
        _lay(backend, Arm.RIGHT, length - 0.06, path, [], up, down, "far end",
             before_lowering=lambda: _release(backend, Arm.LEFT, up, "turn end"))
        # Fix: the left gripper, closed on nothing, presses the turn while the right one holds
        # the far end: released, a PEF U this tight (bent to ~70 mm radius, a moment of ~1.5 N·m
        # against its 0.1 N weight) springs up out of the box, so the fold ends held, as the
        # paper's cycle does until its next grasp.
        apex_x, apex_y, _ = path.at((path.turn_start_s + path.turn_end_s) / 2)
        backend.start_gripper(Arm.LEFT, close=True)
        _run(backend, Arm.LEFT, "presser closes")
        _move(backend, Arm.LEFT, [[apex_x, apex_y, up, 0.0], [apex_x, apex_y, 2 * radius, 0.0]],
              "press the turn")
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
    """The fold's cell: the arms stand at the box's ends on its +y side, clear of the object,
    which starts along the −y side and is swung into the box as a whole by the first carry."""
    leo, box = parse_object(FOLD_OBJECT), parse_box(FOLD_BOX)
    default = Scenario(leo=leo, box=box)
    placed = tuple(replace(spec, base_m=(spec.base_m[0], ARM_BASE_Y_M, spec.base_m[2])) for spec in default.arm_specs())
    return Scenario(leo=leo, box=box, object_model=model, arm_model=arms, arms=placed)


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


def _rest_variants(name: str) -> list[tuple[str, LEO]]:
    """The catalog object and, when its material relaxes, the same object linear-elastic."""
    leo = parse_object(name)
    if not leo.material.relaxes:
        return [(name, leo)]
    elastic = replace(leo, material=replace(leo.material, relaxing_fraction=0.0))
    return [(f"{name} f={leo.material.relaxing_fraction:g}", leo), (f"{name} f=0", elastic)]


def print_rest(engine: Engine) -> None:
    """The packed Spiral at rest, per contact model and object (a relaxing material also
    linear-elastic), at each of REST_AT_S."""
    box = parse_box(REST_BOX)
    print(f"-- packed Spiral at rest: laid on the template in {REST_BOX} and let go (mm)")
    print(f"   {'contact':<15}{'object':<15}{'t s':>5}{'mean':>8}{'max':>8}{'z max':>8}{'outside':>9}")
    for label, options in engine.contacts.items():
        for name in REST_OBJECTS:
            for variant, leo in _rest_variants(name):
                for seconds, rest in zip(REST_AT_S, rest_on_template(engine.backend, leo, box, REST_AT_S, options)):
                    fault = f"  stopped at {rest.simulated_s:.1f} s: {rest.fault}" if rest.fault else ""
                    print(f"   {label:<15}{variant:<15}{seconds:>5.0f}{rest.mean_m * 1e3:>8.1f}{rest.max_m * 1e3:>8.1f}"
                          f"{rest.top_m * 1e3:>8.1f}{rest.outside_m * 1e3:>9.1f}{fault}")
                    if rest.fault:
                        break


def print_laid(engine: Engine) -> None:
    """Each of REST_OBJECTS laid on its template in REST_BOX, cut into each of LAID_SEGMENTS:
    how the camera sees it LAID_S later (similarity μ) and where its centre line lies."""
    box = parse_box(REST_BOX)
    print(f"-- laid on the template in {REST_BOX}, seen {LAID_S:g} s later (mm; mu = e* if it lay there)")
    print(f"   {'object':<10}{'segments':>9}{'mu':>8}{'e*':>7}{'line mean':>11}{'z max':>8}")
    for name in REST_OBJECTS:
        leo = parse_object(name)
        template = spiral_template(box, leo)
        for segments in LAID_SEGMENTS:
            backend = create_backend(engine.backend, template_scenario(leo, box, engine.backend, {"segments": segments}))
            try:
                while backend.time() < LAID_S and backend.fault() is None:
                    backend.step()
                seen = similarity(perceive(backend.capture(), box).inside_points, template.points)
                rest = measure_on_template(backend.true_centreline(), template.points, box, backend.time(), backend.fault())
            finally:
                backend.close()
            print(f"   {name:<10}{segments:>9}{seen.mean * 1e3:>8.1f}{ideal_shape_difference(leo.section) * 1e3:>7.1f}"
                  f"{rest.mean_m * 1e3:>11.1f}{rest.top_m * 1e3:>8.1f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--engine", choices=sorted(ENGINES), action="append")
    parser.add_argument("--model", choices=("rod", "softbody"), action="append")
    args = parser.parse_args()
    engines = args.engine or sorted(ENGINES)
    side_by_side: dict[str, dict[str, str]] = {}  # row -> engine -> the figure, for the rod model
    for name in engines:
        engine = ENGINES[name]
        print(f"== {name}")
        for model in args.model or sorted(engine.cantilever, key=lambda m: m != "rod"):
            row = side_by_side if model == "rod" else {}
            print(f"-- model {model}: cantilever of {CANTILEVER_M * 1e3:.0f} mm, droop ratio to theory")
            print(f"   {'material':<9}{'droop mm':>10}{'/small':>9}{'/elastica':>10}")
            for code in ("PEF", "PUF", "SCF", "NL"):
                leo = parse_object(f"{code}-{CANTILEVER_M * 1e3:.0f}")
                droop = engine.cantilever[model](leo)
                to_elastica = droop / elastica_droop_m(leo, CANTILEVER_M)
                print(f"   {code:<9}{droop * 1e3:>10.1f}{droop / small_droop_m(leo, CANTILEVER_M):>9.3f}{to_elastica:>10.3f}")
                row.setdefault(f"{code} droop / elastica", {})[name] = f"{to_elastica:.3f}"
            for arms in ("floating", "ur3") if model == "rod" else ("floating",):
                backend = create_backend(engine.backend, fold_scenario(model, arms))
                try:
                    report = scripted_fold(backend, fold_scenario(model, arms))
                finally:
                    backend.close()
                print(f"   fold {FOLD_OBJECT} into {FOLD_BOX}, {arms} arms: {report.simulated_s:.1f} s simulated "
                      f"in {report.wall_s:.1f} s, RTF {report.real_time_factor:.2f}, {report.inside_share:.0%} of "
                      f"the centre line in the box{'; ' + report.problem if report.problem else ''}")
                row.setdefault(f"fold RTF, {arms} arms", {})[name] = f"{report.real_time_factor:.2f}"
                row.setdefault(f"fold in the box, {arms} arms", {})[name] = f"{report.inside_share:.0%}"
        print_rest(engine)
        print_laid(engine)
        camera = CameraSpec()
        milliseconds = camera_ms(engine)
        print(f"-- camera: {milliseconds:.1f} ms per {camera.width} x {camera.height} frame")
        side_by_side.setdefault(f"camera ms per {camera.width} x {camera.height} frame", {})[name] = f"{milliseconds:.1f}"
    print_side_by_side(side_by_side, engines)


def print_side_by_side(rows: dict[str, dict[str, str]], engines: list[str]) -> None:
    """The rod model's figures of every engine that ran, one column each (issue: both engines
    side by side), measured in this run."""
    if not rows:
        return
    print("-- side by side, model rod")
    width = max(len(label) for label in rows) + 2
    print("   " + "".ljust(width) + "".join(f"{name:>12}" for name in engines))
    for label, figures in rows.items():
        print("   " + label.ljust(width) + "".join(f"{figures.get(name, '—'):>12}" for name in engines))


if __name__ == "__main__":
    main()
