"""The one model of the Waffle Pi's differential drive: rim-speed limit, acceleration ramp, prediction.

Every place that shapes or predicts a base's motion uses it: the leader-follower controller's
prediction of the base pose after a period, the kinematic world, PyBullet's drive chain and the
hardware's command limiter.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from methods.backend_protocol import DriveLimits
from methods.robot_state import Pose2D
from methods.unicycle import integrate_unicycle

#: (v [m/s], omega [rad/s]).
Twist = tuple[float, float]


@dataclass(frozen=True)
class DriveModel(DriveLimits):
    """A differential drive with rim-speed, turn-rate and acceleration limits (`DriveLimits`).

    ``max_linear_mps`` caps each wheel's rim speed, and so |v|.
    """

    @staticmethod
    def of(limits: DriveLimits) -> DriveModel:
        """The drive of a robot with ``limits``."""
        return DriveModel(**{f.name: getattr(limits, f.name) for f in dataclasses.fields(DriveLimits)})

    def rim_speed(self, v: float, omega: float) -> float:
        """The faster wheel's rim speed |v| + |omega| * separation / 2 in [m/s]."""
        return abs(v) + abs(omega) * (0.5 * self.wheel_separation_m)

    def limit(self, v: float, omega: float, tolerance: float = 0.0) -> Twist:
        """Scale (v [m/s], omega [rad/s]) down, keeping their ratio, until the drive can do them.

        Each wheel's rim speed stays within ``max_linear_mps`` (so the Waffle Pi's 0.26 m/s caps v,
        and a turn at speed is slowed rather than made wider) and |omega| within
        ``max_angular_radps``. Keeping the ratio keeps the arc's curvature. A rim speed up to
        ``max_linear_mps * (1 + tolerance)`` counts as within.
        """
        fastest_wheel = self.rim_speed(v, omega)
        factor = 1.0
        if fastest_wheel > self.max_linear_mps * (1.0 + tolerance):
            factor = self.max_linear_mps / fastest_wheel
        if abs(omega) * factor > self.max_angular_radps:
            factor = self.max_angular_radps / abs(omega)
        return v * factor, omega * factor

    def clamp(self, v: float, omega: float) -> Twist:
        """Clip v to ±``max_linear_mps`` and omega to ±``max_angular_radps`` each on its own (a firmware's clamp)."""
        return (
            min(max(float(v), -self.max_linear_mps), self.max_linear_mps),
            min(max(float(omega), -self.max_angular_radps), self.max_angular_radps),
        )

    def ramp(self, start: Twist, command: Twist, dt_s: float) -> Twist:
        """(v, omega) after ``dt_s`` [s] of moving from ``start`` toward ``command`` at the acceleration limits."""
        dv, dw = self.max_linear_accel_mps2 * dt_s, self.max_angular_accel_radps2 * dt_s
        return (
            start[0] + min(max(command[0] - start[0], -dv), dv),
            start[1] + min(max(command[1] - start[1], -dw), dw),
        )

    def mean_over_ramp(self, start: Twist, command: Twist, dt_s: float) -> Twist:
        """Mean (v, omega) over a period of ``dt_s`` [s] in which the drive ramps from ``start`` to ``command``.

        The drive reaches the command (or the furthest it can in the period) at the acceleration
        limit and holds it: the mean of that trapezoid is what moves the base during the period.
        """
        return (
            mean_rate_limited(start[0], command[0], self.max_linear_accel_mps2, dt_s),
            mean_rate_limited(start[1], command[1], self.max_angular_accel_radps2, dt_s),
        )

    def predict(self, pose: Pose2D, measured: Twist, command: Twist, dt_s: float, ramps: bool) -> Pose2D:
        """Where a base will be after ``dt_s`` [s] given its measured and commanded (v, omega).

        Args:
            pose: Pose now [m, m, rad].
            measured: Measured (v [m/s], omega [rad/s]) now.
            command: Commanded (v [m/s], omega [rad/s]) for the period.
            dt_s: Period in [s].
            ramps: Whether the drive ramps at its acceleration limits; if not, the base takes its
                command at once (the paper's ideal world).
        """
        if not ramps:
            return integrate_unicycle(pose, command[0], command[1], dt_s)
        v, omega = self.mean_over_ramp(measured, command, dt_s)
        return integrate_unicycle(pose, v, omega, dt_s)

    def wheel_speeds(self, v: float, omega: float) -> Twist:
        """Left and right wheel speeds in [rad/s] for (v [m/s], omega [rad/s])."""
        half = 0.5 * self.wheel_separation_m * omega
        return (v - half) / self.wheel_radius_m, (v + half) / self.wheel_radius_m


def mean_rate_limited(start: float, command: float, max_rate: float, dt_s: float) -> float:
    """Mean over ``dt_s`` of a value ramping from ``start`` toward ``command`` at ``max_rate`` per second."""
    end = float(min(max(command, start - max_rate * dt_s), start + max_rate * dt_s))  # np.clip's value, in scalars
    ramp_s = abs(end - start) / max_rate if max_rate > 0 else 0.0
    ramp_s = min(ramp_s, dt_s)
    return (0.5 * (start + end) * ramp_s + end * (dt_s - ramp_s)) / dt_s
