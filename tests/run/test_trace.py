"""The trace recorder: a line per change of a node's status or of its message."""

import io
import json

import py_trees
from py_trees.common import Status

from leobt.run.trace import TraceRecorder


class Saying(py_trees.behaviour.Behaviour):
    """Succeeds every tick with the message it is given."""

    def __init__(self) -> None:
        super().__init__(name="planner")
        self.say = ""

    def update(self) -> Status:
        self.feedback_message = self.say
        return Status.SUCCESS


def test_a_node_that_succeeds_again_with_a_new_message_is_traced_again():
    node = Saying()
    stream = io.StringIO()
    recorder = TraceRecorder(stream, node, {"tree": "t.yaml"})
    for tick, say in enumerate(["p^L = p*_29", "p^L = p*_29", "p^L = p*_64"], start=1):
        node.say = say
        node.tick_once()
        recorder.record(tick, 0.1 * tick)
    events = [json.loads(line) for line in stream.getvalue().splitlines()[1:]]
    assert [(e["tick"], e["status"], e["message"]) for e in events] == [
        (1, "SUCCESS", "p^L = p*_29"),
        (3, "SUCCESS", "p^L = p*_64"),
    ]
