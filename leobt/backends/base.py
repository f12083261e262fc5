"""The Backend protocol: what behaviors may ask of a simulator or of the real cell.

Motion is asynchronous, as the paper's transition function T: a behavior starts a command on
an arm (a trajectory or a gripper change), polls :meth:`Backend.command_status` each tick
(RUNNING, then SUCCEEDED once the arm completed it, or FAILED with a reason when the backend
refused or faulted), and calls :meth:`Backend.halt` when it is preempted. Starting a command
never raises for a refusal (an unreachable pose, a motion into a wall): the refusal
is the FAILED status of that command, so the tree can explain it.

:meth:`Backend.step` advances the cell by one control period: a simulator steps its physics in
lockstep with the tree's ticks on a simulated clock; a real backend waits for the period and
reads the robots. Poses are 4-DOF ``[x, y, z, θ]`` in the box frame (see leobt.geometry.pose).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from leobt.arms import Arm
from leobt.catalog import Box
from leobt.geometry.pose import Pose4

if TYPE_CHECKING:
    from leobt.motion.limits import MotionLimits
    from leobt.motion.trajectory import Trajectory
    from leobt.perception.frame import DepthFrame


class Capability(str, Enum):
    """What a backend can do; a tree that needs a capability the backend lacks is refused at load."""

    MOTION = "motion"  # follows Cartesian trajectories on both arms
    GRIPPER = "gripper"  # opens and closes the grippers, grasping the object
    CAMERA = "camera"  # top-view depth frames
    GROUND_TRUTH = "ground_truth"  # the object's true centre line (simulators only)
    SIMULATED_CLOCK = "simulated_clock"  # time advances only through step()


class CommandState(str, Enum):
    IDLE = "idle"  # no command was given to this arm yet
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"


@dataclass(frozen=True)
class CommandStatus:
    """The state of an arm's last command, with the reason when it failed (or how it ended,
    when that is worth saying: a real arm's descent stopped on contact)."""

    state: CommandState
    reason: str = ""


@dataclass(frozen=True)
class Fault:
    """A condition that ends the run: NaN, an exploding object, an object through a wall,
    an arm in collision, a protective stop, a lost connection."""

    message: str
    time_s: float

    def __str__(self) -> str:
        return f"{self.message} (at t = {self.time_s:.3f} s)"


@runtime_checkable
class Backend(Protocol):
    """A cell with two arms, two grippers and a top-view camera, in the box frame."""

    name: str
    capabilities: frozenset[Capability]
    box: Box
    control_period_s: float
    motion_limits: MotionLimits
    gripper_size_m: tuple[float, float]
    """(radius, height): a gripper's body around its tool point, as a vertical cylinder that
    reaches this far horizontally and this high above it (palm and coupling, not the arm), so
    one arm's path can keep clear of the other's gripper."""

    def start_motion(self, arm: Arm, trajectory: Trajectory) -> None:
        """Start following a time-parameterized trajectory; progress through command_status."""

    def start_gripper(self, arm: Arm, close: bool) -> None:
        """Start closing (grasping what lies between the jaws) or opening (releasing).

        Closing with nothing between the jaws still succeeds (the assistant presses with a closed
        gripper); ``holding`` says whether the object was caught, and a grasp checks it.
        """

    def command_status(self, arm: Arm) -> CommandStatus:
        """The state of the arm's last command."""

    def halt(self, arm: Arm) -> None:
        """Stop the arm's running command, decelerating within limits; its status becomes FAILED."""

    def pose(self, arm: Arm) -> Pose4:
        """The arm's measured end-effector pose x."""

    def commanded_pose(self, arm: Arm) -> Pose4:
        """The pose the arm's controller holds it at: the running trajectory's setpoint, or
        the last one's goal. Motions are planned from here, so a plan continues the setpoints.
        A stiff position-controlled arm is there; a simulated drive is off it by what a contact
        pushes (pressing on the object, or an opening finger shoving on it near a wall)."""

    def home_pose(self, arm: Arm) -> Pose4:
        """x(t0): the initial pose above the box and object, out of the camera's way."""

    def base_xy(self, arm: Arm) -> np.ndarray:
        """Where the arm stands (its base, box frame), for choosing the active arm."""

    def gripper_closed(self, arm: Arm) -> bool:
        """True when the gripper is closed (whether or not it holds the object)."""

    def holding(self, arm: Arm) -> bool:
        """True when the gripper holds the object."""

    def capture(self) -> DepthFrame:
        """A top-view depth frame with its intrinsics and camera pose in the box frame."""

    def time(self) -> float:
        """The backend's clock (simulated or real), seconds since start."""

    def step(self) -> None:
        """Advance by one control period (simulators: physics in lockstep with the tree)."""

    def fault(self) -> Fault | None:
        """The fault that ended the run, if any; once set, every command fails with it."""

    def close(self) -> None:
        """Release the engine or the connections; idempotent."""


class GroundTruth(Protocol):
    """Backends with Capability.GROUND_TRUTH also give the object's true centre line."""

    def true_centreline(self) -> np.ndarray:
        """(N, 3) points along the object's centre line, box frame, from its first end."""
