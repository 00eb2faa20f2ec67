"""The tuning of SLQ MPC (``method=mpc``): one frozen settings object that checks its own keys."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from methods.errors import ConfigError, check_non_negative, check_positive

#: Inputs of the whole-body model: (v, omega, qdot1..qdot4).
INPUT_COUNT = 6


@dataclass(frozen=True)
class MpcSettings:
    """``method=mpc``: the horizon, weights, iteration budget and reference of SLQ MPC.

    The values live in ``conf/method/mpc.yaml``; the robot's limits come from the ``robot`` group.

    Attributes:
        horizon: Number of steps N of the horizon (>= 1).
        q_weight: Diagonal of Q on the (x, y, z) end-effector error in [1/m^2] (1 or 3 values).
        r_weight: Diagonal of R on (v, omega, qdot1..4) (1 or 6 values).
        terminal_scale: Factor w_N on Q at the last step of the horizon.
        barrier_mu: Relaxed-barrier weight mu.
        barrier_delta: Relaxation margin delta of the normalised margins, in (0, 1).
        iterations: SLQ iterations per control period (warm-started, >= 1).
        cold_start_iterations: SLQ iterations of the first period after ``reset`` (>= 1).
        convergence_tolerance: A period's iterations stop when the predicted relative cost
            decrease is below this (0: always the full budget).
        nominal_speed_mps: Speed of r(t) along the waypoints in [m/s].
        synchronised_reference: Both robots' waypoint i is due at the same time (the object's
            trajectory), the longer path moving at ``nominal_speed_mps``.
        pitch_weight: Weight on the squared gripper pitch (q2 + q3 + q4)^2 in [1/rad^2]; 0 = the paper.
        finish_tolerance_m: A robot has finished when r(t) has ended and its ee is this close to
            the last waypoint in [m].
        v_max_mps: Limit on |v| in [m/s], at most the robot's ``max_linear_mps``; None = the robot's.
        omega_max_radps: Limit on |omega| in [rad/s], at most the robot's; None = the robot's.

    Raises:
        ConfigError: (key unprefixed) A count below 1, a weight or limit not positive, a shape mismatch;
            (key ``LF_SLQ_KERNEL``) that variable's value is not allowed, or asks for a kernel not built.
    """

    horizon: int
    q_weight: Sequence[float]
    r_weight: Sequence[float]
    terminal_scale: float
    barrier_mu: float
    barrier_delta: float
    iterations: int
    cold_start_iterations: int
    convergence_tolerance: float
    nominal_speed_mps: float
    synchronised_reference: bool
    pitch_weight: float
    finish_tolerance_m: float
    v_max_mps: float | None = None
    omega_max_radps: float | None = None

    def __post_init__(self) -> None:
        for key in ("horizon", "iterations", "cold_start_iterations"):
            count(key, getattr(self, key))
        diagonal("q_weight", self.q_weight, 3)
        diagonal("r_weight", self.r_weight, INPUT_COUNT)
        for key in ("terminal_scale", "barrier_mu", "barrier_delta", "nominal_speed_mps", "finish_tolerance_m"):
            check_positive(key, getattr(self, key))
        if self.barrier_delta >= 1.0:
            raise ConfigError("barrier_delta", f"must be < 1 (margins are normalised), got {self.barrier_delta!r}")
        check_non_negative("pitch_weight", self.pitch_weight)
        check_non_negative("convergence_tolerance", self.convergence_tolerance)
        if not isinstance(self.synchronised_reference, bool):
            raise ConfigError("synchronised_reference", f"must be true or false, got {self.synchronised_reference!r}")
        for key in ("v_max_mps", "omega_max_radps"):
            if getattr(self, key) is not None:
                check_positive(key, getattr(self, key))
        from methods.mpc.slq_kernel_path import slq_path

        slq_path()  # LF_SLQ_KERNEL valid, and a kernel it insists on built: checked with the keys, not mid-trial

    def input_limits(self, max_linear_mps: float, max_angular_radps: float) -> tuple[float, float]:
        """The (|v| [m/s], |omega| [rad/s]) limits the MPC keeps: its own, or the robot's where unset.

        Raises:
            ConfigError: ``v_max_mps`` or ``omega_max_radps`` above the robot's limit.
        """
        return (
            _at_most("v_max_mps", self.v_max_mps, max_linear_mps, "robot.max_linear_mps"),
            _at_most("omega_max_radps", self.omega_max_radps, max_angular_radps, "robot.max_angular_radps"),
        )


def _at_most(key: str, value: float | None, limit: float, limit_key: str) -> float:
    if value is None:
        return float(limit)
    if value > limit:
        raise ConfigError(key, f"must be <= {limit_key} = {limit}, got {value!r}")
    return float(value)


def count(key: str, value: int) -> int:
    """Return ``value`` if it is an integer >= 1, else raise `ConfigError` naming ``key``."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ConfigError(key, f"must be an integer >= 1, got {value!r}")
    return int(value)


def diagonal(key: str, value: float | Sequence[float] | np.ndarray, size: int) -> np.ndarray:
    """A positive diagonal of ``size`` entries from a scalar or ``size`` values, or `ConfigError`."""
    try:
        arr = np.array(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ConfigError(key, f"must be a scalar or {size} numbers, got {value!r}") from None
    if arr.size == 1:
        arr = np.full(size, arr[0])
    if arr.shape != (size,):
        raise ConfigError(key, f"must be a scalar or {size} values, got {np.shape(value)}")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        raise ConfigError(key, f"must be positive, got {arr.tolist()}")
    return arr
