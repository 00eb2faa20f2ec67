"""Discrete kinematic model of one mobile manipulator for the SLQ MPC, with analytic derivatives.

State x = [x, y, theta, q1..q4], input u = [v, omega, qdot1..qdot4]. The continuous model is the
paper's eq. (17) with the unicycle's y' = v sin(theta) (the paper prints omega sin(theta)). Over
one period the base follows the exact circular arc (the same model as the simulator), the joints
integrate their rates:

    x+ = x + v dt S(a) cos(theta + a),  y+ = y + v dt S(a) sin(theta + a),  theta+ = theta + omega dt,
    q+ = q + qdot dt,  with a = omega dt / 2 and S(a) = sin(a) / a (S(0) = 1).

The end effector in the world is FK(x) = [x, y, 0] + Rz(theta) p(q), p from `OmxKinematics`.
"""

from __future__ import annotations

import math

import numpy as np

from methods.errors import check_positive
from methods.mpc.omx_kinematics import OmxKinematics
from methods.robot_state import ARM_DOF

#: State dimension: base pose (3) and arm joints.
STATE_DIM = 3 + ARM_DOF
#: Input dimension: base velocities (2) and joint rates.
INPUT_DIM = 2 + ARM_DOF
#: Below this |a| [rad] S and S' are evaluated from their Taylor series.
_SMALL_ANGLE = 1e-4


class MobileManipulatorModel:
    """Dynamics step, its Jacobians, and the end-effector map with its state Jacobian.

    Args:
        kinematics: Forward kinematics of the arm in the base frame.
        dt_s: Discretisation step in [s].

    Raises:
        ConfigError: ``dt_s`` is not positive.
    """

    def __init__(self, kinematics: OmxKinematics, dt_s: float) -> None:
        self.kinematics = kinematics
        self.dt_s = check_positive("dt_s", dt_s)

    def step(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Next state (7,) from state ``x`` (7,) and input ``u`` (6,) (one period, scalar fast path)."""
        dt = self.dt_s
        v, omega, theta = float(u[0]), float(u[1]), float(x[2])
        a = 0.5 * omega * dt
        s = 1.0 - a * a / 6.0 if abs(a) < _SMALL_ANGLE else math.sin(a) / a
        chord = v * dt * s
        out = np.empty(STATE_DIM)
        out[0] = x[0] + chord * math.cos(theta + a)
        out[1] = x[1] + chord * math.sin(theta + a)
        out[2] = theta + omega * dt
        out[3:] = x[3:] + dt * u[2:]
        return out

    def step_batch(self, x: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Next states (n, 7) from states (n, 7) and inputs (n, 6)."""
        dt = self.dt_s
        a = 0.5 * u[:, 1] * dt
        s, _ = _sinc_and_derivative(a)
        chord = u[:, 0] * dt * s
        out = np.empty_like(x, dtype=float)
        out[:, 0] = x[:, 0] + chord * np.cos(x[:, 2] + a)
        out[:, 1] = x[:, 1] + chord * np.sin(x[:, 2] + a)
        out[:, 2] = x[:, 2] + u[:, 1] * dt
        out[:, 3:] = x[:, 3:] + dt * u[:, 2:]
        return out

    def linearise(self, x: np.ndarray, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Jacobians A = df/dx (n, 7, 7) and B = df/du (n, 7, 6) at states (n, 7), inputs (n, 6)."""
        dt = self.dt_s
        n = x.shape[0]
        v, omega = u[:, 0], u[:, 1]
        a = 0.5 * omega * dt
        s, ds = _sinc_and_derivative(a)
        phi = x[:, 2] + a
        c, sn = np.cos(phi), np.sin(phi)
        chord = v * dt * s
        A = np.broadcast_to(np.eye(STATE_DIM), (n, STATE_DIM, STATE_DIM)).copy()
        A[:, 0, 2] = -chord * sn
        A[:, 1, 2] = chord * c
        B = np.zeros((n, STATE_DIM, INPUT_DIM))
        B[:, 0, 0] = dt * s * c
        B[:, 1, 0] = dt * s * sn
        # d chord / d omega = v dt S'(a) dt/2 ; d phi / d omega = dt/2.
        half = 0.5 * dt
        B[:, 0, 1] = v * dt * half * (ds * c - s * sn)
        B[:, 1, 1] = v * dt * half * (ds * sn + s * c)
        B[:, 2, 1] = dt
        idx = np.arange(ARM_DOF)
        B[:, 3 + idx, 2 + idx] = dt
        return A, B

    def end_effector(self, x: np.ndarray, jacobian: bool = True) -> tuple[np.ndarray, np.ndarray | None]:
        """World end-effector positions (n, 3) [m] and, if asked, d FK / d x (n, 3, 7) for states (n, 7)."""
        p, jq = self.kinematics.fk_jacobian(x[:, 3:], jacobian=jacobian)
        c, s = np.cos(x[:, 2]), np.sin(x[:, 2])
        ee = np.empty((x.shape[0], 3))
        ee[:, 0] = x[:, 0] + c * p[:, 0] - s * p[:, 1]
        ee[:, 1] = x[:, 1] + s * p[:, 0] + c * p[:, 1]
        ee[:, 2] = p[:, 2]
        if not jacobian:
            return ee, None
        jac = np.zeros((x.shape[0], 3, STATE_DIM))
        jac[:, 0, 0] = 1.0
        jac[:, 1, 1] = 1.0
        jac[:, 0, 2] = -s * p[:, 0] - c * p[:, 1]
        jac[:, 1, 2] = c * p[:, 0] - s * p[:, 1]
        jac[:, 0, 3:] = c[:, None] * jq[:, 0, :] - s[:, None] * jq[:, 1, :]
        jac[:, 1, 3:] = s[:, None] * jq[:, 0, :] + c[:, None] * jq[:, 1, :]
        jac[:, 2, 3:] = jq[:, 2, :]
        return ee, jac


def _sinc_and_derivative(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """S(a) = sin(a)/a and S'(a) = (a cos a - sin a)/a^2, series near 0."""
    small = np.abs(a) < _SMALL_ANGLE
    safe = np.where(small, 1.0, a)
    s = np.where(small, 1.0 - a * a / 6.0, np.sin(safe) / safe)
    ds = np.where(small, -a / 3.0 + a**3 / 30.0, (safe * np.cos(safe) - np.sin(safe)) / (safe * safe))
    return s, ds
