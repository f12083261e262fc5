"""LoopUntil: tick a body again and again until a condition holds (the planner's cycle loop)."""

from __future__ import annotations

from collections.abc import Iterator

import py_trees
from py_trees.common import Status


class LoopUntil(py_trees.composites.Composite):
    """Children [condition, body]. Each iteration first ticks the condition: SUCCESS ends the
    loop with SUCCESS; otherwise the body runs to completion (FAILURE ends the loop with
    FAILURE, SUCCESS starts the next iteration on the next tick). More than
    ``max_iterations`` bodies is a FAILURE, so a loop that never converges ends.
    """

    def __init__(
        self, *, name: str, condition: py_trees.behaviour.Behaviour, body: py_trees.behaviour.Behaviour, max_iterations: int
    ) -> None:
        super().__init__(name=name, children=[condition, body])
        self.max_iterations = max_iterations
        self.iterations = 0

    @property
    def condition(self) -> py_trees.behaviour.Behaviour:
        return self.children[0]

    @property
    def body(self) -> py_trees.behaviour.Behaviour:
        return self.children[1]

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status != Status.RUNNING:
            for child in self.children:
                if child.status != Status.INVALID:
                    child.stop(Status.INVALID)
            self.iterations = 0
            self.current_child = None
            self.initialise()
        if self.current_child is not self.body:
            yield from self.condition.tick()
            if self.condition.status == Status.SUCCESS:
                self.feedback_message = f"condition met after {self.iterations} iteration(s)"
                self.stop(Status.SUCCESS)
                yield self
                return
            if self.condition.status == Status.RUNNING:
                self.status = Status.RUNNING
                yield self
                return
            if self.iterations >= self.max_iterations:
                self.feedback_message = f"condition still not met after max_iterations = {self.max_iterations}"
                self.stop(Status.FAILURE)
                yield self
                return
            self.iterations += 1
            self.current_child = self.body
        yield from self.body.tick()
        if self.body.status == Status.RUNNING:
            self.status = Status.RUNNING
        elif self.body.status == Status.FAILURE:
            self.feedback_message = f"iteration {self.iterations} failed: {self.body.feedback_message}"
            self.stop(Status.FAILURE)
        else:
            self.feedback_message = f"iteration {self.iterations} done"
            self.current_child = None
            self.status = Status.RUNNING
        yield self
