"""py_trees nodes for the paper's action planner: primitives, movements, the loop's steps.

Each node is thin: it reads its inputs from the blackboard, calls one function or one backend
method, writes its outputs and returns a status with the reason in ``feedback_message``. Nodes
get their :class:`~leobt.behaviors.context.RunContext` in ``setup(context=...)``; constructing
one does no I/O, so a tree can be built and drawn without a backend.
"""
