"""SLQ model-predictive control of one mobile manipulator (the paper's second baseline, eqs. 17-18).

After Neunert et al. 2016 (sequential linear-quadratic MPC): each control period the solver
linearises the discrete kinematics (`MobileManipulatorModel`) and quadratises the cost along the
nominal trajectory, runs a backward Riccati pass for feedforward and feedback gains, and rolls the
system forward with a line search; a fixed budget of such iterations runs per period, warm-started
from the previous period's solution shifted by one step (a real-time iteration scheme).

The cost over the horizon N (eq. 18):

    J = sum_{t=1..N} w_t ee(x_t)^T Q ee(x_t) + sum_{t=0..N-1} u_t^T R u_t
        + sum barrier(input margins) + sum_{t=1..N} barrier(joint margins) [+ pitch term],

with ee(x_t) = FK(x_t) - r(t0 + t dt), w_t = 1 and w_N = ``terminal_scale``. Input limits
(|v|, |omega|, |qdot_i|) and joint limits enter as relaxed barriers (Feller & Ebenbauer 2017) on
margins normalised by half of each range, so ``barrier_mu`` and ``barrier_delta`` are unitless.
The tracking Hessian is the Gauss-Newton one, 2 J^T Q J; the barrier Hessians are exact and
positive, so Q_uu stays positive definite; the Levenberg-Marquardt term ``lambda I`` on Q_uu
grows when a line search fails and shrinks when one succeeds.

The optional ``pitch_weight`` adds w (q2 + q3 + q4)^2, pulling the gripper horizontal as the
hardware needs; the paper's MPC has no such term, so it defaults to 0.

The iterations run compiled (``methods/mpc/slq_kernel.cpp``) or in Python (`SlqPythonSolver`),
the same iterates either way; ``LF_SLQ_KERNEL`` chooses (`methods.mpc.slq_kernel_path`), and
`SlqMpcGroup` solves several robots' periods in one call.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from methods.backend_protocol import RobotLimits
from methods.errors import ConfigError, check_positive
from methods.mpc.mobile_manipulator_model import INPUT_DIM, MobileManipulatorModel
from methods.mpc.mpc_settings import MpcSettings, diagonal
from methods.mpc.omx_kinematics import OmxKinematics
from methods.mpc.reference_trajectory import ReferenceTrajectory
from methods.mpc.relaxed_barrier import RelaxedBarrier
from methods.mpc.slq_kernel_path import announce_path, slq_path
from methods.mpc.slq_python_solver import SlqPythonSolver
from methods.mpc.slq_solution import SlqPeriod, SlqSolution, TracedSolve
from methods.robot_state import ARM_DOF, Pose2D, RobotCommand

#: The paper's joint limits in [rad] (Sec. IV-A).
PAPER_JOINT_LOWER = np.array([-0.9, -0.57, -0.3, -0.5]) * np.pi
#: Upper joint limits in [rad].
PAPER_JOINT_UPPER = np.array([0.9, 0.5, 0.44, 0.65]) * np.pi
#: The Waffle Pi's (|v| [m/s], |omega| [rad/s]) limits (FACTS.md), used without ``limits``.
WAFFLE_PI_SPEED_LIMITS = (0.26, 1.82)


class SlqMpc:
    """Whole-body SLQ MPC: base velocities and joint rates tracking a time-parameterised ee reference.

    Args:
        waypoints: (n_d, 3) desired end-effector points of this robot in the world in [m].
        kinematics: Arm forward kinematics in the base frame; when ``None``, the closed-form view of
            ``arm`` (``OmxKinematics.from_arm_model``); one of the two is needed.
        arm: The project's `ArmModel`; gives the kinematics and, unless ``limits`` is given, the
            joint limits and joint-rate limits (the explicit joint arguments are then ignored).
        limits: The robot's `RobotLimits`; when given they bound ``v_max_mps`` and ``omega_max_radps``
            (their values when those are None) and set the joint limits and the joint-rate limit
            (the explicit joint arguments are then ignored).
        nominal_speed_mps: Speed of r(t) along the waypoints in [m/s] (arc-length parameterisation).
        waypoint_times_s: (n_d,) times in [s] at which r(t) passes the waypoints; overrides the
            other timing arguments.
        synchronised_reference: Time r(t) by ``ReferenceTrajectory.synchronised_times`` over
            ``group_waypoints`` (both robots' waypoints): waypoint i of both robots is due at the
            same time (the object's trajectory) and the longer path moves at ``nominal_speed_mps``.
            Without it each robot's r(t) moves at ``nominal_speed_mps`` along its own path.
        group_waypoints: (robots, n_d, 3) every robot's waypoints, used by ``synchronised_reference``
            (None: this robot alone, which is r(t) at ``nominal_speed_mps`` along its own path).
        dt_s: Control period and discretisation step in [s].
        horizon: Number of steps N of the horizon.
        q_weight: Diagonal of Q on the (x, y, z) end-effector error in [1/m^2] (scalar or 3 values).
        r_weight: Diagonal of R on (v, omega, qdot1..4) (scalar or 6 values).
        terminal_scale: Factor w_N on Q at the last step of the horizon.
        barrier_mu: Barrier weight mu.
        barrier_delta: Relaxation margin delta of the normalised margins, in (0, 1).
        iterations: SLQ iterations per control period (warm-started).
        cold_start_iterations: SLQ iterations of the first period after ``reset``.
        v_max_mps: Limit on |v| in [m/s], at most ``limits.max_linear_mps``; None: the robot's (0.26).
        omega_max_radps: Limit on |omega| in [rad/s], at most the robot's; None: the robot's (1.82).
        joint_lower: (4,) lower joint limits in [rad].
        joint_upper: (4,) upper joint limits in [rad].
        joint_rate_max_radps: Limit on |qdot_i| in [rad/s], scalar or (4,).
        pitch_weight: Weight on the squared gripper pitch (q2 + q3 + q4)^2 in [1/rad^2]; 0 = the paper.
        finish_tolerance_m: ``finished`` needs the ee within this distance of the last waypoint in [m].
        convergence_tolerance: Stop a period's iterations early when the backward pass predicts a
            relative cost decrease below this (0: always run the full budget).

    Raises:
        ConfigError: Horizon or iteration counts below 1, a weight or limit not positive, a shape mismatch.
    """

    def __init__(
        self,
        waypoints: np.ndarray,
        kinematics: OmxKinematics | None = None,
        *,
        arm: Any = None,
        limits: RobotLimits | None = None,
        nominal_speed_mps: float = 0.15,
        waypoint_times_s: np.ndarray | None = None,
        synchronised_reference: bool = True,
        group_waypoints: np.ndarray | None = None,
        dt_s: float = 0.08,
        horizon: int = 20,
        q_weight: float | Sequence[float] = (200.0, 200.0, 200.0),
        r_weight: float | Sequence[float] = (1.0, 0.05, 0.02, 0.02, 0.02, 0.02),
        terminal_scale: float = 1.0,
        barrier_mu: float = 1e-3,
        barrier_delta: float = 0.1,
        iterations: int = 3,
        cold_start_iterations: int = 15,
        v_max_mps: float | None = None,
        omega_max_radps: float | None = None,
        joint_lower: np.ndarray = PAPER_JOINT_LOWER,
        joint_upper: np.ndarray = PAPER_JOINT_UPPER,
        joint_rate_max_radps: float | np.ndarray = 4.0,
        pitch_weight: float = 0.0,
        finish_tolerance_m: float = 0.05,
        convergence_tolerance: float = 1e-4,
    ) -> None:
        self.settings = MpcSettings(
            horizon=horizon, q_weight=q_weight, r_weight=r_weight, terminal_scale=terminal_scale,
            barrier_mu=barrier_mu, barrier_delta=barrier_delta, iterations=iterations,
            cold_start_iterations=cold_start_iterations, convergence_tolerance=convergence_tolerance,
            nominal_speed_mps=nominal_speed_mps, synchronised_reference=synchronised_reference,
            pitch_weight=pitch_weight, finish_tolerance_m=finish_tolerance_m, v_max_mps=v_max_mps,
            omega_max_radps=omega_max_radps,
        )
        self.dt_s = check_positive("dt_s", dt_s)
        self.horizon = int(horizon)
        self.iterations = int(iterations)
        self.cold_start_iterations = int(cold_start_iterations)
        if waypoint_times_s is not None:
            self.reference = ReferenceTrajectory(waypoints, waypoint_times_s)
        elif synchronised_reference:
            group = np.asarray(waypoints, dtype=float)[None] if group_waypoints is None else group_waypoints
            times = ReferenceTrajectory.synchronised_times(group, nominal_speed_mps)
            self.reference = ReferenceTrajectory(waypoints, times)
        else:
            self.reference = ReferenceTrajectory.at_speed(waypoints, nominal_speed_mps)
        if limits is not None:
            v_max, w_max = self.settings.input_limits(limits.max_linear_mps, limits.max_angular_radps)
            joint_lower, joint_upper = limits.joint_lower_rad, limits.joint_upper_rad
            joint_rate_max_radps = limits.joint_velocity_radps
        else:
            v_max, w_max = self.settings.input_limits(*WAFFLE_PI_SPEED_LIMITS)
            if arm is not None:
                joint_lower, joint_upper, joint_rate_max_radps = arm.lower, arm.upper, arm.velocity_limit
        if kinematics is None:
            if arm is None:
                raise ConfigError("kinematics", "SLQ MPC needs the arm's kinematics or its ArmModel (arm=...)")
            kinematics = OmxKinematics.from_arm_model(arm)
        self.q_weight = diagonal("q_weight", q_weight, 3)
        self.r_weight = diagonal("r_weight", r_weight, INPUT_DIM)
        self.terminal_scale = float(terminal_scale)
        self.barrier = RelaxedBarrier(barrier_mu, barrier_delta)
        rate = diagonal("joint_rate_max_radps", joint_rate_max_radps, ARM_DOF)
        self.input_upper = np.concatenate([[v_max, w_max], rate])
        self.input_lower = -self.input_upper
        self.joint_lower = _vector("joint_lower", joint_lower, ARM_DOF)
        self.joint_upper = _vector("joint_upper", joint_upper, ARM_DOF)
        if np.any(self.joint_lower >= self.joint_upper):
            raise ConfigError("joint_lower", "must be below joint_upper element-wise")
        self.pitch_weight = float(pitch_weight)
        self.finish_tolerance_m = float(finish_tolerance_m)
        self.convergence_tolerance = float(convergence_tolerance)
        self.model = MobileManipulatorModel(kinematics, self.dt_s)
        # Normalisation of the barrier margins: half of each range.
        self._u_mid = 0.5 * (self.input_upper + self.input_lower)
        self._u_half = 0.5 * (self.input_upper - self.input_lower)
        self._q_mid = 0.5 * (self.joint_upper + self.joint_lower)
        self._q_half = 0.5 * (self.joint_upper - self.joint_lower)
        stage_weights = np.ones(self.horizon)
        stage_weights[-1] = self.terminal_scale
        self._step_times = self.dt_s * np.arange(1, self.horizon + 1)
        #: The problem's terms in Python (the Python path's solver; `rollout`, `cost`, `quadratise`).
        self.terms = SlqPythonSolver(self.model, self.q_weight, self.r_weight, stage_weights, self.barrier,
                                     self._u_mid, self._u_half, self._q_mid, self._q_half, self.pitch_weight,
                                     self.convergence_tolerance)
        #: The iterations' path, ``compiled`` or ``python`` (`slq_path`: ``LF_SLQ_KERNEL``).
        self.path, why = slq_path()
        if self.path == "compiled":
            from methods.mpc.slq_compiled_solver import SlqCompiledSolver

            self.solver: SlqPythonSolver | SlqCompiledSolver = SlqCompiledSolver(self.terms)
        else:
            self.solver = self.terms
        announce_path(self.path, why)
        #: A list to record every solve in (`TracedSolve`: inputs, iterates, outcome); None: no recording.
        self.trace: list[TracedSolve] | None = None
        self._lambda = 1e-6
        self._u_nominal: np.ndarray | None = None
        self._last_time_s: float | None = None
        #: Diagnostics of the last `command`: cost, iterations run, accepted steps.
        self.last_cost = float("nan")
        self.last_iterations = 0
        self.last_accepted = 0

    @property
    def lm_damping(self) -> float:
        """The Levenberg-Marquardt term the next solve starts from (each solve adapts it; reset to 1e-6)."""
        return self._lambda

    # ------------------------------------------------------------------ protocol

    def reset(self, pose: Pose2D, joints: np.ndarray) -> None:
        """Drop the warm start; the next ``command`` starts from zero inputs."""
        self._u_nominal = None
        self._last_time_s = None
        self._lambda = 1e-6

    def command(self, pose: Pose2D, joints: np.ndarray, time_s: float) -> RobotCommand:
        """Optimise over the horizon from the measured state and return the first input.

        The returned velocities are clipped to the hard limits (the barriers are soft) and the
        joint targets are ``joints + qdot * dt`` clipped to the joint limits (`complete_period`;
        `SlqMpcGroup` solves several robots' periods in one call).

        Args:
            pose: Measured base pose.
            joints: (4,) measured joint angles in [rad].
            time_s: Time since the start of the trial in [s] (the reference's clock).
        """
        period = self.prepare_period(pose, joints, time_s)
        solution = self.solver.solve(period.x0, period.u_init, period.reference, period.iterations, self._lambda,
                                     self.trace is not None)
        return self.complete_period(period, solution, joints)

    def finished(self, pose: Pose2D, joints: np.ndarray, time_s: float) -> bool:
        """The reference has ended and the end effector is within the tolerance of the last waypoint."""
        if time_s < self.reference.duration_s:
            return False
        x = np.concatenate([[pose.x, pose.y, pose.theta], np.asarray(joints, dtype=float)])[None, :]
        ee, _ = self.model.end_effector(x, jacobian=False)
        return bool(np.linalg.norm(ee[0] - self.reference.end) <= self.finish_tolerance_m)

    # ------------------------------------------------------------------ solver

    def prepare_period(self, pose: Pose2D, joints: np.ndarray, time_s: float) -> SlqPeriod:
        """The measured state, warm start, reference and budget of the period starting at ``time_s`` [s]."""
        x0 = np.array([pose.x, pose.y, pose.theta, *np.asarray(joints, dtype=float)])
        u_init, iterations = self._warm_start(time_s)
        ref = self.reference.sample(time_s + self._step_times)
        return SlqPeriod(float(time_s), x0, u_init, ref, iterations)

    def complete_period(self, period: SlqPeriod, solution: SlqSolution, joints: np.ndarray) -> RobotCommand:
        """Keep the solution (next warm start, LM term, diagnostics) and return the command it gives.

        The returned velocities are clipped to the hard limits (the barriers are soft) and the
        joint targets are ``joints + qdot * dt`` clipped to the joint limits.
        """
        self._settle(period, solution)
        self._u_nominal, self._last_time_s = solution.us, period.time_s
        # np.minimum(np.maximum(...)) is np.clip, without its per-call overhead
        u0 = np.minimum(np.maximum(solution.us[0], self.input_lower), self.input_upper)
        target = np.asarray(joints, dtype=float) + u0[2:] * self.dt_s
        target = np.minimum(np.maximum(target, self.joint_lower), self.joint_upper)
        return RobotCommand(float(u0[0]), float(u0[1]), target)

    def solve(
        self, x0: np.ndarray, u_init: np.ndarray, reference: np.ndarray, iterations: int
    ) -> tuple[np.ndarray, np.ndarray, float]:
        """Run ``iterations`` SLQ iterations from the initial input sequence (on `path`).

        Args:
            x0: (7,) initial state.
            u_init: (N, 6) initial inputs.
            reference: (N, 3) reference points for the states x_1..x_N in [m].
            iterations: Iteration budget.

        Returns:
            States (N + 1, 7), inputs (N, 6) and the cost of the final nominal trajectory.
        """
        period = SlqPeriod(float("nan"), np.asarray(x0, dtype=float), np.asarray(u_init, dtype=float),
                           np.asarray(reference, dtype=float), int(iterations))
        solution = self.solver.solve(period.x0, period.u_init, period.reference, period.iterations, self._lambda,
                                     self.trace is not None)
        self._settle(period, solution)
        return solution.xs, solution.us, solution.cost

    def _settle(self, period: SlqPeriod, solution: SlqSolution) -> None:
        """The LM term and diagnostics after a solve; the solve recorded where `trace` is a list."""
        if self.trace is not None:
            self.trace.append(TracedSolve(period.x0, period.u_init, period.reference, period.iterations,
                                          self._lambda, solution))
        self._lambda = solution.lam
        self.last_cost, self.last_iterations, self.last_accepted = solution.cost, solution.iterations, solution.accepted

    def rollout(self, x0: np.ndarray, us: np.ndarray) -> np.ndarray:
        """Open-loop states (N + 1, 7) from ``x0`` under inputs ``us`` (N, 6)."""
        return self.terms.rollout(x0, us)

    def cost(self, xs: np.ndarray, us: np.ndarray, reference: np.ndarray) -> float:
        """Total cost J of a trajectory (states (N + 1, 7), inputs (N, 6), reference (N, 3))."""
        return self.terms.cost(xs, us, reference)

    def quadratise(self, xs: np.ndarray, us: np.ndarray, reference: np.ndarray) -> dict[str, np.ndarray]:
        """Gradients and Gauss-Newton Hessians of the cost (`SlqPythonSolver.quadratise`)."""
        return self.terms.quadratise(xs, us, reference)

    def _warm_start(self, time_s: float) -> tuple[np.ndarray, int]:
        """Previous inputs shifted by the elapsed periods (last one repeated), or zeros when cold."""
        n = self.horizon
        if self._u_nominal is None or self._last_time_s is None:
            return np.zeros((n, INPUT_DIM)), self.cold_start_iterations
        shift = int(round((time_s - self._last_time_s) / self.dt_s))
        if shift < 0 or shift >= n:
            return np.zeros((n, INPUT_DIM)), self.cold_start_iterations
        u = np.empty((n, INPUT_DIM))
        u[: n - shift] = self._u_nominal[shift:]
        u[n - shift :] = self._u_nominal[-1]
        return u, self.iterations


def _vector(key: str, value: np.ndarray, size: int) -> np.ndarray:
    try:
        arr = np.array(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ConfigError(key, f"must be {size} numbers, got {value!r}") from None
    if arr.shape != (size,) or not np.all(np.isfinite(arr)):
        raise ConfigError(key, f"must be {size} finite values, got {np.shape(value)}")
    return arr
