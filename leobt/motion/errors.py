"""The error every motion problem raises: checked before anything moves."""

from __future__ import annotations

from leobt.errors import LeobtError


class MotionError(LeobtError):
    """A motion that cannot be planned: bad limits, a target outside the workspace, a path
    that cannot keep its deviation bound, or a path that would touch the object or a wall."""
