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
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from methods.backend_protocol import RobotLimits
from methods.errors import ConfigError, check_positive
from methods.mpc.mobile_manipulator_model import INPUT_DIM, STATE_DIM, MobileManipulatorModel
from methods.mpc.mpc_settings import MpcSettings, diagonal
from methods.mpc.omx_kinematics import OmxKinematics
from methods.mpc.reference_trajectory import ReferenceTrajectory
from methods.mpc.relaxed_barrier import RelaxedBarrier
from methods.robot_state import ARM_DOF, Pose2D, RobotCommand


@functools.cache
def _dposv() -> Callable[..., Any]:
    """LAPACK's ``dposv`` (Cholesky solve), imported on first use: scipy.linalg is needed by method=mpc only."""
    from scipy.linalg import lapack

    return lapack.dposv

#: The paper's joint limits in [rad] (Sec. IV-A).
PAPER_JOINT_LOWER = np.array([-0.9, -0.57, -0.3, -0.5]) * np.pi
#: Upper joint limits in [rad].
PAPER_JOINT_UPPER = np.array([0.9, 0.5, 0.44, 0.65]) * np.pi
#: The Waffle Pi's (|v| [m/s], |omega| [rad/s]) limits (FACTS.md), used without ``limits``.
WAFFLE_PI_SPEED_LIMITS = (0.26, 1.82)
#: Step sizes tried by the forward line search.
LINE_SEARCH_STEPS = (1.0, 0.5, 0.25, 0.1)
_ARMIJO = 1e-4
_LAMBDA_MIN, _LAMBDA_MAX = 1e-8, 1e6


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
        n = self.horizon
        self._w = np.ones(n)
        self._w[-1] = self.terminal_scale
        self._pitch = np.zeros(STATE_DIM)
        self._pitch[4:7] = 1.0
        self._lambda = 1e-6
        self._u_nominal: np.ndarray | None = None
        self._last_time_s: float | None = None
        #: Diagnostics of the last `command`: cost, iterations run, accepted steps.
        self.last_cost = float("nan")
        self.last_iterations = 0
        self.last_accepted = 0

    # ------------------------------------------------------------------ protocol

    def reset(self, pose: Pose2D, joints: np.ndarray) -> None:
        """Drop the warm start; the next ``command`` starts from zero inputs."""
        self._u_nominal = None
        self._last_time_s = None
        self._lambda = 1e-6

    def command(self, pose: Pose2D, joints: np.ndarray, time_s: float) -> RobotCommand:
        """Optimise over the horizon from the measured state and return the first input.

        The returned velocities are clipped to the hard limits (the barriers are soft) and the
        joint targets are ``joints + qdot * dt`` clipped to the joint limits.

        Args:
            pose: Measured base pose.
            joints: (4,) measured joint angles in [rad].
            time_s: Time since the start of the trial in [s] (the reference's clock).
        """
        joints = np.asarray(joints, dtype=float)
        x0 = np.concatenate([[pose.x, pose.y, pose.theta], joints])
        u_init, iterations = self._warm_start(time_s)
        ref = self.reference.sample(time_s + self.dt_s * np.arange(1, self.horizon + 1))
        xs, us, cost = self.solve(x0, u_init, ref, iterations)
        self._u_nominal, self._last_time_s = us, float(time_s)
        u0 = np.clip(us[0], self.input_lower, self.input_upper)
        target = np.clip(joints + u0[2:] * self.dt_s, self.joint_lower, self.joint_upper)
        return RobotCommand(float(u0[0]), float(u0[1]), target)

    def finished(self, pose: Pose2D, joints: np.ndarray, time_s: float) -> bool:
        """The reference has ended and the end effector is within the tolerance of the last waypoint."""
        if time_s < self.reference.duration_s:
            return False
        x = np.concatenate([[pose.x, pose.y, pose.theta], np.asarray(joints, dtype=float)])[None, :]
        ee, _ = self.model.end_effector(x, jacobian=False)
        return bool(np.linalg.norm(ee[0] - self.reference.end) <= self.finish_tolerance_m)

    # ------------------------------------------------------------------ solver

    def solve(
        self, x0: np.ndarray, u_init: np.ndarray, reference: np.ndarray, iterations: int
    ) -> tuple[np.ndarray, np.ndarray, float]:
        """Run ``iterations`` SLQ iterations from the initial input sequence.

        Args:
            x0: (7,) initial state.
            u_init: (N, 6) initial inputs.
            reference: (N, 3) reference points for the states x_1..x_N in [m].
            iterations: Iteration budget.

        Returns:
            States (N + 1, 7), inputs (N, 6) and the cost of the final nominal trajectory.
        """
        us = np.array(u_init, dtype=float)
        xs = self.rollout(x0, us)
        cost = self.cost(xs, us, reference)
        accepted = 0
        done = 0
        for _ in range(iterations):
            done += 1
            terms = self.quadratise(xs, us, reference)
            gains = self._backward(xs, us, terms)
            if gains is None:
                self._lambda = min(self._lambda * 10.0, _LAMBDA_MAX)
                continue
            k_ff, k_fb, dv1, dv2 = gains
            if -dv1 <= max(self.convergence_tolerance * abs(cost), 1e-12):
                break
            step = self._line_search(x0, xs, us, k_ff, k_fb, dv1, dv2, reference, cost)
            if step is None:
                self._lambda = min(self._lambda * 10.0, _LAMBDA_MAX)
                continue
            xs, us, cost = step
            accepted += 1
            self._lambda = max(self._lambda / 10.0, _LAMBDA_MIN)
        self.last_cost, self.last_iterations, self.last_accepted = cost, done, accepted
        return xs, us, cost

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
        total = float(np.sum(self._w * np.einsum("ti,i,ti->t", err, self.q_weight, err)))
        total += float(np.einsum("ti,i,ti->", us, self.r_weight, us))
        total += self.barrier.box_value((us - self._u_mid) / self._u_half, -1.0, 1.0)
        total += self.barrier.box_value((xs[1:, 3:] - self._q_mid) / self._q_half, -1.0, 1.0)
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
        wq = self._w[:, None] * self.q_weight[None, :]
        lx = np.zeros((n + 1, STATE_DIM))
        lxx = np.zeros((n + 1, STATE_DIM, STATE_DIM))
        wjac = wq[:, :, None] * jac
        lx[1:] = 2.0 * np.einsum("tij,ti->tj", wjac, err)
        lxx[1:] = 2.0 * np.einsum("tij,tik->tjk", jac, wjac)
        qb = self.barrier.box((xs[1:, 3:] - self._q_mid) / self._q_half, -1.0, 1.0)
        lx[1:, 3:] += qb.gradient / self._q_half
        idx = np.arange(3, STATE_DIM)
        lxx[1:, idx, idx] += qb.hessian / self._q_half**2
        if self.pitch_weight > 0.0:
            pitch = np.sum(xs[1:, 4:7], axis=1)
            lx[1:] += 2.0 * self.pitch_weight * pitch[:, None] * self._pitch
            lxx[1:] += 2.0 * self.pitch_weight * np.outer(self._pitch, self._pitch)
        ub = self.barrier.box((us - self._u_mid) / self._u_half, -1.0, 1.0)
        lu = 2.0 * self.r_weight * us + ub.gradient / self._u_half
        luu = 2.0 * self.r_weight + ub.hessian / self._u_half**2
        return {"lx": lx, "lxx": lxx, "lu": lu, "luu": luu}

    def _backward(
        self, xs: np.ndarray, us: np.ndarray, terms: dict[str, np.ndarray]
    ) -> tuple[np.ndarray, np.ndarray, float, float] | None:
        """Riccati recursion: feedforward k (N, 6), feedback K (N, 6, 7), expected-change terms.

        With z = (dx, du) and F_t = [A_t B_t], the stage's Q-function is Q_zz = l_zz + F^T V_xx F,
        Q_z = l_z + F^T V_x; then K = -Q_uu^-1 Q_ux, k = -Q_uu^-1 Q_u (Cholesky of the regularised
        Q_uu) and V_x = Q_x + Q_ux^T k, V_xx = Q_xx + Q_ux^T K.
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
        luu_reg[:, np.arange(INPUT_DIM), np.arange(INPUT_DIM)] = self._lambda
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

    def _line_search(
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
            if np.isfinite(new_cost) and cost - new_cost >= _ARMIJO * expected and new_cost < cost:
                return new_x, new_u, new_cost
        return None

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
