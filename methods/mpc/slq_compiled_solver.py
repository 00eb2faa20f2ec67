"""The SLQ iterations on the compiled kernel, with `SlqPythonSolver`'s interface; several robots in one call."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from methods.mpc.slq_kernel_path import kernel_module
from methods.mpc.slq_python_solver import SlqPythonSolver
from methods.mpc.slq_solution import SlqSolution, SlqTrace


class SlqCompiledSolver:
    """One robot's SLQ problem in ``methods.mpc._slq_kernel``, built from the Python solver's terms.

    Args:
        terms: The problem as the Python path holds it (model, weights, barrier, boxes).
    """

    def __init__(self, terms: SlqPythonSolver) -> None:
        self.problem = kernel_module().SlqProblem(
            terms.model.dt_s, terms.model.kinematics.offsets, terms.q_weight, terms.r_weight,
            [float(w) for w in terms.stage_weights], terms.barrier.mu, terms.barrier.delta, terms.u_mid,
            terms.u_half, terms.q_mid, terms.q_half, terms.pitch_weight, terms.convergence_tolerance,
        )

    def solve(
        self, x0: np.ndarray, u_init: np.ndarray, reference: np.ndarray, iterations: int, lam: float,
        trace: bool = False,
    ) -> SlqSolution:
        """Run up to ``iterations`` SLQ iterations (as `SlqPythonSolver.solve`)."""
        return _solution(self.problem.solve(x0, u_init, reference, iterations, lam, trace))

    @staticmethod
    def solve_all(
        solvers: Sequence[SlqCompiledSolver],
        x0: Sequence[np.ndarray],
        u_init: Sequence[np.ndarray],
        reference: Sequence[np.ndarray],
        iterations: Sequence[int],
        lam: Sequence[float],
        trace: bool = False,
    ) -> list[SlqSolution]:
        """Each robot's period, all in one call into the kernel; the solutions in the robots' order."""
        problems = [s.problem for s in solvers]
        out = kernel_module().solve_all(problems, x0, u_init, reference, iterations, lam, trace)
        return [_solution(r) for r in out]


def _solution(raw: tuple) -> SlqSolution:
    xs, us, cost, lam, done, accepted, traced = raw
    return SlqSolution(xs, us, cost, lam, done, accepted, None if traced is None else SlqTrace(*traced))
