"""Proportional Navigation Guidance for a base homing on a stationary target point (paper, Sec. III-A)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from methods.base_tracking.base_controller import BaseVelocity
from methods.errors import check_positive
from methods.robot_state import Pose2D, wrap_angle


@dataclass(frozen=True)
class PngSettings:
    """``method=png`` (values in ``conf/method/png.yaml``).

    Attributes:
        speed_mps: Constant forward speed v in [m/s] (at most the robot's ``max_linear_mps``).
        navigation_constant: Proportionality constant N (the paper takes 6).
    """

    speed_mps: float
    navigation_constant: float

    def __post_init__(self) -> None:
        check_positive("speed_mps", self.speed_mps)
        check_positive("navigation_constant", self.navigation_constant)


class ProportionalNavigation:
    """PNG base tracking: constant speed, omega = a_n / v with a_n = N * dlambda/dt * v.

    The line-of-sight rate is that of the current target as seen from the base's last two
    positions, lambda(now) - lambda(one period ago), both toward the same target point; so when
    the target switches to the next waypoint the jump of lambda between two targets is not read
    as a line-of-sight rotation, and the rate is never lost for a period either.

    Args:
        speed_mps: Constant forward speed v in [m/s].
        navigation_constant: Proportionality constant N (the paper takes 6).
        dt_s: Control period in [s].
        max_angular_radps: Largest |omega| returned in [rad/s].
    """

    #: omega = N * dlambda/dt follows the line-of-sight rate, which scales with the speed itself.
    turn_rate_scales_with_speed = False

    def __init__(
        self, speed_mps: float, navigation_constant: float, dt_s: float, max_angular_radps: float
    ) -> None:
        PngSettings(speed_mps, navigation_constant)
        self.speed_mps = float(speed_mps)
        self.navigation_constant = float(navigation_constant)
        self.dt_s = check_positive("dt_s", dt_s)
        self.max_angular_radps = check_positive("max_angular_radps", max_angular_radps)
        self._last_pose: Pose2D | None = None

    def reset(self, pose: Pose2D) -> None:
        """Forget the previous position; the first rate is zero."""
        self._last_pose = None

    def command(self, pose: Pose2D, target_xy: np.ndarray, target_index: int) -> BaseVelocity:
        """Constant v; omega from the line-of-sight rate toward ``target_xy`` [m]."""
        tx, ty = float(target_xy[0]), float(target_xy[1])
        los = math.atan2(ty - pose.y, tx - pose.x)
        previous = self._last_pose
        if previous is None:
            los_rate = 0.0
        else:
            los_rate = wrap_angle(los - math.atan2(ty - previous.y, tx - previous.x)) / self.dt_s
        self._last_pose = pose
        a_n = self.navigation_constant * los_rate * self.speed_mps  # the paper's lateral acceleration
        limit = self.max_angular_radps
        omega = min(max(a_n / self.speed_mps, -limit), limit)  # np.clip's answer (NaN kept), on a float
        return BaseVelocity(self.speed_mps, omega)
