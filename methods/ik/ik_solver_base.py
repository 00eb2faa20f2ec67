"""What the IK solvers share: building the leader's or the follower's problem, timing the solve."""

from __future__ import annotations

import time
from abc import ABC, abstractmethod

import numpy as np

from methods.ik.arm_model import ArmModel
from methods.ik.ik_problem import IKProblem
from methods.ik.ik_solver import IKResult

__all__ = ["IKSolverBase"]


class IKSolverBase(ABC):
    """Implements `IKSolver` on top of one method, ``_solve(problem, start)``, per solver."""

    arm: ArmModel

    def solve_leader(self, target_base: np.ndarray, q_prev: np.ndarray, dt_s: float) -> IKResult:
        """Solve the leader's problem (paper eqs. 3-5); see `IKSolver.solve_leader`."""
        start = time.perf_counter()
        return self._solve(IKProblem.build(self.arm, target_base, q_prev, dt_s), start)

    def solve_follower(
        self,
        target_base: np.ndarray,
        leader_ee_base: np.ndarray,
        load_length_m: float,
        q_prev: np.ndarray,
        dt_s: float,
    ) -> IKResult:
        """Solve the follower's problem (paper eqs. 10-13); see `IKSolver.solve_follower`."""
        start = time.perf_counter()
        problem = IKProblem.build(self.arm, target_base, q_prev, dt_s, leader_ee_base, load_length_m)
        return self._solve(problem, start)

    @abstractmethod
    def _solve(self, problem: IKProblem, start: float) -> IKResult:
        """Solve ``problem``; ``start`` is the `time.perf_counter` reading when the call began."""
