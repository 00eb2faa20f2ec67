"""The SLQ iterations of `SlqMpc` in Python and NumPy: the path where the compiled kernel is not built.

`methods/mpc/slq_kernel.cpp` runs the same iterations compiled; both are held to the recording
``tests/methods/mpc/data/slq_reference.npz`` of this loop. The cost, its quadratisation, the
Riccati pass and the line search are those of `SlqMpc`'s docstring.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import numpy as np

from methods.mpc.mobile_manipulator_model import INPUT_DIM, STATE_DIM, MobileManipulatorModel
from methods.mpc.relaxed_barrier import RelaxedBarrier
from methods.mpc.slq_solution import SlqSolution, SlqTrace

#: Step sizes tried by the forward line search.
LINE_SEARCH_STEPS = (1.0, 0.5, 0.25, 0.1)
#: Armijo's sufficient-decrease fraction of the predicted change.
ARMIJO = 1e-4
#: Bounds of the Levenberg-Marquardt term on Q_uu.
LAMBDA_MIN, LAMBDA_MAX = 1e-8, 1e6


@functools.cache
def _dposv() -> Callable[..., Any]:
    """LAPACK's ``dposv`` (Cholesky solve), imported on first use: scipy.linalg is needed by method=mpc only."""
    from scipy.linalg import lapack

    return lapack.dposv


class SlqPythonSolver:
    """One robot's SLQ problem over the horizon and its iterations.

    Args:
        model: The discrete model with its derivatives.
        q_weight: (3,) diagonal of Q on the end-effector error in [1/m^2].
        r_weight: (6,) diagonal of R on the inputs.
        stage_weights: (N,) factors w_t on Q (1, and the terminal scale at the last step).
        barrier: The relaxed barrier of the normalised margins.
        u_mid: (6,) middle of the input box; ``u_half`` (6,) its half widths.
        u_half: (6,) half widths of the input box.
        q_mid: (4,) middle of the joint box in [rad].
        q_half: (4,) half widths of the joint box in [rad].
        pitch_weight: Weight on (q2 + q3 + q4)^2 in [1/rad^2] (0: no term).
        convergence_tolerance: Relative predicted decrease below which the iterations stop.
    """

    def __init__(
        self,
        model: MobileManipulatorModel,
        q_weight: np.ndarray,
        r_weight: np.ndarray,
        stage_weights: np.ndarray,
        barrier: RelaxedBarrier,
        u_mid: np.ndarray,
        u_half: np.ndarray,
        q_mid: np.ndarray,
        q_half: np.ndarray,
        pitch_weight: float,
        convergence_tolerance: float,
    ) -> None:
        self.model = model
        self.q_weight, self.r_weight, self.stage_weights = q_weight, r_weight, stage_weights
        self.barrier = barrier
        self.u_mid, self.u_half, self.q_mid, self.q_half = u_mid, u_half, q_mid, q_half
        self.pitch_weight = float(pitch_weight)
        self.convergence_tolerance = float(convergence_tolerance)
        self._pitch = np.zeros(STATE_DIM)
        self._pitch[4:7] = 1.0

    def solve(
        self, x0: np.ndarray, u_init: np.ndarray, reference: np.ndarray, iterations: int, lam: float,
        trace: bool = False,
    ) -> SlqSolution:
        """Run up to ``iterations`` SLQ iterations from ``u_init`` (N, 6), state ``x0`` (7,), LM term ``lam``."""
        us = np.array(u_init, dtype=float)
        xs = self.rollout(x0, us)
        cost = self.cost(xs, us, reference)
        accepted = done = 0
        iterates: list[tuple[np.ndarray, np.ndarray, float]] = []
        for _ in range(iterations):
            done += 1
            if trace:
                iterates.append((xs, us, cost))
            terms = self.quadratise(xs, us, reference)
            gains = self.backward(xs, us, terms, lam)
            if gains is None:
                lam = min(lam * 10.0, LAMBDA_MAX)
                continue
            k_ff, k_fb, dv1, dv2 = gains
            if -dv1 <= max(self.convergence_tolerance * abs(cost), 1e-12):
                break
            step = self.line_search(x0, xs, us, k_ff, k_fb, dv1, dv2, reference, cost)
            if step is None:
                lam = min(lam * 10.0, LAMBDA_MAX)
                continue
            xs, us, cost = step
            accepted += 1
            lam = max(lam / 10.0, LAMBDA_MIN)
        traced = None
        if trace:
            iterates.append((xs, us, cost))
            traced = SlqTrace(np.stack([i[0] for i in iterates]), np.stack([i[1] for i in iterates]),
                              np.array([i[2] for i in iterates]))
        return SlqSolution(xs, us, cost, lam, done, accepted, traced)

    def rollout(self, x0: np.ndarray, us: np.ndarray) -> np.ndarray:
        """Open-loop states (N + 1, 7) from ``x0`` under inputs ``us`` (N, 6)."""
        xs = np.empty((us.shape[0] + 1, STATE_DIM))
        xs[0] = x0
        for t in range(us.shape[0]):
            xs[t + 1] = self.model.step(xs[t], us[t])
        return xs

    def cost(self, xs: np.ndarray, us: np.ndarray, reference: np.ndarray) -> float:
        """Total cost J of a trajectory (states (N + 1, 7), inputs (N, 6), reference (N, 3))."""
        ee, _ = self.model.end_effector(xs[1:], jacobian=False)
        err = ee - reference
        total = float(np.sum(self.stage_weights * np.einsum("ti,i,ti->t", err, self.q_weight, err)))
        total += float(np.einsum("ti,i,ti->", us, self.r_weight, us))
        total += self.barrier.box_value((us - self.u_mid) / self.u_half, -1.0, 1.0)
        total += self.barrier.box_value((xs[1:, 3:] - self.q_mid) / self.q_half, -1.0, 1.0)
        if self.pitch_weight > 0.0:
            total += self.pitch_weight * float(np.sum(np.sum(xs[1:, 4:7], axis=1) ** 2))
        return total

    def quadratise(self, xs: np.ndarray, us: np.ndarray, reference: np.ndarray) -> dict[str, np.ndarray]:
        """Gradients and (Gauss-Newton) Hessians of the cost along a trajectory.

        Returns:
            ``lx`` (N + 1, 7) and ``lxx`` (N + 1, 7, 7) of the state terms (row 0 is zero: x_0 is
            fixed), ``lu`` (N, 6) and ``luu`` (N, 6) (the input Hessian is diagonal).
        """
        n = us.shape[0]
        ee, jac = self.model.end_effector(xs[1:])
        err = ee - reference
        wq = self.stage_weights[:, None] * self.q_weight[None, :]
        lx = np.zeros((n + 1, STATE_DIM))
        lxx = np.zeros((n + 1, STATE_DIM, STATE_DIM))
        wjac = wq[:, :, None] * jac
        lx[1:] = 2.0 * np.einsum("tij,ti->tj", wjac, err)
        lxx[1:] = 2.0 * np.einsum("tij,tik->tjk", jac, wjac)
        qb = self.barrier.box((xs[1:, 3:] - self.q_mid) / self.q_half, -1.0, 1.0)
        lx[1:, 3:] += qb.gradient / self.q_half
        idx = np.arange(3, STATE_DIM)
        lxx[1:, idx, idx] += qb.hessian / self.q_half**2
        if self.pitch_weight > 0.0:
            pitch = np.sum(xs[1:, 4:7], axis=1)
            lx[1:] += 2.0 * self.pitch_weight * pitch[:, None] * self._pitch
            lxx[1:] += 2.0 * self.pitch_weight * np.outer(self._pitch, self._pitch)
        ub = self.barrier.box((us - self.u_mid) / self.u_half, -1.0, 1.0)
        lu = 2.0 * self.r_weight * us + ub.gradient / self.u_half
        luu = 2.0 * self.r_weight + ub.hessian / self.u_half**2
        return {"lx": lx, "lxx": lxx, "lu": lu, "luu": luu}

    def backward(
        self, xs: np.ndarray, us: np.ndarray, terms: dict[str, np.ndarray], lam: float
    ) -> tuple[np.ndarray, np.ndarray, float, float] | None:
        """Riccati recursion: feedforward k (N, 6), feedback K (N, 6, 7), expected-change terms.

        With z = (dx, du) and F_t = [A_t B_t], the stage's Q-function is Q_zz = l_zz + F^T V_xx F,
        Q_z = l_z + F^T V_x; then K = -Q_uu^-1 Q_ux, k = -Q_uu^-1 Q_u (Cholesky of Q_uu + lam I)
        and V_x = Q_x + Q_ux^T k, V_xx = Q_xx + Q_ux^T K. None: Q_uu + lam I is not positive
        definite at some step, or a gain is not finite.
        """
        n = us.shape[0]
        nx, nz = STATE_DIM, STATE_DIM + INPUT_DIM
        dposv = _dposv()
        a_mat, b_mat = self.model.linearise(xs[:-1], us)
        f_mat = np.concatenate([a_mat, b_mat], axis=2)
        f_tr = np.ascontiguousarray(np.transpose(f_mat, (0, 2, 1)))
        lz = np.concatenate([terms["lx"][:n], terms["lu"]], axis=1)
        lzz = np.zeros((n, nz, nz))
        lzz[:, :nx, :nx] = terms["lxx"][:n]
        diag = np.arange(nx, nz)
        lzz[:, diag, diag] = terms["luu"]
        luu_reg = np.zeros((n, INPUT_DIM, INPUT_DIM))
        luu_reg[:, np.arange(INPUT_DIM), np.arange(INPUT_DIM)] = lam
        k_ff = np.empty((n, INPUT_DIM))
        k_fb = np.empty((n, INPUT_DIM, nx))
        q_u = np.empty((n, INPUT_DIM))
        q_uu = np.empty((n, INPUT_DIM, INPUT_DIM))
        vx = terms["lx"][n].copy()
        vxx = terms["lxx"][n].copy()
        rhs = np.empty((INPUT_DIM, nx + 1))
        for t in range(n - 1, -1, -1):
            ft_vxx = f_tr[t] @ vxx
            qzz = ft_vxx @ f_mat[t] + lzz[t]
            qz = f_tr[t] @ vx + lz[t]
            rhs[:, :nx] = qzz[nx:, :nx]
            rhs[:, nx] = qz[nx:]
            _, sol, info = dposv(qzz[nx:, nx:] + luu_reg[t], rhs)
            if info != 0:
                return None
            k_fb[t] = -sol[:, :nx]
            k_ff[t] = -sol[:, nx]
            q_u[t] = qz[nx:]
            q_uu[t] = qzz[nx:, nx:]
            qux_t = qzz[:nx, nx:]
            vx = qz[:nx] + qux_t @ k_ff[t]
            vxx = qzz[:nx, :nx] + qux_t @ k_fb[t]
            vxx = 0.5 * (vxx + vxx.T)
        if not (np.all(np.isfinite(k_ff)) and np.all(np.isfinite(k_fb))):
            return None
        dv1 = float(np.einsum("ti,ti->", k_ff, q_u))
        dv2 = 0.5 * float(np.einsum("ti,tij,tj->", k_ff, q_uu, k_ff))
        return k_ff, k_fb, dv1, dv2

    def line_search(
        self,
        x0: np.ndarray,
        xs: np.ndarray,
        us: np.ndarray,
        k_ff: np.ndarray,
        k_fb: np.ndarray,
        dv1: float,
        dv2: float,
        reference: np.ndarray,
        cost: float,
    ) -> tuple[np.ndarray, np.ndarray, float] | None:
        """Closed-loop forward rollouts with shrinking steps; the first with Armijo decrease wins."""
        n = us.shape[0]
        step_fn = self.model.step
        for alpha in LINE_SEARCH_STEPS:
            new_x = np.empty_like(xs)
            new_u = np.empty_like(us)
            new_x[0] = x0
            for t in range(n):
                new_u[t] = us[t] + alpha * k_ff[t] + k_fb[t] @ (new_x[t] - xs[t])
                new_x[t + 1] = step_fn(new_x[t], new_u[t])
            new_cost = self.cost(new_x, new_u, reference)
            expected = -(alpha * dv1 + alpha * alpha * dv2)
            if np.isfinite(new_cost) and cost - new_cost >= ARMIJO * expected and new_cost < cost:
                return new_x, new_u, new_cost
        return None
