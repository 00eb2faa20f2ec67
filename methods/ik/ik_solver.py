"""The interface every leader-follower IK solver implements, and what one solve returns (`IKResult`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from methods.ik.arm_model import ArmModel
from methods.quick_init import quick_init

__all__ = ["IKResult", "IKSolver", "IKStatus"]


class IKStatus:
    """Status strings an `IKResult` carries (plain strings, so they log as text)."""

    #: Every constraint met; for the leader, the target reached within tolerance.
    SOLVED = "solved"
    #: Constraints met, but the leader's target residual exceeds the tolerance.
    TARGET_OUT_OF_REACH = "target_out_of_reach"
    #: An equality (gripper pitch, load length) could not be met within the bounds.
    EQUALITY_INFEASIBLE = "equality_infeasible"
    #: The joint limits and the rate box around q_prev do not intersect.
    EMPTY_BOUNDS = "empty_bounds"
    #: The solver's iterate is not finite (NaN or inf); the result holds q_prev clipped into the box.
    NUMERICAL_FAILURE = "numerical_failure"


@quick_init
@dataclass(frozen=True, slots=True)
class IKResult:
    """Joint solution of one leader or follower IK problem, with its residuals.

    Attributes:
        q: (4,) joint angles in [rad]; the best iterate even when not feasible.
        position: (3,) end-effector position fk(q) in the solving robot's base frame in [m].
        target_residual_m: ||fk(q) - target|| in [m].
        load_length_residual_m: | ||leader_ee - fk(q)|| - load_length | in [m]; NaN for the leader.
        pitch_residual_rad: |q2 + q3 + q4| in [rad].
        iterations: Outer (SQP or SLSQP) iterations used.
        solve_time_s: Wall time of the solve in [s].
        feasible: Whether ``q`` satisfies every constraint to tolerance (and, for the leader,
            reaches the target within tolerance).
        status: One of the `IKStatus` strings.
    """

    q: np.ndarray
    position: np.ndarray
    target_residual_m: float
    load_length_residual_m: float
    pitch_residual_rad: float
    iterations: int
    solve_time_s: float
    feasible: bool
    status: str


@runtime_checkable
class IKSolver(Protocol):
    """Position IK of one arm with a horizontal gripper, within joint and per-step rate limits.

    Every point is in the solving robot's base_footprint frame. Both problems minimise
    ||fk(q) - target||^2 subject to lower <= q <= upper, |q - q_prev| <= velocity_limit * dt_s
    and q2 + q3 + q4 = 0; the follower adds ||leader_ee - fk(q)|| = load_length_m.
    """

    arm: ArmModel

    def solve_leader(self, target_base: np.ndarray, q_prev: np.ndarray, dt_s: float) -> IKResult:
        """Solve the leader's problem (paper eqs. 3-5).

        Args:
            target_base: (3,) desired end-effector position in [m].
            q_prev: (4,) joint angles at the previous step in [rad] (rate-box centre, warm start).
            dt_s: Control period in [s].
        """
        ...

    def solve_follower(
        self,
        target_base: np.ndarray,
        leader_ee_base: np.ndarray,
        load_length_m: float,
        q_prev: np.ndarray,
        dt_s: float,
    ) -> IKResult:
        """Solve the follower's problem (paper eqs. 10-13).

        Args:
            target_base: (3,) desired end-effector position in [m].
            leader_ee_base: (3,) the leader's estimated end-effector position in [m].
            load_length_m: Rod length, the required ee-to-ee distance in [m].
            q_prev: (4,) joint angles at the previous step in [rad].
            dt_s: Control period in [s].
        """
        ...
