"""One leader or follower IK problem: target, bounds and equalities, and how to judge an answer."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from methods.errors import ConfigError, IKError
from methods.ik.arm_model import ArmModel
from methods.ik.ik_solver import IKResult, IKStatus
from methods.ik.ik_tolerances import IKTolerances

__all__ = ["IKProblem"]


@dataclass(frozen=True)
class IKProblem:
    """min ||fk(q) - target||^2 s.t. box_lower <= q <= box_upper, pitch(q) = 0 [, load length].

    Attributes:
        target: (3,) desired end-effector position in the base frame in [m].
        q_prev: (4,) previous joint angles in [rad].
        box_lower: (4,) max(joint lower limit, q_prev - velocity_limit * dt) in [rad].
        box_upper: (4,) min(joint upper limit, q_prev + velocity_limit * dt) in [rad].
        leader_ee: (3,) leader end effector in the base frame in [m], or ``None`` for the leader.
        load_length_m: Required ||leader_ee - fk(q)|| in [m]; NaN for the leader.
        bounds_empty: Whether some joint's limits and rate box do not intersect (derived).
    """

    target: np.ndarray
    q_prev: np.ndarray
    box_lower: np.ndarray
    box_upper: np.ndarray
    leader_ee: np.ndarray | None = None
    load_length_m: float = math.nan
    bounds_empty: bool = field(init=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "bounds_empty", bool((self.box_lower > self.box_upper).any()))

    @classmethod
    def build(
        cls,
        arm: ArmModel,
        target_base: np.ndarray,
        q_prev: np.ndarray,
        dt_s: float,
        leader_ee_base: np.ndarray | None = None,
        load_length_m: float | None = None,
    ) -> IKProblem:
        """Check the inputs and intersect the joint limits with the rate box around ``q_prev``.

        Raises:
            IKError: A vector has the wrong shape or is not finite.
            ConfigError: ``dt_s`` or ``load_length_m`` is not > 0.
        """
        target = _finite_vector("target_base", target_base, 3)
        prev = _finite_vector("q_prev", q_prev, 4)
        if not (dt_s > 0.0 and math.isfinite(dt_s)):
            raise ConfigError("dt_s", f"must be > 0, got {dt_s!r}")
        reach = arm.velocity_limit * dt_s
        lower = np.maximum(arm.lower, prev - reach)
        upper = np.minimum(arm.upper, prev + reach)
        if leader_ee_base is None:
            return cls(target, prev, lower, upper)
        leader = _finite_vector("leader_ee_base", leader_ee_base, 3)
        if load_length_m is None or not (load_length_m > 0.0 and math.isfinite(load_length_m)):
            raise ConfigError("load_length_m", f"must be > 0, got {load_length_m!r}")
        return cls(target, prev, lower, upper, leader, float(load_length_m))

    @property
    def is_follower(self) -> bool:
        """Whether the load-length equality is part of the problem."""
        return self.leader_ee is not None

    def start(self) -> np.ndarray:
        """Warm start: ``q_prev`` clipped into the box (a fresh array) in [rad]."""
        return np.minimum(np.maximum(self.q_prev, self.box_lower), self.box_upper)

    def result(
        self,
        arm: ArmModel,
        q: np.ndarray,
        tolerances: IKTolerances,
        iterations: int,
        solve_time_s: float,
    ) -> IKResult:
        """Judge an iterate: clip it into the box, compute residuals, decide feasibility.

        Args:
            arm: The arm model.
            q: (4,) iterate in [rad].
            tolerances: Acceptance thresholds.
            iterations: Outer iterations used.
            solve_time_s: Wall time spent in [s].
        """
        status = None
        if not math.isfinite(float(q @ q)) and not np.isfinite(q).all():
            # NaN passes every comparison below as "within tolerance": never judge it
            q, status = self.start(), IKStatus.NUMERICAL_FAILURE
        q = np.minimum(np.maximum(q, self.box_lower), self.box_upper)
        if self.bounds_empty:
            # a joint outside its limits by more than one step: move it the full step back
            empty = self.box_lower > self.box_upper
            toward = np.where(self.q_prev > arm.upper, self.box_lower, self.box_upper)
            q = np.where(empty, toward, q)
            status = IKStatus.EMPTY_BOUNDS
        pos = arm.fk(q)
        diff = pos - self.target
        target_res = math.sqrt(float(diff @ diff))
        qs = q.tolist()
        pitch_res = abs(qs[1] + qs[2] + qs[3])
        load_res = math.nan
        if self.leader_ee is not None:
            to_leader = self.leader_ee - pos
            load_res = abs(math.sqrt(float(to_leader @ to_leader)) - self.load_length_m)
        if status is None:
            if pitch_res > tolerances.pitch_rad or load_res > tolerances.load_length_m:
                status = IKStatus.EQUALITY_INFEASIBLE
            elif self.leader_ee is None and target_res > tolerances.target_m:
                status = IKStatus.TARGET_OUT_OF_REACH
            else:
                status = IKStatus.SOLVED
        return IKResult(
            q=q,
            position=pos,
            target_residual_m=target_res,
            load_length_residual_m=load_res,
            pitch_residual_rad=pitch_res,
            iterations=int(iterations),
            solve_time_s=float(solve_time_s),
            feasible=status == IKStatus.SOLVED,
            status=status,
        )


def _finite_vector(name: str, value: np.ndarray, size: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.shape != (size,):
        raise IKError(f"{name} must have shape ({size},), got {arr.shape}")
    # one dot product instead of isfinite + all: NaN and inf propagate into it (an overflow to
    # inf of huge finite entries falls through to the full check)
    if not math.isfinite(float(arr @ arr)) and not np.all(np.isfinite(arr)):
        raise IKError(f"{name} must be finite, got {arr}")
    return arr
