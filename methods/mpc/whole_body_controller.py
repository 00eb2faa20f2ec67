"""What a whole-body method offers (SLQ MPC): base and arm commands from its own time-indexed reference."""

from __future__ import annotations

from typing import Protocol

import numpy as np

from methods.mpc.reference_trajectory import ReferenceTrajectory
from methods.robot_state import Pose2D, RobotCommand


class WholeBodyController(Protocol):
    """Tracks one robot's end-effector reference with base and arm together, replacing PNG + sync + IK.

    One instance per robot, given the robot's desired end-effector trajectory at construction.

    Attributes:
        reference: The robot's time-parameterised end-effector reference r(t).
    """

    reference: ReferenceTrajectory

    def reset(self, pose: Pose2D, joints: np.ndarray) -> None:
        """Forget the past; the robot stands at ``pose`` with arm joints ``joints`` [rad]."""
        ...

    def command(self, pose: Pose2D, joints: np.ndarray, time_s: float) -> RobotCommand:
        """Return base velocities and joint targets for the period starting at ``time_s`` [s]."""
        ...

    def finished(self, pose: Pose2D, joints: np.ndarray, time_s: float) -> bool:
        """Whether this robot has reached the end of its reference."""
        ...
