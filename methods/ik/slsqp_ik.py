"""Reference leader-follower IK: the same problem handed to scipy's SLSQP with analytic gradients."""

from __future__ import annotations

import math
import time

import numpy as np
from scipy.optimize import Bounds, minimize

from methods.errors import check_in_range, check_positive
from methods.ik.arm_model import ArmModel
from methods.ik.ik_problem import IKProblem
from methods.ik.ik_solver import IKResult
from methods.ik.ik_solver_base import IKSolverBase
from methods.ik.ik_tolerances import IKTolerances

__all__ = ["SlsqpIK"]

_PITCH_ROW = np.array([0.0, 1.0, 1.0, 1.0])


class SlsqpIK(IKSolverBase):
    """min 0.5 ||fk(q) - target||^2 with scipy.optimize.minimize(method="SLSQP").

    Bounds are the intersection of the joint limits and the rate box around q_prev; the
    gripper-pitch and (follower) load-length equalities are passed with their analytic
    Jacobians; the objective gradient is J^T e from the Pinocchio Jacobian. The start point
    is q_prev clipped into the bounds. Results are judged by the same `IKProblem.result`
    rules as `ProxsuiteSQP`, so both report feasibility identically.

    Args:
        arm: Arm model (kinematics and limits).
        max_iterations: SLSQP iteration cap per solve.
        tolerance_m: Leader target residual still counted as solved in [m].
        load_tolerance_m: Follower load-length residual still feasible in [m] (<= 1e-6).
        pitch_tolerance_rad: Gripper pitch residual still feasible in [rad].
        ftol: SLSQP's ``ftol`` (precision goal on the objective, in [m^2]).
    """

    def __init__(
        self,
        arm: ArmModel,
        max_iterations: int = 100,
        tolerance_m: float = 1e-4,
        load_tolerance_m: float = 1e-7,
        pitch_tolerance_rad: float = 1e-7,
        ftol: float = 1e-16,
    ) -> None:
        self.arm = arm
        self.max_iterations = int(check_in_range("max_iterations", max_iterations, 1, 100_000))
        self.tolerances = IKTolerances(tolerance_m, load_tolerance_m, pitch_tolerance_rad)
        self.ftol = check_positive("ftol", ftol)

    def _solve(self, problem: IKProblem, start: float) -> IKResult:
        if problem.bounds_empty:
            return problem.result(self.arm, problem.q_prev, self.tolerances, 0, time.perf_counter() - start)
        arm, target = self.arm, problem.target

        def objective(q: np.ndarray) -> tuple[float, np.ndarray]:
            pos, jac = arm.fk_jacobian(q)
            err = pos - target
            return 0.5 * float(err @ err), jac.T @ err

        constraints = [
            {"type": "eq", "fun": lambda q: np.array([q[1] + q[2] + q[3]]), "jac": lambda q: _PITCH_ROW[None, :]}
        ]
        if problem.leader_ee is not None:
            leader, length = problem.leader_ee, problem.load_length_m

            def gap(q: np.ndarray) -> np.ndarray:
                diff = leader - arm.fk(q)
                return np.array([math.sqrt(float(diff @ diff)) - length])

            def gap_jac(q: np.ndarray) -> np.ndarray:
                pos, jac = arm.fk_jacobian(q)
                diff = leader - pos
                dist = max(math.sqrt(float(diff @ diff)), 1e-12)
                return (-(diff @ jac) / dist)[None, :]

            constraints.append({"type": "eq", "fun": gap, "jac": gap_jac})
        out = minimize(
            objective,
            problem.start(),
            jac=True,
            method="SLSQP",
            bounds=Bounds(problem.box_lower, problem.box_upper),
            constraints=constraints,
            options={"maxiter": self.max_iterations, "ftol": self.ftol},
        )
        return problem.result(arm, out.x, self.tolerances, int(out.nit), time.perf_counter() - start)
