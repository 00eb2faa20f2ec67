"""What a base-tracking method offers: (v, omega) for one robot toward its current target point."""

from __future__ import annotations

from typing import NamedTuple, Protocol

import numpy as np

from methods.robot_state import Pose2D


class BaseVelocity(NamedTuple):
    """A unicycle command: linear velocity in [m/s], angular velocity in [rad/s]."""

    v: float
    omega: float


class BaseController(Protocol):
    """Steers one non-holonomic base toward a stationary target point, one control period at a time.

    One instance per robot; it may keep state between calls (the PNG line-of-sight angle,
    a random generator), which ``reset`` clears.

    Attributes:
        turn_rate_scales_with_speed: Whether a sync policy that scales v must scale omega by the
            same factor to keep the commanded arc (true of a chosen (v, omega) pair such as
            RRT-sampling's; PNG's omega follows the line-of-sight rate, which scales by itself).
    """

    turn_rate_scales_with_speed: bool

    def reset(self, pose: Pose2D) -> None:
        """Forget the past; the robot now stands at ``pose``."""
        ...

    def command(self, pose: Pose2D, target_xy: np.ndarray, target_index: int) -> BaseVelocity:
        """Return the command for the next period toward ``target_xy`` [m] (waypoint ``target_index``).

        ``target_xy`` is (x, y): a (2,) array or any pair of floats (the controller passes a list).
        """
        ...
