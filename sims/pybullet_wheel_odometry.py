"""Wheel odometry of one differential-drive base: encoder ticks in, an estimated pose out."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from methods.robot_state import Pose2D
from methods.unicycle import integrate_unicycle


class PybulletWheelOdometry:
    """Dead reckoning from the two wheel angles, as the robot's host computes it.

    Each update reads both wheel angles through an encoder of finite resolution, perturbs
    each wheel's increment by a relative Gaussian error (slip and tick noise the encoder
    cannot see), and integrates the resulting (distance, heading change) along an exact
    circular arc (Chong & Kleeman 1997).

    Args:
        wheel_radius_m: Nominal wheel radius in [m].
        wheel_separation_m: Nominal distance between the wheels in [m].
        encoder_resolution_rad: Encoder resolution in [rad]; 0 reads exact angles.
        noise_std: Standard deviation of the relative error on each wheel increment [fraction].
        rng: Random generator of the noise (seeded by the trial).
    """

    def __init__(
        self,
        wheel_radius_m: float,
        wheel_separation_m: float,
        encoder_resolution_rad: float,
        noise_std: float,
        rng: np.random.Generator,
    ) -> None:
        self._radius = float(wheel_radius_m)
        self._separation = float(wheel_separation_m)
        self._resolution = float(encoder_resolution_rad)
        self._noise_std = float(noise_std)
        self._rng = rng
        self._pose = Pose2D(0.0, 0.0, 0.0)
        self._ticks = (0.0, 0.0)
        self._v = 0.0
        self._omega = 0.0

    @property
    def pose(self) -> Pose2D:
        """The current pose estimate in [m, m, rad]."""
        return self._pose

    @property
    def velocity(self) -> tuple[float, float]:
        """(v [m/s], omega [rad/s]) estimated over the last update."""
        return self._v, self._omega

    def reset(self, pose: Pose2D, wheel_angles_rad: Sequence[float]) -> None:
        """Start dead reckoning at ``pose`` with the encoders reading ``wheel_angles_rad`` (left, right)."""
        self._pose = pose
        self._ticks = self._read(wheel_angles_rad)
        self._v = 0.0
        self._omega = 0.0

    def update(self, wheel_angles_rad: Sequence[float], dt_s: float) -> Pose2D:
        """Integrate the wheel motion since the last update over ``dt_s`` [s]; return the new estimate."""
        # on floats, with the arithmetic the (2,) arrays had
        ticks = self._read(wheel_angles_rad)
        left = ticks[0] - self._ticks[0]
        right = ticks[1] - self._ticks[1]
        self._ticks = ticks
        if self._noise_std > 0.0:
            noise = self._rng.standard_normal(2).tolist()
            left = left * (1.0 + self._noise_std * noise[0])
            right = right * (1.0 + self._noise_std * noise[1])
        left, right = self._radius * left, self._radius * right
        distance = 0.5 * (left + right)
        dtheta = (right - left) / self._separation
        self._v = distance / dt_s
        self._omega = dtheta / dt_s
        self._pose = integrate_unicycle(self._pose, self._v, self._omega, dt_s)
        return self._pose

    def _read(self, wheel_angles_rad: Sequence[float]) -> tuple[float, float]:
        left, right = wheel_angles_rad
        return self._tick(float(left)), self._tick(float(right))

    def _tick(self, angle: float) -> float:
        """``angle`` [rad] down to a whole number of encoder steps, as ``np.floor(angle / res) * res``."""
        if self._resolution <= 0.0 or not math.isfinite(angle):
            return angle
        steps = math.floor(angle / self._resolution)
        # np.floor keeps the sign of a zero (-0.0 stays -0.0); math.floor gives the int 0
        return (steps if steps else math.copysign(0.0, angle)) * self._resolution
