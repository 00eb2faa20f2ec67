"""The outcome of one inverse-kinematics solve."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["IKStatus", "IKResult"]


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


@dataclass(frozen=True)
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
