"""The hybrid geometric model's steps: the offline template P*, and each cycle's observation.

Observe is the paper's visual feedback at the beginning of every loop: a top-view frame, P
and P^O from perception, the hybrid model with the template (the split s, the
correspondences, the shape difference e), and e appended to the history (the paper computes
e only then: arms moving occlude the view).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import ClassVar

from py_trees.common import Access, Status

from leobt.behaviors.base import Leaf
from leobt.errors import LeobtError
from leobt.geometry.template import spiral_template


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
    """Capture → perceive → /perception → the hybrid model /model, and its e appended to /history."""

    KEYS: ClassVar[Mapping[str, Access]] = {
        "/template": Access.READ,
        "/perception": Access.WRITE,
        "/model": Access.WRITE,
        "/history": Access.WRITE,
    }

    def update(self) -> Status:
        # Imported here: perception loads open3d (~1 s), which loading or drawing a tree never needs.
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
