"""The SQP iterations of `ProxsuiteSQP` in Python: the path taken when the compiled kernel is not built.

This is the loop the compiled kernel (``methods/ik/sqp_kernel.cpp``) replaced (commit bd44221),
restored as it was, with the kernel's three guards against non-finite terms added. Both take
the same `SqpSettings` and give the same iterates: the recording test
(``tests/methods/ik/test_sqp_reference.py``) holds each of them to the recording of this loop.
It is four to five times slower per solve than the kernel (README: the IK speeds).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from proxsuite import proxqp

from methods.ik.arm_model import ArmModel

__all__ = ["SqpPythonLoop", "SqpSettings"]

_SOLVED = proxqp.QPSolverOutput.PROXQP_SOLVED
_PITCH_ROW = np.array([0.0, 1.0, 1.0, 1.0])
#: A leader iterate this close to its target needs no further step [m].
_EXACT_M = 1e-9
#: Largest number of step halvings in the merit line search.
_MAX_HALVINGS = 8


@dataclass(frozen=True)
class SqpSettings:
    """The SQP loop's settings, the fields of the compiled kernel's ``Settings`` (see `ProxsuiteSQP`).

    Attributes:
        max_iterations: Largest number of SQP iterations per solve.
        load_tolerance_m: Follower load-length residual still feasible in [m].
        pitch_tolerance_rad: Gripper pitch residual still feasible in [rad].
        damping: Constant Levenberg-Marquardt term in [m^2/rad^2].
        residual_damping: Weight of the residual-scaled damping term in [1/rad^2].
        step_tolerance_rad: Estimated distance to the solution that stops a solve in [rad].
        qp_eps_abs: Absolute accuracy asked of ProxSuite.
        qp_max_iterations: ProxSuite iteration cap per QP.
        qp_rho: ProxSuite's primal proximal parameter.
        qp_mu_eq: ProxSuite's initial equality proximal parameter.
    """

    max_iterations: int
    load_tolerance_m: float
    pitch_tolerance_rad: float
    damping: float
    residual_damping: float
    step_tolerance_rad: float
    qp_eps_abs: float
    qp_max_iterations: int
    qp_rho: float
    qp_mu_eq: float


class SqpPythonLoop:
    """The SQP iterations between `IKProblem.build` and `IKProblem.result`, with the kernel's interface.

    Args:
        arm: Arm model (its Pinocchio kinematics).
        settings: The loop's settings.

    Attributes:
        settings: The settings the loop was built with.
    """

    def __init__(self, arm: ArmModel, settings: SqpSettings) -> None:
        self.arm = arm
        self.settings = settings
        self._eye = np.eye(4)
        self._hess = np.zeros((4, 4))
        self._hess_diag = self._hess.reshape(-1)[::5]  # a view: adds to the diagonal in place
        self._a = {1: _PITCH_ROW.reshape(1, 4).copy(), 2: np.vstack([_PITCH_ROW, np.zeros(4)])}
        self._b = {1: np.zeros(1), 2: np.zeros(2)}
        # one QP per problem kind, created here and only updated while solving
        self._qps = {n_eq: self._new_qp(n_eq, self._a[n_eq]) for n_eq in (1, 2)}
        self._results = {n_eq: qp.results for n_eq, qp in self._qps.items()}
        self._restore_qp = self._new_qp(0, None)

    def set_limits(self, lower: np.ndarray, upper: np.ndarray, velocity_limit: np.ndarray) -> None:
        """Joint limits [rad] and speed limits [rad/s] that `solve_step` builds its box from."""
        self._limits = (
            np.asarray(lower, dtype=float).tolist(),
            np.asarray(upper, dtype=float).tolist(),
            np.asarray(velocity_limit, dtype=float),
        )
        self._reach_dt_s, self._reach = math.nan, [math.nan] * 4

    def solve_step(
        self,
        target: np.ndarray,
        q_prev: np.ndarray,
        dt_s: float,
        follower: bool,
        leader: np.ndarray,
        length: float,
    ) -> tuple[np.ndarray, int, int]:
        """A whole solve from ``q_prev``, the kernel's ``solve_step``: box, clipped start, `solve`, clipped answer.

        The box is max(lower, q_prev - v dt) .. min(upper, q_prev + v dt), per joint in [rad], with
        the operands `IKProblem.build`, ``start`` and ``result`` pick on finite floats.

        Returns:
            (q [rad], iterations, code): code 0 solved and clipped; 1 the box is empty (q is
            ``q_prev``, nothing solved); 2 the iterate is not finite (q unclipped); 3 an input is
            not finite, or ``dt_s`` (follower: ``length``) not > 0 (q is ``q_prev``, nothing solved).
        """
        prev = q_prev.tolist()
        inputs = target.tolist() + prev + (leader.tolist() if follower else [])
        if not (
            _finite(inputs) and 0.0 < dt_s < math.inf
            and (not follower or 0.0 < length < math.inf)
        ):
            return q_prev, 0, 3
        lower, upper, velocity = self._limits
        if dt_s != self._reach_dt_s:  # one period in a trial: its rate box's half-widths once
            self._reach_dt_s, self._reach = dt_s, (velocity * dt_s).tolist()
        lo, hi, start = [], [], []
        for p, r, a, b in zip(prev, self._reach, lower, upper, strict=True):
            low, high = p - r, p + r
            low, high = (low if low > a else a), (high if high < b else b)
            if low > high:
                return q_prev, 0, 1
            lo.append(low)
            hi.append(high)
            start.append(_clip(p, low, high))
        q, iterations = self.solve(target, np.array(start), np.array(lo), np.array(hi), follower, leader, length)
        qs = q.tolist()
        if not _finite(qs):
            return q, iterations, 2
        return np.array([_clip(x, low, high) for x, low, high in zip(qs, lo, hi, strict=True)]), iterations, 0

    def solve(
        self,
        target: np.ndarray,
        q: np.ndarray,
        lo: np.ndarray,
        hi: np.ndarray,
        follower: bool,
        leader: np.ndarray,
        length: float,
    ) -> tuple[np.ndarray, int]:
        """SQP iterations from ``q`` inside [lo, hi].

        Args:
            target: End-effector target in the arm's base frame [m].
            q: Start joints, inside the box [rad].
            lo: Lower box bound (joint and rate limits) [rad].
            hi: Upper box bound [rad].
            follower: Whether the load-length equality applies.
            leader: The leader's end effector in the follower's base frame [m] (follower only).
            length: The load length to keep [m] (follower only).

        Returns:
            The last iterate [rad] and the number of iterations.
        """
        arm, s = self.arm, self.settings
        n_eq = 2 if follower else 1
        a, b, hess, hess_diag = self._a[n_eq], self._b[n_eq], self._hess, self._hess_diag
        length_row = a[1] if follower else None
        qp, res = self._qps[n_eq], self._results[n_eq]
        pitch_ok, length_ok = 0.1 * s.pitch_tolerance_rad, 0.1 * s.load_tolerance_m
        # violations below these count as zero in the merit, so QP round-off in the equalities
        # cannot outweigh a tiny objective and reject good steps
        pitch_floor, length_floor = 0.01 * pitch_ok, 0.01 * length_ok
        damping, residual_damping = s.damping, s.residual_damping
        pos, jac = arm.fk_jacobian(q)
        err = pos - target
        err2 = float(err @ err)
        qs = q.tolist()
        pitch = qs[1] + qs[2] + qs[3]
        dist = gap = 0.0
        to_leader = None
        if follower:
            to_leader = leader - pos
            dist = math.sqrt(float(to_leader @ to_leader))
            gap = dist - length
        # overflowing terms (a leader 1e30 m away) would only feed NaN to ProxSuite: return the start
        if not (math.isfinite(err2) and math.isfinite(gap)):
            return q, 0
        mu = 1.0
        step_tol = s.step_tolerance_rad
        last_step = 0.0
        iterations = 0
        while iterations < s.max_iterations:
            iterations += 1
            jac_t = jac.T
            np.dot(jac_t, jac, out=hess)
            # Levenberg-Marquardt damping grown with the squared residual (Sugihara 2011)
            hess_diag += damping + residual_damping * err2
            grad = jac_t @ err
            b[0] = -pitch
            l_box, u_box = lo - q, hi - q
            if follower:
                # d/dq ||leader - fk(q)|| = -(leader - fk)^T J / ||leader - fk||
                if dist > 1e-12:
                    np.dot(to_leader, jac, out=length_row)
                    length_row *= -1.0 / dist
                else:
                    length_row[:] = -jac[0]
                b[1] = -gap
                qp.update(H=hess, g=grad, A=a, b=b, l_box=l_box, u_box=u_box)
            else:
                qp.update(H=hess, g=grad, b=b, l_box=l_box, u_box=u_box)
            qp.solve()
            if res.info.status == _SOLVED:
                dq = res.x
                mu = max(mu, 1.5 * max(map(abs, res.y.tolist())) + 1e-3)
            else:
                dq = self._relaxed_step(qp, res, a, b, l_box, u_box)
            if not np.isfinite(dq).all():
                break
            # backtracking on the l1 merit 0.5 ||e||^2 + mu (|pitch| + |gap|); the Jacobian is
            # evaluated with each trial point so an accepted full step needs no second pass
            violation = (abs(pitch) if abs(pitch) > pitch_floor else 0.0) + (
                abs(gap) if abs(gap) > length_floor else 0.0
            )
            err2_old = err2
            merit0 = 0.5 * err2 + mu * violation
            slope = min(float(grad @ dq) - mu * violation, 0.0)
            step = max(map(abs, dq.tolist()))
            # a step below tolerance is taken as it is: at the solution round-off decides the
            # merit comparison and halving it would only waste evaluations
            tiny = step <= step_tol
            alpha = 1.0
            for _ in range(1 if tiny else _MAX_HALVINGS):
                q_new = q + dq if alpha == 1.0 else q + alpha * dq
                pos, jac = arm.fk_jacobian(q_new)
                err = pos - target
                err2 = float(err @ err)
                qs = q_new.tolist()
                pitch = qs[1] + qs[2] + qs[3]
                if follower:
                    to_leader = leader - pos
                    dist = math.sqrt(float(to_leader @ to_leader))
                    gap = dist - length
                if not (math.isfinite(err2) and math.isfinite(gap)):
                    return q, iterations  # the last finite iterate (no closing projection)
                violation_new = (abs(pitch) if abs(pitch) > pitch_floor else 0.0) + (
                    abs(gap) if abs(gap) > length_floor else 0.0
                )
                if tiny or 0.5 * err2 + mu * violation_new <= merit0 + 1e-4 * alpha * slope:
                    break
                alpha *= 0.5
            q = q_new
            if abs(pitch) <= pitch_ok and abs(gap) <= length_ok:
                if not follower and err2 <= _EXACT_M * _EXACT_M:
                    break
                # distance to the solution estimated from the contraction of full steps
                # (linear convergence: remaining ~ step * rate / (1 - rate))
                rate = min(step / last_step, 0.9) if alpha == 1.0 and last_step > 0.0 else 0.9
                remaining = (step * rate / (1.0 - rate)) if alpha == 1.0 else step
                # ... except while a leader's residual still collapses (quadratic convergence
                # onto a reachable target), where the next step is still worth taking
                if (tiny or remaining <= step_tol) and (follower or err2 > 0.25 * err2_old):
                    break
            last_step = alpha * step
        if follower and dist > 1e-12 and abs(gap) <= length_ok and abs(pitch) <= pitch_ok:
            # converged: only the last linearisation's round-off is left in the equalities
            q = _onto_equalities(q, pitch, gap, -(to_leader @ jac) / dist, lo, hi)
        return q, iterations

    def _relaxed_step(
        self,
        qp: proxqp.dense.QP,
        res: proxqp.Results,
        a: np.ndarray,
        b: np.ndarray,
        l_box: np.ndarray,
        u_box: np.ndarray,
    ) -> np.ndarray:
        """Step for a subproblem with no solution in the box: relax the equalities first.

        The least-violation right-hand side comes from min ||a dq - b||^2 + damping ||dq||^2
        over the box; the subproblem (H, g and bounds already loaded) is re-solved with that
        right-hand side, feasible by construction. Falls back to the restoration step itself
        if ProxSuite still fails.
        """
        rqp = self._restore_qp
        rqp.update(H=a.T @ a + self.settings.damping * self._eye, g=-(a.T @ b), l_box=l_box, u_box=u_box)
        rqp.solve()
        dq_restore = np.minimum(np.maximum(rqp.results.x, l_box), u_box)
        qp.update(A=a, b=a @ dq_restore)
        qp.solve()
        return res.x if res.info.status == _SOLVED else dq_restore

    def _new_qp(self, n_eq: int, a: np.ndarray | None) -> proxqp.dense.QP:
        s = self.settings
        qp = proxqp.dense.QP(4, n_eq, 0, True)
        qp.settings.eps_abs = s.qp_eps_abs
        qp.settings.eps_rel = 0.0
        qp.settings.max_iter = s.qp_max_iterations
        # the previous subproblem's solution is a poor guess for the next one (measured slower);
        # the equality-constrained guess is cheap and independent of earlier failures
        qp.settings.initial_guess = proxqp.InitialGuess.EQUALITY_CONSTRAINED_INITIAL_GUESS
        qp.settings.verbose = False
        qp.settings.default_rho = s.qp_rho
        qp.settings.default_mu_eq = s.qp_mu_eq
        b = None if a is None else np.zeros(n_eq)
        ones = np.ones(4)
        qp.init(self._eye, np.zeros(4), a, b, None, None, None, -ones, ones)
        return qp


def _onto_equalities(
    q: np.ndarray, pitch: float, gap: float, length_row: np.ndarray, lo: np.ndarray, hi: np.ndarray
) -> np.ndarray:
    """A closing Newton projection of the follower's iterate onto both linearised equalities.

    The SQP stops with the load-length gap its last linearisation left, ~1e-8 m; the
    minimum-norm step dq = A^T (A A^T)^-1 (-[pitch, gap]), A = [[0 1 1 1], grad_c], takes it
    to round-off at the cost of a 2x2 solve. The step is of the gap's size (~1e-8 rad), so
    the objective moves by far less than the solvers' agreement. Skipped if it would leave
    the box.
    """
    g = length_row.tolist()
    pg = g[1] + g[2] + g[3]
    gg = g[0] * g[0] + g[1] * g[1] + g[2] * g[2] + g[3] * g[3]
    det = 3.0 * gg - pg * pg
    if det <= 1e-12 * gg:
        return q
    u = (-gg * pitch + pg * gap) / det
    w = (-3.0 * gap + pg * pitch) / det
    q_new = q + w * length_row
    q_new[1:] += u
    if (q_new < lo).any() or (q_new > hi).any():
        return q
    return q_new


def _clip(x: float, lo: float, hi: float) -> float:
    """min(max(x, lo), hi): np.minimum(np.maximum(x, lo), hi)'s operand on finite floats."""
    x = lo if lo > x else x
    return hi if hi < x else x


def _finite(values: list[float]) -> bool:
    """Whether every value is finite: one sum (NaN and inf propagate), entry by entry only if it overflows."""
    total = sum(values)
    return total - total == 0.0 or (not math.isnan(total) and all(math.isfinite(x) for x in values))
