"""The one drive model: rim-speed limit, acceleration ramp and prediction, and the backends that use it."""

import math

import numpy as np

from methods.backend_protocol import RobotLimits
from methods.drive_model import DriveModel
from methods.robot_state import Pose2D

LIMITS = RobotLimits(0.26, 1.82, 1.0, 4.0, 0.033, 0.287, -np.ones(4), np.ones(4), np.full(4, 4.0))
DRIVE = DriveModel.of(LIMITS)


def test_the_limit_keeps_feasible_commands_and_the_curvature_of_others():
    assert DRIVE.limit(0.1, 0.5) == (0.1, 0.5)
    v, omega = DRIVE.limit(0.2, 1.82)
    assert math.isclose(omega / v, 1.82 / 0.2) and math.isclose(v + omega * 0.1435, 0.26)
    fast = DriveModel(0.5, 1.82, 1.0, 4.0, 0.033, 0.287)
    v, omega = fast.limit(0.0, -3.0)
    assert v == 0.0 and math.isclose(omega, -1.82)
    assert DRIVE.limit(0.26 * (1 + 1e-10), 0.0, tolerance=1e-9) == (0.26 * (1 + 1e-10), 0.0)


def test_the_ramp_moves_at_most_the_acceleration_limit_per_period():
    assert DRIVE.ramp((0.0, 0.0), (0.2, 2.0), 0.08) == (0.08, 0.32)
    assert DRIVE.ramp((0.1, 0.0), (0.12, -0.1), 0.08) == (0.1 + (0.12 - 0.1), -0.1)


def test_the_prediction_with_acceleration_limits_lags_the_command():
    # from rest toward 0.2 m/s at 1 m/s^2 over 0.08 s: ramps the whole period, mean 0.04 m/s
    assert math.isclose(DRIVE.mean_over_ramp((0.0, 0.0), (0.2, 0.0), 0.08)[0], 0.04)
    # reached within the period: trapezoid mean
    assert math.isclose(DRIVE.mean_over_ramp((0.15, 0.0), (0.2, 0.0), 0.08)[0], (0.175 * 0.05 + 0.2 * 0.03) / 0.08)
    ideal = DRIVE.predict(Pose2D(0, 0, 0), (0.0, 0.0), (0.2, 0.0), 0.08, ramps=False)
    lagged = DRIVE.predict(Pose2D(0, 0, 0), (0.0, 0.0), (0.2, 0.0), 0.08, ramps=True)
    assert math.isclose(ideal.x, 0.016) and math.isclose(lagged.x, 0.04 * 0.08)


def test_every_backend_shapes_commands_with_the_same_model():
    """The kinematic world, PyBullet's drive chain and the hardware limiter agree with `DriveModel`."""
    from hardware.safety.command_limiter import CommandLimiter
    from methods.robot_state import RobotCommand
    from sims.pybullet_drive_limiter import PybulletDriveLimiter

    limiter = CommandLimiter(LIMITS, 0.08)
    out = limiter.limit(RobotCommand(0.25, 1.5, np.zeros(4)))
    expected = DRIVE.limit(*DRIVE.ramp((0.0, 0.0), DRIVE.limit(0.25, 1.5, tolerance=1e-9), 0.08), tolerance=1e-9)
    assert (out.v_mps, out.omega_radps) == expected and "wheel speed" in out.clipped
    chain = PybulletDriveLimiter(LIMITS, wheel_max_speed_radps=100.0)
    chain.set_target(0.3, -2.0)
    assert chain.advance(0.004) == DRIVE.ramp((0.0, 0.0), DRIVE.clamp(0.3, -2.0), 0.004)
    assert chain.wheel_speeds(0.1, 0.5) == DRIVE.wheel_speeds(0.1, 0.5)
