"""Leader-follower IK as a sequential QP: Pinocchio kinematics, ProxSuite box-constrained QPs."""

from __future__ import annotations

import math
import time

import numpy as np
from proxsuite import proxqp

from methods.errors import check_in_range, check_non_negative, check_positive
from methods.ik.arm_model import ArmModel
from methods.ik.ik_problem import IKProblem
from methods.ik.ik_result import IKResult
from methods.ik.ik_solver_base import IKSolverBase
from methods.ik.ik_tolerances import IKTolerances

__all__ = ["ProxsuiteSQP"]

_SOLVED = proxqp.QPSolverOutput.PROXQP_SOLVED
_PITCH_ROW = np.array([0.0, 1.0, 1.0, 1.0])
#: A leader iterate this close to its target needs no further step [m].
_EXACT_M = 1e-9
#: Largest number of step halvings in the merit line search.
_MAX_HALVINGS = 8


class ProxsuiteSQP(IKSolverBase):
    """Gauss-Newton SQP with linearised equalities and joint/rate bounds as QP box constraints.

    Each iteration linearises the kinematics at q_k with Pinocchio (fk and the translational
    Jacobian J) and solves for the step dq::

        min_dq  0.5 dq^T (J^T J + lambda I) dq + (J^T e)^T dq,     e = fk(q_k) - target
        s.t.    [0 1 1 1] dq = -pitch(q_k)
                grad_c^T dq = -c(q_k)      (follower: c = ||leader_ee - fk(q)|| - load_length)
                box_lower - q_k <= dq <= box_upper - q_k

    with lambda = damping + residual_damping * ||e||^2, and one ProxSuite dense QP per problem
    kind (box_constraints=True), created once and re-used with ``update``. The SQP itself is
    warm-started from q_prev (clipped into the box). The step is accepted by backtracking on
    the l1 merit 0.5 ||e||^2 + mu (|pitch| + |c|), mu above the QP's multipliers. When a
    linearised QP has no solution inside the box, the equalities are relaxed to their
    least-violation values (a box-constrained least-squares QP), so the iterate moves towards
    feasibility and the result is reported infeasible if the equalities stay violated.

    A solve stops once the equalities hold to a tenth of their tolerances and either the
    leader is within 1e-9 m of its target, or the estimated distance to the solution (from
    the contraction of successive steps) is below ``step_tolerance_rad``. Feasibility is then
    judged by `IKProblem.result`, the same rules as for `SlsqpIK`. The follower's final iterate
    is first projected onto the two linearised equalities (`_onto_equalities`), which takes its
    load-length residual from the last linearisation's ~1e-8 m to round-off.

    Args:
        arm: Arm model (kinematics and limits).
        max_iterations: Largest number of SQP iterations per solve.
        tolerance_m: Leader target residual still counted as solved in [m].
        load_tolerance_m: Follower load-length residual still feasible in [m] (<= 1e-6).
        pitch_tolerance_rad: Gripper pitch residual still feasible in [rad].
        damping: Constant Levenberg-Marquardt term added to J^T J in [m^2/rad^2].
        residual_damping: Weight w of the residual-scaled term w ||e||^2 added to the damping
            in [1/rad^2] (Sugihara's choice is 1); it tames steps near singular configurations.
        step_tolerance_rad: Stop when the estimated distance to the solution (inf-norm) is
            below this in [rad].
        qp_eps_abs: Absolute accuracy asked of ProxSuite.
        qp_max_iterations: ProxSuite iteration cap per QP.
        qp_rho: ProxSuite's primal proximal parameter; ProxSuite's default 1e-6 is large next
            to the Hessian's small eigenvalues here and costs iterations.
        qp_mu_eq: ProxSuite's initial equality proximal parameter; smaller than its default
            1e-3 it meets the linearised equalities in about one ProxSuite iteration.
    """

    def __init__(
        self,
        arm: ArmModel,
        max_iterations: int = 20,
        tolerance_m: float = 1e-4,
        load_tolerance_m: float = 1e-7,
        pitch_tolerance_rad: float = 1e-7,
        damping: float = 1e-8,
        residual_damping: float = 1.0,
        step_tolerance_rad: float = 1e-5,
        qp_eps_abs: float = 1e-10,
        qp_max_iterations: int = 100,
        qp_rho: float = 1e-8,
        qp_mu_eq: float = 1e-5,
    ) -> None:
        self.arm = arm
        self.max_iterations = int(check_in_range("max_iterations", max_iterations, 1, 10_000))
        self.tolerances = IKTolerances(tolerance_m, load_tolerance_m, pitch_tolerance_rad)
        self.damping = check_positive("damping", damping)
        self.residual_damping = check_non_negative("residual_damping", residual_damping)
        self.step_tolerance_rad = check_positive("step_tolerance_rad", step_tolerance_rad)
        self._qp_eps = check_positive("qp_eps_abs", qp_eps_abs)
        self._qp_rho = check_positive("qp_rho", qp_rho)
        self._qp_mu_eq = check_positive("qp_mu_eq", qp_mu_eq)
        self._qp_iter = int(check_in_range("qp_max_iterations", qp_max_iterations, 1, 1_000_000))
        self._eye = np.eye(4)
        self._hess = np.zeros((4, 4))
        self._hess_diag = self._hess.reshape(-1)[::5]  # a view: adds to the diagonal in place
        self._a = {1: _PITCH_ROW.reshape(1, 4).copy(), 2: np.vstack([_PITCH_ROW, np.zeros(4)])}
        self._b = {1: np.zeros(1), 2: np.zeros(2)}
        # one QP per problem kind, created here and only updated while solving
        self._qps = {n_eq: self._new_qp(n_eq, self._a[n_eq]) for n_eq in (1, 2)}
        self._results = {n_eq: qp.results for n_eq, qp in self._qps.items()}
        self._restore_qp = self._new_qp(0, None)

    def _solve(self, problem: IKProblem, start: float) -> IKResult:
        if problem.bounds_empty:
            return problem.result(self.arm, problem.q_prev, self.tolerances, 0, time.perf_counter() - start)
        arm = self.arm
        follower = problem.is_follower
        n_eq = 2 if follower else 1
        a, b, hess, hess_diag = self._a[n_eq], self._b[n_eq], self._hess, self._hess_diag
        length_row = a[1] if follower else None
        qp, res = self._qps[n_eq], self._results[n_eq]
        target, lo, hi = problem.target, problem.box_lower, problem.box_upper
        leader, length = problem.leader_ee, problem.load_length_m
        pitch_ok, length_ok = 0.1 * self.tolerances.pitch_rad, 0.1 * self.tolerances.load_length_m
        # violations below these count as zero in the merit, so QP round-off in the equalities
        # cannot outweigh a tiny objective and reject good steps
        pitch_floor, length_floor = 0.01 * pitch_ok, 0.01 * length_ok
        damping, residual_damping = self.damping, self.residual_damping
        q = problem.start()
        pos, jac = arm.fk_jacobian(q)
        err = pos - target
        err2 = float(err @ err)
        qs = q.tolist()
        pitch = qs[1] + qs[2] + qs[3]
        if follower:
            to_leader = leader - pos
            dist = math.sqrt(float(to_leader @ to_leader))
            gap = dist - length
        else:
            gap = 0.0
        mu = 1.0
        step_tol = self.step_tolerance_rad
        last_step = 0.0
        iterations = 0
        while iterations < self.max_iterations:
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
            q = self._onto_equalities(q, pitch, gap, -(to_leader @ jac) / dist, lo, hi)
        return problem.result(arm, q, self.tolerances, iterations, time.perf_counter() - start)

    @staticmethod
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
        rqp.update(H=a.T @ a + self.damping * self._eye, g=-(a.T @ b), l_box=l_box, u_box=u_box)
        rqp.solve()
        dq_restore = np.minimum(np.maximum(rqp.results.x, l_box), u_box)
        qp.update(A=a, b=a @ dq_restore)
        qp.solve()
        return res.x if res.info.status == _SOLVED else dq_restore

    def _new_qp(self, n_eq: int, a: np.ndarray | None) -> proxqp.dense.QP:
        qp = proxqp.dense.QP(4, n_eq, 0, True)
        qp.settings.eps_abs = self._qp_eps
        qp.settings.eps_rel = 0.0
        qp.settings.max_iter = self._qp_iter
        # the previous subproblem's solution is a poor guess for the next one (measured slower);
        # the equality-constrained guess is cheap and independent of earlier failures
        qp.settings.initial_guess = proxqp.InitialGuess.EQUALITY_CONSTRAINED_INITIAL_GUESS
        qp.settings.verbose = False
        qp.settings.default_rho = self._qp_rho
        qp.settings.default_mu_eq = self._qp_mu_eq
        b = None if a is None else np.zeros(n_eq)
        ones = np.ones(4)
        qp.init(self._eye, np.zeros(4), a, b, None, None, None, -ones, ones)
        return qp
