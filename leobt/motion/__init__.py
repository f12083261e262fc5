"""Time-parameterised arm motions on ruckig, shared by the simulators and the real arms.

Knows nothing of backends: a backend asks for a ``Trajectory`` (``point_to_point``,
``through_waypoints``, the Hover-follow path of ``follow``) and samples it at its control rate.
"""

from leobt.motion.errors import MotionError
from leobt.motion.limits import MotionLimits
from leobt.motion.planning import DEFAULT_MAX_DEVIATION_M, point_to_point, through_waypoints
from leobt.motion.trajectory import Trajectory, TrajectorySample, TrajectorySamples
from leobt.motion.workspace import Workspace

__all__ = [
    "DEFAULT_MAX_DEVIATION_M",
    "MotionError",
    "MotionLimits",
    "Trajectory",
    "TrajectorySample",
    "TrajectorySamples",
    "Workspace",
    "point_to_point",
    "through_waypoints",
]
