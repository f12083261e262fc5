"""The hybrid geometric model's steps: the offline template P*, and each cycle's observation.

Observe is the paper's visual feedback at the beginning of every loop: a top-view frame, P
and P^O from perception, the hybrid model with the template (the split s, the
correspondences, the shape difference e), and e appended to the history (the paper computes
e only then: arms moving occlude the view). ObjectAtRest checks, before an observation, that
the object has stopped moving: a stiff tail that creeps or falls after the release would
otherwise be grasped where it was seen, not where it is.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, ClassVar

import numpy as np
from py_trees.common import Access, Status
from scipy.spatial import cKDTree

from leobt.behaviors.base import Leaf
from leobt.errors import LeobtError
from leobt.geometry.correspondence import cumulative_length, point_at_length_to_end
from leobt.geometry.template import spiral_template

if TYPE_CHECKING:
    from leobt.perception.config import PerceptionConfig
    from leobt.perception.pipeline import Perception


class BuildTemplate(Leaf):
    """P*: the Spiral for the scenario's object and box, written to /template."""

    KEYS: ClassVar[Mapping[str, Access]] = {"/template": Access.WRITE, "/perception": Access.READ}

    def __init__(
        self, *, name: str, points: int, use_perceived_length: bool, remap: Mapping[str, str] | None = None
    ) -> None:
        super().__init__(name=name, remap=remap)
        self.points = points
        self.use_perceived_length = use_perceived_length

    def update(self) -> Status:
        assert self.context is not None
        scenario = self.context.scenario
        try:
            length = self.read("/perception").length_m if self.use_perceived_length else None
            template = spiral_template(scenario.box, scenario.leo, self.points, length)
        except LeobtError as error:
            return self.fail(str(error))
        self.write("/template", template)
        return self.succeed(
            f"Spiral of {template.length_m * 1e3:.0f} mm in {template.count} points "
            f"(capacity {template.capacity_m * 1e3:.0f} mm)"
        )


class Observe(Leaf):
    """Capture → perceive → /perception → the hybrid model /model, and its e appended to
    /history (or, with ``history="replace"``, in place of the last entry: the same cycle seen
    again after the object moved)."""

    KEYS: ClassVar[Mapping[str, Access]] = {
        "/template": Access.READ,
        "/perception": Access.WRITE,
        "/model": Access.WRITE,
        "/history": Access.WRITE,
    }

    def __init__(self, *, name: str, history: str = "append", remap: Mapping[str, str] | None = None) -> None:
        super().__init__(name=name, remap=remap)
        self.replace_last = history == "replace"

    def update(self) -> Status:
        # Imported here: perception loads scipy's spatial and graph modules, which loading or
        # drawing a tree never needs.
        from leobt.perception.config import PerceptionConfig
        from leobt.perception.hybrid_model import HybridModel
        from leobt.perception.pipeline import perceive

        assert self.context is not None
        config = self.context.perception_config or PerceptionConfig()
        try:
            template = self.read("/template")
            frame = self.context.backend.capture()
        except LeobtError as error:
            return self.fail(str(error))
        perception = perceive(frame, self.context.backend.box, config)
        if not perception.ok:
            return self.fail(f"perception: {perception.reason}")
        model = HybridModel.build(perception, template)
        difference = model.difference
        history = list(self.read_optional("/history", []))
        if self.replace_last and history:
            history.pop()
        history.append(difference)
        self.write("/perception", perception)
        self.write("/model", model)
        self.write("/history", history)
        message = (
            f"{perception.outside_length_m * 1e3:.0f} mm outside ({perception.method or 'none'}), s = {model.s}/{template.count}, "
            f"e = {difference.e * 1e3:.1f} mm (e_in {difference.e_in * 1e3:.1f}, e_out {difference.e_out * 1e3:.1f})"
        )
        self.context.emit(self.name, message)
        return self.succeed(message)


class ObjectAtRest(Leaf):
    """SUCCESS when two frames ``interval_s`` apart (backend clock) see P^O within
    ``tolerance_m`` (``skeleton_shift``: the median distance between the two centre lines,
    both ways); FAILURE naming the shift when the object moved, RUNNING while it waits for the
    second frame.

    When both frames see only a short part outside (a stub, or a skeleton shorter than a stub's
    reach), its skeleton is the noisiest thing perception gives: the axis of a sliver wider than
    it is long, cut by the geodesic graph, swings from frame to frame (a still PUF-700 end on
    the rim of 300x220x80 read 4-17 mm every 0.5 s on MuJoCo, its true centre line still within
    1 mm; sliced along the rod around it as a stub, 1.9 mm on two synthetic frames). Such a part is also
    at rest when the centroid of its points moved by at most half the tolerance: 0.1-0.9 mm
    there, 1.1 mm for a PEF-972 stub still creeping up over the −x rim. On synthetic frames of a
    still sliver 10 mm out along a rim the skeleton read 3-7.7 mm between noise seeds and the
    centroid 0.2-4 mm (22 of 32 pairs at most 1.5 mm); moved 3-5 mm outwards, 2.2-6.7 mm.
    """

    def __init__(self, *, name: str, interval_s: float, tolerance_m: float, remap: Mapping[str, str] | None = None) -> None:
        super().__init__(name=name, remap=remap)
        self.interval_s = interval_s
        self.tolerance_m = tolerance_m
        self.first: Perception | None = None
        self.first_time_s = 0.0

    def initialise(self) -> None:
        self.first = None

    def look(self) -> Perception:
        """Perception of a frame captured now (a LeobtError when it sees no object)."""
        from leobt.perception.pipeline import perceive

        assert self.context is not None
        perception = perceive(self.context.backend.capture(), self.context.backend.box, self._config())
        if not perception.ok:
            raise LeobtError(f"perception: {perception.reason}")
        return perception

    def _config(self) -> PerceptionConfig:
        from leobt.perception.config import PerceptionConfig

        assert self.context is not None
        return self.context.perception_config or PerceptionConfig()

    def update(self) -> Status:
        assert self.context is not None
        clock = self.context.backend.time
        try:
            if self.first is None:
                self.first, self.first_time_s = self.look(), clock()
                return Status.RUNNING
            if clock() < self.first_time_s + self.interval_s - 1e-9:
                return Status.RUNNING
            second = self.look()
        except LeobtError as error:
            return self.fail(str(error))
        elapsed = clock() - self.first_time_s
        shift = skeleton_shift(np.asarray(self.first.skeleton, dtype=float), np.asarray(second.skeleton, dtype=float))
        if shift <= self.tolerance_m:
            return self.succeed(f"object at rest: P^O moved {shift * 1e3:.1f} mm in {elapsed:.2f} s")
        moved = short_part_shift(self.first, second, self._config().stub_max_m)
        if moved is not None and moved <= self.tolerance_m / 2:
            return self.succeed(f"object at rest: the short part outside moved {moved * 1e3:.1f} mm in {elapsed:.2f} s "
                                f"(its skeleton {shift * 1e3:.1f} mm)")
        return self.fail(f"object moving: P^O moved {shift * 1e3:.1f} mm in {elapsed:.2f} s")


def short_part_shift(first: Perception, second: Perception, stub_max_m: float) -> float | None:
    """How far the centroid of the points outside the box moved between two looks that both see
    only a short part outside (a stub, or less than ``stub_max_m`` of skeleton); None otherwise."""

    def short(perception: Perception) -> bool:
        return len(perception.outside_points) > 0 and (
            perception.method == "stub" or perception.outside_length_m < stub_max_m
        )

    if not (short(first) and short(second)):
        return None
    return float(np.linalg.norm(first.outside_points.mean(axis=0) - second.outside_points.mean(axis=0)))


def skeleton_shift(first: np.ndarray, second: np.ndarray, step_m: float = 0.001) -> float:
    """How far the object moved between two skeletons: the median distance from each one's
    centre line (sampled every ``step_m``, so the skeletons' own spacing does not count) to the
    other's, the larger of the two; an empty skeleton (nothing outside) has not moved from
    another empty one. The median, not the mean: where a skeleton ends is the noisiest thing
    perception gives (a 40 mm stub's ends moved 6-21 mm between frames of a rod whose true
    centre line moved 0.3-0.5 mm on average, and the mean read 3.4-9.1 mm)."""
    if len(first) < 2 or len(second) < 2:
        return 0.0 if len(first) == len(second) else float("inf")

    def dense(skeleton: np.ndarray) -> np.ndarray:
        length = float(cumulative_length(skeleton)[-1])
        return point_at_length_to_end(skeleton, np.linspace(0.0, length, max(int(length / step_m), 2)))

    first_line, second_line = dense(first), dense(second)
    one_way = np.median(cKDTree(second_line).query(first_line)[0])
    other_way = np.median(cKDTree(first_line).query(second_line)[0])
    return float(max(one_way, other_way))
