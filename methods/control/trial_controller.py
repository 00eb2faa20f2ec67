"""What the trial loop drives: a controller that turns what the robots observe into their commands.

Two controllers implement it: `LeaderFollowerController` (the paper's Algorithms 1 and 2: PNG
or RRT-sampling bases, a sync policy, the leader-follower IK) and `WholeBodyMpcController`
(SLQ MPC per robot). The loop (`bench.trial`) keeps the bookkeeping: timing, recording, sinks,
abort. A controller's inputs are explicit: each period it reads an `Observation` (what the robots
know of themselves), and nothing else of the world; the follower reads the leader's state only
through the leader-follower IK's link (`methods.ik.leader_follower_ik.LeaderLink`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from methods.quick_init import quick_init
from methods.robot_state import Pose2D, RobotCommand, StepResult


@quick_init
@dataclass(frozen=True, slots=True)
class RobotObservation:
    """What one robot knows of itself at the start of a period (the controllers' only input).

    Attributes:
        pose: Base pose [m, m, rad] (ground truth or an estimate, as the backend gives it).
        v: Measured base linear velocity [m/s].
        omega: Measured base angular velocity [rad/s].
        joints: (4,) measured arm joint angles [rad].
    """

    pose: Pose2D
    v: float
    omega: float
    joints: np.ndarray


@quick_init
@dataclass(frozen=True, slots=True)
class Observation:
    """What both robots know at time ``time_s`` [s]; sensing conditions act on this, not on the truth.

    Attributes:
        time_s: Time since the trial's start [s].
        robots: robot1's and robot2's observations.
    """

    time_s: float
    robots: tuple[RobotObservation, RobotObservation]

    @staticmethod
    def of(reading: StepResult) -> Observation:
        """The observation a backend's reading gives, as measured (no noise, no delay)."""
        r1, r2 = reading.robots
        o1 = RobotObservation(r1.pose, r1.v, r1.omega, r1.joints)
        return Observation(reading.time_s, (o1, RobotObservation(r2.pose, r2.v, r2.omega, r2.joints)))


@dataclass(frozen=True)
class ControllerEvent:
    """Something a controller reports while it runs (a role switch, an infeasible IK step).

    Attributes:
        time_s: When [s].
        level: ``info``, ``warning`` or ``error``.
        message: One line.
    """

    time_s: float
    level: str
    message: str


@quick_init
@dataclass(frozen=True, slots=True)
class ControllerStep:
    """What a controller decided for the period just commanded, for the step record.

    Attributes:
        joints_cmd: The two arms' joint targets [rad].
        ik_time_s: Leader's and follower's IK solve times [s] (NaN without IK).
        targets: Each robot's target waypoint index, or None where the controller has none.
        stopped: Whether each robot was held still.
        leader: The leading robot's index, or None without leader and follower.
        references: Each robot's r(t) [m] for controllers that track one, else None.
    """

    joints_cmd: tuple[np.ndarray, np.ndarray]
    ik_time_s: tuple[float, float] = (float("nan"), float("nan"))
    targets: tuple[int, int] | None = None
    stopped: tuple[bool, bool] = (False, False)
    leader: int | None = None
    references: tuple[np.ndarray, np.ndarray] | None = None


class TrialController(Protocol):
    """Both robots' control law for one trial, run without Hydra, a backend or the harness.

    Lifecycle: `start` once (the arms' start posture), then per period `commands` from the
    observation, and `observe` of the observation after the period (also of the first reading).
    """

    #: Why the controller cannot go on (checked after each period), or None.
    failure: str | None

    @property
    def done(self) -> bool:
        """Whether both robots have reached the goal."""
        ...

    @property
    def progress_fraction(self) -> float:
        """How far along the trajectories the robots are, in [0, 1]."""
        ...

    def start(self, poses: tuple[Pose2D, Pose2D]) -> list[np.ndarray]:
        """The arms' joints [rad] holding the rod with the bases at ``poses``; raises `IKError` if none."""
        ...

    def commands(self, observation: Observation) -> list[RobotCommand]:
        """One command per robot for the period starting at ``observation.time_s``."""
        ...

    def observe(self, observation: Observation, first: bool = False) -> None:
        """Take in the robots' state after a period (``first``: after the reset)."""
        ...

    def step(self, time_s: float) -> ControllerStep:
        """What was decided for the last period (at ``time_s`` [s]), for the record."""
        ...

    def take_events(self) -> Sequence[ControllerEvent]:
        """The events since the last call."""
        ...

    def metrics(self) -> dict[str, Any]:
        """The controller's own metrics of the trial (``ik_failures``, ``role_switches``)."""
        ...


@dataclass
class EventLog:
    """The events a controller has reported and not yet handed over."""

    events: list[ControllerEvent] = field(default_factory=list)

    def add(self, time_s: float, level: str, message: str) -> None:
        """Report one event."""
        self.events.append(ControllerEvent(time_s, level, message))

    def take(self) -> list[ControllerEvent]:
        """The events so far, emptying the log."""
        out, self.events = self.events, []
        return out


def home_joints(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """A mid-range posture with the gripper horizontal (within the joint limits [rad]), the first IK's start."""
    return np.clip(np.array([0.0, -0.3, 0.3, 0.0]), lower, upper)
