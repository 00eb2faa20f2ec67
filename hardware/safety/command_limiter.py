"""Limits enforced before anything is sent: speed, acceleration, wheel speed, joint range and joint rate."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from methods.backend_protocol import RobotLimits
from methods.drive_model import DriveModel
from methods.errors import check_positive
from methods.robot_state import RobotCommand


@dataclass(frozen=True)
class LimitedCommand:
    """A command after the limiter.

    Attributes:
        v_mps: Linear velocity to send [m/s].
        omega_radps: Angular velocity to send [rad/s].
        joints_rad: (4,) joint goals to send [rad].
        clipped: Which limits changed the command (empty if none).
    """

    v_mps: float
    omega_radps: float
    joints_rad: np.ndarray
    clipped: tuple[str, ...] = ()


class CommandLimiter:
    """Clamp one robot's commands to its limits, relative to the previous command sent.

    In order: a non-finite base command becomes a stop and a non-finite joint goal holds the
    previous one; |v| and |omega| are clamped; (v, omega) is scaled down, keeping the
    curvature, so that neither wheel exceeds ``max_linear_mps``; the change per period is
    bounded by the acceleration limits (and the wheel limit applied again to the result); joint
    goals are clamped into the joint range and their change per period by the joint-rate limit.

    Args:
        limits: The robot's limits.
        dt_s: Control period [s].
    """

    def __init__(self, limits: RobotLimits, dt_s: float) -> None:
        self.limits = limits
        self.dt_s = check_positive("dt_s", dt_s)
        self._drive = DriveModel.of(limits)
        self._lower = np.asarray(limits.joint_lower_rad, dtype=float)
        self._upper = np.asarray(limits.joint_upper_rad, dtype=float)
        self._rate = np.asarray(limits.joint_velocity_radps, dtype=float)
        self._v = 0.0
        self._omega = 0.0
        self._joints = np.clip(np.zeros(4), self._lower, self._upper)

    @property
    def previous(self) -> LimitedCommand:
        """The last command let through."""
        return LimitedCommand(self._v, self._omega, self._joints.copy())

    def reset(self, joints_rad: np.ndarray, v_mps: float = 0.0, omega_radps: float = 0.0) -> None:
        """Start from a measured state (the arm's joints [rad], the base's velocity)."""
        self._joints = np.clip(np.asarray(joints_rad, dtype=float), self._lower, self._upper)
        self._v = float(v_mps)
        self._omega = float(omega_radps)

    def limit(self, command: RobotCommand) -> LimitedCommand:
        """Return ``command`` within the limits and remember it as the previous command."""
        lim = self.limits
        clipped: list[str] = []
        v, omega = float(command.v), float(command.omega)
        if not (math.isfinite(v) and math.isfinite(omega)):
            v, omega = 0.0, 0.0
            clipped.append("non-finite base command")
        v = _clamp(v, lim.max_linear_mps, "linear speed", clipped)
        omega = _clamp(omega, lim.max_angular_radps, "angular speed", clipped)
        v, omega = self._wheel_limit(v, omega, clipped)
        if abs(v - self._v) > lim.max_linear_accel_mps2 * self.dt_s:
            clipped.append("linear acceleration")
        if abs(omega - self._omega) > lim.max_angular_accel_radps2 * self.dt_s:
            clipped.append("angular acceleration")
        v, omega = self._drive.ramp((self._v, self._omega), (v, omega), self.dt_s)
        v, omega = self._wheel_limit(v, omega, clipped)  # the ramp between two legal commands can leave the limit
        joints = np.asarray(command.joints, dtype=float).reshape(-1)
        if joints.shape != (4,):
            joints = self._joints.copy()
            clipped.append("joint vector shape")
        bad = ~np.isfinite(joints)
        if bad.any():
            joints = np.where(bad, self._joints, joints)
            clipped.append("non-finite joint goal")
        ranged = np.clip(joints, self._lower, self._upper)
        if np.any(ranged != joints):
            clipped.append("joint range")
        step = self._rate * self.dt_s
        rated = np.clip(ranged, self._joints - step, self._joints + step)
        if np.any(rated != ranged):
            clipped.append("joint rate")
        self._v, self._omega, self._joints = v, omega, rated
        return LimitedCommand(v, omega, rated.copy(), tuple(clipped))

    def _wheel_limit(self, v: float, omega: float, clipped: list[str]) -> tuple[float, float]:
        """Scale (v, omega) down, keeping the curvature, until the faster wheel is within ``max_linear_mps``."""
        limited = self._drive.limit(v, omega, tolerance=1e-9)
        if limited != (v, omega) and "wheel speed" not in clipped:
            clipped.append("wheel speed")
        return limited


def _clamp(value: float, bound: float, name: str, clipped: list[str]) -> float:
    if value > bound:
        clipped.append(name)
        return bound
    if value < -bound:
        clipped.append(name)
        return -bound
    return value
