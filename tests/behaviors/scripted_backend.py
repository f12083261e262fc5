"""ScriptedBackend: a test-only Backend whose commands take scripted numbers of steps.

It implements the Backend protocol with no physics: a motion lasts as many control periods as
its trajectory's duration needs (or a scripted count), then the arm stands at the
trajectory's end; a gripper takes ``gripper_steps``. The next command on an arm can be
scripted to fail (a refusal or a fault) after some steps. Every call is recorded in ``calls``
as (method, arm, detail) so tests can assert the order of the paper's movements. Frames come
from a scripted list of depth frames (one per capture; the last one repeats).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from leobt.arms import Arm
from leobt.backends.base import Capability, CommandState, CommandStatus, Fault
from leobt.geometry.pose import Pose4
from leobt.motion.limits import MotionLimits
from leobt.motion.trajectory import Trajectory
from leobt.perception.frame import DepthFrame
from leobt.scenario import Scenario


@dataclass
class Outcome:
    """How the next command on an arm ends: after ``steps`` (None: its natural length), failing with ``fail``."""

    steps: int | None = None
    fail: str = ""


@dataclass
class _Command:
    kind: str  # "motion" or "gripper"
    steps_left: int
    fail: str
    trajectory: Trajectory | None = None
    close: bool = False
    started_s: float = 0.0
    state: CommandState = CommandState.RUNNING
    reason: str = ""


@dataclass
class ScriptedBackend:
    """A Backend for tests: scripted command lengths and failures, recorded calls."""

    scenario: Scenario
    frames: list[DepthFrame] = field(default_factory=list)
    capabilities: frozenset[Capability] = frozenset(Capability)
    control_period_s: float = 0.1
    gripper_steps: int = 2
    name: str = "scripted"

    def __post_init__(self) -> None:
        self.box = self.scenario.box
        self.motion_limits = MotionLimits()
        self.gripper_size_m = (0.047, 0.1)  # the simulated grippers' for PEF-38 in 270x207x80
        self.calls: list[tuple[str, Arm | None, str]] = []
        self.script: dict[Arm, list[Outcome]] = {arm: [] for arm in Arm}
        self.commands: dict[Arm, _Command | None] = {arm: None for arm in Arm}
        self.poses = {spec.arm: spec.home for spec in self.scenario.arm_specs()}
        self.closed = {arm: False for arm in Arm}
        self.object_between_jaws = {arm: True for arm in Arm}  # what a closing gripper would catch
        self.clock = 0.0
        self.captures = 0

    def then(self, arm: Arm, outcome: Outcome) -> None:
        """Script how the next not-yet-scripted command on ``arm`` ends."""
        self.script[arm].append(outcome)

    def _start(self, arm: Arm, command: _Command) -> None:
        if self.script[arm]:
            outcome = self.script[arm].pop(0)
            command.steps_left = command.steps_left if outcome.steps is None else outcome.steps
            command.fail = outcome.fail
        self.commands[arm] = command

    def start_motion(self, arm: Arm, trajectory: Trajectory) -> None:
        self.calls.append(("start_motion", arm, ""))
        steps = max(1, math.ceil(trajectory.duration / self.control_period_s - 1e-9))
        self._start(arm, _Command("motion", steps, "", trajectory=trajectory, started_s=self.clock))

    def start_gripper(self, arm: Arm, close: bool) -> None:
        self.calls.append(("start_gripper", arm, "close" if close else "open"))
        self._start(arm, _Command("gripper", self.gripper_steps, "", close=close, started_s=self.clock))

    def command_status(self, arm: Arm) -> CommandStatus:
        command = self.commands[arm]
        if command is None:
            return CommandStatus(CommandState.IDLE)
        return CommandStatus(command.state, command.reason)

    def halt(self, arm: Arm) -> None:
        self.calls.append(("halt", arm, ""))
        command = self.commands[arm]
        if command is not None and command.state is CommandState.RUNNING:
            if command.trajectory is not None:
                elapsed = min(self.clock - command.started_s, command.trajectory.duration)
                self.poses[arm] = Pose4.from_array(command.trajectory.sample(elapsed).position)
            command.state, command.reason = CommandState.FAILED, "halted"

    def pose(self, arm: Arm) -> Pose4:
        return self.poses[arm]

    def commanded_pose(self, arm: Arm) -> Pose4:
        return self.poses[arm]

    def home_pose(self, arm: Arm) -> Pose4:
        return self.scenario.arm_spec(arm).home

    def base_xy(self, arm: Arm) -> np.ndarray:
        return np.array(self.scenario.arm_spec(arm).base_m[:2])

    def gripper_closed(self, arm: Arm) -> bool:
        return self.closed[arm]

    def holding(self, arm: Arm) -> bool:
        return self.closed[arm] and self.object_between_jaws[arm]

    def capture(self) -> DepthFrame:
        self.calls.append(("capture", None, ""))
        frame = self.frames[min(self.captures, len(self.frames) - 1)]
        self.captures += 1
        return frame

    def time(self) -> float:
        return self.clock

    def step(self) -> None:
        self.clock += self.control_period_s
        for arm, command in self.commands.items():
            if command is None or command.state is not CommandState.RUNNING:
                continue
            command.steps_left -= 1
            if command.steps_left > 0:
                continue
            if command.fail:
                command.state, command.reason = CommandState.FAILED, command.fail
                continue
            command.state = CommandState.SUCCEEDED
            if command.trajectory is not None:
                self.poses[arm] = Pose4.from_array(command.trajectory.sample(command.trajectory.duration).position)
            else:
                self.closed[arm] = command.close

    def fault(self) -> Fault | None:
        return None

    def close(self) -> None:
        self.calls.append(("close", None, ""))
