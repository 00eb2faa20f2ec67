"""Leader-follower IK as a sequential QP: Pinocchio kinematics, ProxSuite box-constrained QPs."""

from __future__ import annotations

import dataclasses
import functools
import math
import time
from pathlib import Path
from types import ModuleType

import numpy as np

from methods.errors import ConfigError, check_in_range, check_non_negative, check_positive
from methods.ik.arm_model import ArmModel
from methods.ik.ik_problem import IKProblem
from methods.ik.ik_solver import IKResult, IKStatus
from methods.ik.ik_solver_base import IKSolverBase
from methods.ik.ik_tolerances import IKTolerances
from methods.ik.sqp_python_loop import SqpPythonLoop, SqpSettings
from methods.kernel_choice import build_problem, path_choice
from methods.stdout_line import print_line

__all__ = ["PATH_VARIABLE", "ProxsuiteSQP", "kernel_problem", "sqp_path"]

#: The leader's problem has no leader end effector; the kernel ignores this argument then.
_NO_LEADER = np.zeros(3)
_FLOAT64 = np.dtype(np.float64)
#: The kernel's source, beside this file in a source checkout (not in an installed wheel).
_KERNEL_SOURCE = Path(__file__).with_name("sqp_kernel.cpp")
#: The environment variable that chooses the SQP loop's path, and its values.
PATH_VARIABLE = "LF_SQP_KERNEL"
#: What each path costs: median solve times of `python -m bench.ik_benchmark --rounds 5` (both sets
#: and roles, two runs on the project's busy 2-core machine: 23-42 us compiled, 105-193 us in Python).
_COST = {
    "compiled": "about 0.03 ms per solve",
    "python": "about 0.13 ms per solve, 4-5x the compiled kernel's",
}


def sqp_path() -> tuple[str, str]:
    """The SQP loop's path that ``ProxsuiteSQP`` takes, ``compiled`` or ``python``, and why (a few words).

    ``LF_SQP_KERNEL=auto`` (the default) takes the compiled kernel where it is built from the
    source beside this file and the Python loop where it is not built or is stale; ``compiled``
    insists on the kernel; ``python`` takes the Python loop even where the kernel is built (the
    same iterates, slower).

    Raises:
        ConfigError: ``LF_SQP_KERNEL`` holds another value, or (key ``name``) the compiled kernel is
            asked for and not built, or built from another ``sqp_kernel.cpp``.
    """
    choice = path_choice(PATH_VARIABLE)
    if choice == "python":
        return "python", f"{PATH_VARIABLE}=python"
    problem = kernel_problem()
    if choice == "auto" and problem is not None:
        return "python", f"the compiled kernel is {problem}"
    _kernel_module()
    return "compiled", f"{PATH_VARIABLE}={choice}"


@functools.cache
def kernel_problem() -> str | None:
    """What keeps the compiled kernel from running here, in a few words (None: nothing)."""
    return build_problem("methods.ik._sqp_kernel", _KERNEL_SOURCE)


@functools.cache
def _kernel_module() -> ModuleType:
    """The compiled ``methods.ik._sqp_kernel``, checked to be built from the source beside it.

    Raises:
        ConfigError: (key ``name``) The module is not built, or ``sqp_kernel.cpp`` changed since
            it was: the compiled path cannot run in this install (``LF_SQP_KERNEL=python`` can).
    """
    problem = kernel_problem()
    if problem == "not built":
        raise ConfigError(
            "name",
            "proxsuite's compiled SQP loop (methods.ik._sqp_kernel) is not built; install the project with "
            f"`pip install -e .` (needs a C++17 compiler), or run its Python loop ({PATH_VARIABLE}=python)",
        )
    if problem is not None:
        raise ConfigError(
            "name",
            f"proxsuite's compiled SQP loop was built from another {_KERNEL_SOURCE.name} than the one in "
            f"{_KERNEL_SOURCE.parent}; rebuild it with `pip install -e .`, or use ik=slsqp or "
            f"{PATH_VARIABLE}=python",
        )
    from methods.ik import _sqp_kernel

    return _sqp_kernel


@functools.cache
def announce_path(path: str, why: str) -> str:
    """Print, once per process, which SQP loop runs, why and what it costs (one line, stdout); return it.

    On stdout with the trial's summary: stderr is kept for errors, one line each (bad input, Ctrl-C).
    """
    if path == "compiled":
        line = f"ik=proxsuite: compiled SQP kernel (methods.ik._sqp_kernel), {_COST['compiled']}"
    else:
        fix = "rebuilds" if why.startswith("the compiled kernel is stale") else "with a C++17 compiler builds"
        line = (
            f"ik=proxsuite: SQP loop in Python ({why}; same iterates), {_COST['python']}; "
            f"`pip install -e .` {fix} the kernel"
        )
    print_line(line)
    return line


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
    is first projected onto the two linearised equalities (a minimum-norm Newton step), which
    takes its load-length residual from the last linearisation's ~1e-8 m to round-off.

    The iterations run in C++ (`methods/ik/sqp_kernel.cpp`, compiled at install against the
    Pinocchio and ProxSuite headers): one call per solve instead of some thirty Python calls
    into NumPy, Pinocchio and ProxSuite. Where the kernel is not built (no C++17 compiler, or
    ``LF_BUILD_KERNEL=0`` at install), or ``LF_SQP_KERNEL=python`` asks for it, the same loop
    runs in Python (`SqpPythonLoop`, the same iterates, slower; `sqp_path`; also where the
    kernel is stale, built from another ``sqp_kernel.cpp``); the first solve
    of a process prints one line (stdout) saying which, and what it costs. The problem's checks and bounds
    (`IKProblem.build`) and the judging of the answer (`IKProblem.result`) stay in Python,
    shared with `SlsqpIK`; for well-formed inputs this class does both on plain floats with
    their arithmetic (`_solve_fast`, the same results to the bit, held by a test), and hands
    anything else (a bad input, empty bounds, a non-finite iterate) to `IKProblem` itself.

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

    Attributes:
        settings: The loop's settings (read-only; fixed at construction).
        tolerances: The acceptance thresholds `IKProblem.result` judges with.
        path: The SQP loop's path, ``compiled`` or ``python`` (`sqp_path`).

    Raises:
        ConfigError: A parameter out of range, ``LF_SQP_KERNEL`` not one of `methods.kernel_choice.PATHS`, or (key
            ``name``) the compiled kernel asked for and not built, or built from another source
            than the one beside it.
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
        self.tolerances = IKTolerances(tolerance_m, load_tolerance_m, pitch_tolerance_rad)
        self.settings = SqpSettings(
            max_iterations=int(check_in_range("max_iterations", max_iterations, 1, 10_000)),
            load_tolerance_m=self.tolerances.load_length_m,
            pitch_tolerance_rad=self.tolerances.pitch_rad,
            damping=check_positive("damping", damping),
            residual_damping=check_non_negative("residual_damping", residual_damping),
            step_tolerance_rad=check_positive("step_tolerance_rad", step_tolerance_rad),
            qp_eps_abs=check_positive("qp_eps_abs", qp_eps_abs),
            qp_max_iterations=int(check_in_range("qp_max_iterations", qp_max_iterations, 1, 1_000_000)),
            qp_rho=check_positive("qp_rho", qp_rho),
            qp_mu_eq=check_positive("qp_mu_eq", qp_mu_eq),
        )
        self._announced = False
        self._tolerance_values = (self.tolerances.pitch_rad, self.tolerances.load_length_m, self.tolerances.target_m)
        chain = arm.revolute_chain()  # both paths take revolute joints only (the pitch is q1 + q2 + q3)
        self.path, self._path_reason = sqp_path()
        if self.path == "python":
            self._kernel = SqpPythonLoop(arm, self.settings)
        else:
            # the loop itself is compiled (methods/ik/sqp_kernel.cpp): one call per solve
            kernel = _kernel_module()
            self._kernel = kernel.SqpKernel(
                chain.parents,
                chain.placements,
                chain.axes,
                chain.ee_parent,
                chain.ee_placement,
                kernel.Settings(**dataclasses.asdict(self.settings)),
            )
        # the limits once: each solve passes only q_prev and dt, and the loop builds its box itself
        self._kernel.set_limits(arm.lower, arm.upper, arm.velocity_limit)

    def solve_leader(self, target_base: np.ndarray, q_prev: np.ndarray, dt_s: float) -> IKResult:
        """Solve the leader's problem (paper eqs. 3-5); see `IKSolver.solve_leader`."""
        start = time.perf_counter()
        target, prev = _vector(target_base, 3), _vector(q_prev, 4)
        if target is None or prev is None or not 0.0 < dt_s < math.inf:
            return super().solve_leader(target_base, q_prev, dt_s)  # IKProblem.build says what is wrong
        return self._solve_fast(start, target, prev, float(dt_s), None, 0.0)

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
        target, prev, leader = _vector(target_base, 3), _vector(q_prev, 4), _vector(leader_ee_base, 3)
        if (
            target is None or prev is None or leader is None or not 0.0 < dt_s < math.inf
            or load_length_m is None or not 0.0 < load_length_m < math.inf
        ):
            return super().solve_follower(target_base, leader_ee_base, load_length_m, q_prev, dt_s)
        return self._solve_fast(start, target, prev, float(dt_s), leader, float(load_length_m))

    def _solve_fast(
        self, start: float, target: np.ndarray, prev: np.ndarray, dt_s: float, leader: np.ndarray | None,
        length_m: float,
    ) -> IKResult:
        """`IKProblem.build`, the SQP loop and `IKProblem.result`, giving their results to the bit.

        One call into the loop (``solve_step``, compiled or `SqpPythonLoop`) builds the box from
        q_prev, dt and the limits it was given at construction, clips the start and the answer
        (max/min on finite floats pick np.maximum/np.minimum's operand); the judging stays here on
        floats (the dot products NumPy's, whose BLAS rounds differently from a float sum). A problem
        whose bounds are empty, or an iterate that is not finite, is judged by `IKProblem` itself;
        an input that is not finite (the loop checks) goes to `IKProblem.build`, which names it.
        """
        if not self._announced:
            # said at the first solve, not at construction: a later bad-input error stays the only line
            announce_path(self.path, self._path_reason)
            self._announced = True
        follower = leader is not None
        q, iterations, code = self._kernel.solve_step(
            target, prev, dt_s, follower, leader if follower else _NO_LEADER, length_m
        )
        if code == 3:  # an input not finite: IKProblem.build names it
            if follower:
                return super().solve_follower(target, leader, length_m, prev, dt_s)
            return super().solve_leader(target, prev, dt_s)
        if code:  # empty bounds, or an iterate that is not finite: IKProblem judges it
            problem = IKProblem.build(self.arm, target, prev, dt_s, leader, length_m if follower else None)
            if code == 1:
                return problem.result(self.arm, prev, self.tolerances, 0, time.perf_counter() - start)
            return problem.result(self.arm, q, self.tolerances, iterations, time.perf_counter() - start)
        solve_time_s = time.perf_counter() - start
        pos = self.arm.fk(q)
        diff = pos - target
        # ndarray.dot: the same BLAS sum as ``@``, sooner; its np.float64 is a float to math.sqrt
        target_res = math.sqrt(diff.dot(diff))
        _, q1, q2, q3 = q.tolist()
        pitch_res = abs(q1 + q2 + q3)
        load_res = math.nan
        if follower:
            to_leader = leader - pos
            load_res = abs(math.sqrt(to_leader.dot(to_leader)) - length_m)
        pitch_tol, load_tol, target_tol = self._tolerance_values
        if pitch_res > pitch_tol or load_res > load_tol:
            status = IKStatus.EQUALITY_INFEASIBLE
        elif not follower and target_res > target_tol:
            status = IKStatus.TARGET_OUT_OF_REACH
        else:
            status = IKStatus.SOLVED
        return IKResult(q, pos, target_res, load_res, pitch_res, iterations, solve_time_s,
                        status == IKStatus.SOLVED, status)

    def _solve(self, problem: IKProblem, start: float) -> IKResult:
        # said at the first solve, not at construction: a later bad-input error stays the only line
        announce_path(self.path, self._path_reason)
        if problem.bounds_empty:
            return problem.result(self.arm, problem.q_prev, self.tolerances, 0, time.perf_counter() - start)
        follower = problem.is_follower
        q, iterations = self._kernel.solve(
            problem.target,
            problem.start(),
            problem.box_lower,
            problem.box_upper,
            follower,
            problem.leader_ee if follower else _NO_LEADER,
            problem.load_length_m if follower else 0.0,
        )
        return problem.result(self.arm, q, self.tolerances, iterations, time.perf_counter() - start)


def _vector(value: object, size: int) -> np.ndarray | None:
    """``value`` as a float array of shape (size,), or None (`IKProblem.build` then raises).

    A float64 array of that shape is passed as it is (the loop's ``solve_step`` checks that its
    entries are finite, code 3); anything else is converted as `IKProblem.build` converts it.
    """
    if type(value) is np.ndarray and value.dtype is _FLOAT64 and value.shape == (size,):
        return value
    arr = np.asarray(value, dtype=float)
    return arr if arr.shape == (size,) else None
