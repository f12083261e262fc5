"""Where a failed tree failed: the failed children followed down to the node that failed."""

from __future__ import annotations

import py_trees
from py_trees.common import Status


def failure_path(node: py_trees.behaviour.Behaviour) -> tuple[list[str], str]:
    """The names from ``node`` down its failed children (the last failed one at each level:
    a selector's final fallback) and the feedback message of the node that failed there."""
    path = [node.name]
    while node.children:
        failed = [child for child in node.children if child.status == Status.FAILURE]
        if not failed:
            break
        node = failed[-1]
        path.append(node.name)
    return path, node.feedback_message
