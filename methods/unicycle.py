"""Forward kinematics of a differential-drive base: exact circular-arc integration (Chong & Kleeman 1997)."""

from __future__ import annotations

import math

import numpy as np

from methods.robot_state import Pose2D, wrap_angle

#: Below this |omega * dt| [rad] the arc is replaced by its straight-line limit.
STRAIGHT_LINE_THRESHOLD_RAD = 1e-9


def integrate_unicycle(pose: Pose2D, v: float, omega: float, dt_s: float) -> Pose2D:
    """Pose after driving with constant (v [m/s], omega [rad/s]) for ``dt_s`` [s] along an exact arc.

    `integrate_unicycle_batch`'s arithmetic on plain floats (the same results to the bit).
    """
    dtheta = float(omega) * dt_s
    distance = float(v) * dt_s
    half = 0.5 * dtheta
    chord = distance if abs(dtheta) < STRAIGHT_LINE_THRESHOLD_RAD else distance * math.sin(half) / half
    heading = pose.theta + half
    return Pose2D(
        pose.x + chord * math.cos(heading), pose.y + chord * math.sin(heading), wrap_angle(pose.theta + dtheta)
    )


def integrate_unicycle_batch(
    x: np.ndarray, y: np.ndarray, theta: np.ndarray, v: np.ndarray, omega: np.ndarray, dt_s: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vectorised `integrate_unicycle` over arrays of poses and commands (broadcast together).

    Args:
        x: Start positions along X in [m].
        y: Start positions along Y in [m].
        theta: Start headings in [rad].
        v: Linear velocities in [m/s].
        omega: Angular velocities in [rad/s].
        dt_s: Duration in [s].

    Returns:
        End positions x, y in [m] and headings in [rad] (not wrapped).
    """
    dtheta = np.asarray(omega, dtype=float) * dt_s
    distance = np.asarray(v, dtype=float) * dt_s
    straight = np.abs(dtheta) < STRAIGHT_LINE_THRESHOLD_RAD
    # Chord of the arc: length 2 R sin(dtheta/2) = distance * sinc(dtheta/2), along theta + dtheta/2.
    half = 0.5 * dtheta
    safe_half = np.where(straight, 1.0, half)
    chord = np.where(straight, distance, distance * np.sin(safe_half) / safe_half)
    heading = np.asarray(theta, dtype=float) + half
    return x + chord * np.cos(heading), y + chord * np.sin(heading), theta + dtheta


def unicycle_arc(x: float, y: float, theta: float, v: float, omega: float, dt_s: float) -> tuple[float, float, float]:
    """`integrate_unicycle_batch` for one pose, in scalars [m, rad] (the predictor's; a test holds them equal)."""
    dtheta = omega * dt_s
    distance = v * dt_s
    half = 0.5 * dtheta
    chord = distance if abs(dtheta) < STRAIGHT_LINE_THRESHOLD_RAD else distance * math.sin(half) / half
    heading = theta + half
    return x + chord * math.cos(heading), y + chord * math.sin(heading), theta + dtheta
