"""The Waffle Pi's base command chain in PyBullet: speed clamp, acceleration ramp, wheel speeds and their cap."""

from __future__ import annotations

import math

from methods.backend_protocol import RobotLimits
from methods.drive_model import DriveModel


class PybulletDriveLimiter:
    """Turns a commanded (v, omega) into the wheel speeds one physics step of the base really sees.

    As on the robot: the command is clamped to the Waffle Pi's speed limits, the reference
    then ramps toward it within the acceleration limits (evaluated every physics step, like
    a motor controller running faster than the host), and each wheel's speed is capped on
    its own at the motor's limit (OpenCR firmware behaviour: a cap can change the curvature).
    The limits, the ramp and the wheel kinematics are the one `DriveModel`.

    Args:
        limits: The robot's speed, acceleration and wheel-geometry limits.
        wheel_max_speed_radps: Largest wheel speed in [rad/s].
    """

    def __init__(self, limits: RobotLimits, wheel_max_speed_radps: float) -> None:
        self._drive = DriveModel.of(limits)
        self._wheel_max = float(wheel_max_speed_radps)
        self._target = (0.0, 0.0)
        self._reference = (0.0, 0.0)

    @property
    def reference(self) -> tuple[float, float]:
        """The ramped (v [m/s], omega [rad/s]) reference of the last physics step."""
        return self._reference

    def reset(self) -> None:
        """Stand still: zero target and reference."""
        self._target = (0.0, 0.0)
        self._reference = (0.0, 0.0)

    def set_target(self, v: float, omega: float) -> tuple[float, float]:
        """Take a new command (v [m/s], omega [rad/s]); return it clamped to the speed limits."""
        v_c, w_c = self._drive.clamp(v, omega)
        if not (math.isfinite(v_c) and math.isfinite(w_c)):
            v_c, w_c = 0.0, 0.0
        self._target = (v_c, w_c)
        return self._target

    def advance(self, dt_s: float) -> tuple[float, float]:
        """Ramp the reference toward the target over one physics step ``dt_s`` [s] and return it."""
        self._reference = self._drive.ramp(self._reference, self._target, dt_s)
        return self._reference

    def wheel_speeds(self, v: float, omega: float) -> tuple[float, float]:
        """Left and right wheel speeds in [rad/s] for (v [m/s], omega [rad/s]), each capped."""
        left, right = self._drive.wheel_speeds(v, omega)
        cap = self._wheel_max
        return min(max(left, -cap), cap), min(max(right, -cap), cap)

    def ramp_wheel_speeds(self, n: int, dt_s: float) -> list[tuple[float, float]]:
        """The wheel speeds [rad/s] of the next ``n`` physics steps of ``dt_s`` [s], the ramp advanced.

        The same as ``n`` times `advance` then `wheel_speeds`, but the list stops at the ramp's
        fixed point (the reference the same to the bit twice): each step not listed repeats the
        last speeds. The reference ends where ``n`` advances leave it.
        """
        speeds: list[tuple[float, float]] = []
        reference = self._reference
        for _ in range(n):
            previous, reference = reference, self.advance(dt_s)
            if speeds and _same_floats(previous, reference):
                break  # every later step would repeat it
            speeds.append(self.wheel_speeds(*reference))
        return speeds


def _same_floats(a: tuple[float, float], b: tuple[float, float]) -> bool:
    """Whether two pairs of floats are the same to the bit (signed zeros told apart; no NaN here)."""
    return a == b and all(math.copysign(1.0, x) == math.copysign(1.0, y) for x, y in zip(a, b, strict=True))
