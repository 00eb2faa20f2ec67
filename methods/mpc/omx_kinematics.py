"""Closed-form, batched forward kinematics of the OpenMANIPULATOR-X chain for the MPC's inner loop.

The OMX is a yaw joint followed by three parallel pitch joints. In the base_footprint frame its
end effector is

    p(q) = t0 + Rz(q1) [t1 + Ry(q2) t2 + Ry(q2 + q3) t3 + Ry(q2 + q3 + q4) t4],

with constant offsets t0..t4. The expression is linear in the offsets, so they can be identified
exactly from any forward-kinematics function of that structure (the project's Pinocchio
`ArmModel`) by least squares; `from_fk` does that and checks the fit on fresh samples.
Evaluating it with numpy over a whole horizon costs a few numpy calls instead of one
Pinocchio call per state.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable

import numpy as np

from methods.errors import ConfigError
from methods.robot_state import ARM_DOF

#: Each arm model's closed form, identified once.
_VIEWS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


class OmxKinematics:
    """End-effector position and Jacobian of the OMX in the base frame, vectorised over states.

    Args:
        offsets: (5, 3) offsets t0..t4 in [m] (see the module docstring).

    Raises:
        ConfigError: ``offsets`` is not a finite (5, 3) array.
    """

    def __init__(self, offsets: np.ndarray) -> None:
        t = np.array(offsets, dtype=float)
        if t.shape != (5, 3) or not np.all(np.isfinite(t)):
            raise ConfigError("offsets", f"must be a finite (5, 3) array, got shape {t.shape}")
        self.offsets = t
        self.offsets.setflags(write=False)

    @classmethod
    def from_fk(
        cls,
        fk: Callable[[np.ndarray], np.ndarray],
        lower: np.ndarray,
        upper: np.ndarray,
        samples: int = 64,
        tolerance_m: float = 1e-9,
        seed: int = 0,
    ) -> OmxKinematics:
        """Identify the offsets from a forward-kinematics function of the same structure.

        Args:
            fk: Maps (4,) joint angles [rad] to the (3,) end-effector position in the base frame [m].
            lower: (4,) lower joint limits in [rad] (the sampled box).
            upper: (4,) upper joint limits in [rad].
            samples: Number of random configurations for the fit and again for the check.
            tolerance_m: Largest allowed error of the fitted model on the check samples in [m].
            seed: Seed of the sampling.

        Raises:
            ConfigError: ``fk`` does not have the yaw-pitch-pitch-pitch structure (fit error too large).
        """
        rng = np.random.default_rng(seed)
        lo, hi = np.asarray(lower, float), np.asarray(upper, float)
        fit_q = rng.uniform(lo, hi, (samples, ARM_DOF))
        check_q = rng.uniform(lo, hi, (samples, ARM_DOF))
        regressor = _regressor(fit_q).reshape(3 * samples, 15)
        target = np.concatenate([np.asarray(fk(q), float) for q in fit_q])
        params, *_ = np.linalg.lstsq(regressor, target, rcond=None)
        model = cls(params.reshape(5, 3))
        expected = np.array([np.asarray(fk(q), float) for q in check_q])
        error = float(np.max(np.linalg.norm(model.fk(check_q) - expected, axis=1)))
        if error > tolerance_m:
            raise ConfigError(
                "arm", f"forward kinematics is not a yaw joint plus three pitch joints (fit error {error:.3g} m)"
            )
        return model

    @classmethod
    def from_arm_model(cls, arm: object) -> OmxKinematics:
        """The closed form of a `methods.ik.arm_model.ArmModel` (its ``fk``, ``lower``, ``upper``), cached per arm.

        The Pinocchio model from the URDF is the one arm model; this is a view of it, identified
        from its forward kinematics (a test holds the two equal).
        """
        cached = _VIEWS.get(arm)
        if cached is None:
            cached = _VIEWS[arm] = cls.from_fk(arm.fk, arm.lower, arm.upper)  # type: ignore[attr-defined]
        return cached

    def fk(self, q: np.ndarray) -> np.ndarray:
        """End-effector positions in [m] for joint angles ``q`` (..., 4) [rad]; shape (..., 3)."""
        return self.fk_jacobian(q, jacobian=False)[0]

    def fk_jacobian(self, q: np.ndarray, jacobian: bool = True) -> tuple[np.ndarray, np.ndarray | None]:
        """Positions (..., 3) [m] and, if asked, Jacobians (..., 3, 4) [m/rad] for ``q`` (..., 4) [rad]."""
        q = np.asarray(q, dtype=float)
        t0, t1, t2, t3, t4 = self.offsets
        c1, s1 = np.cos(q[..., 0]), np.sin(q[..., 0])
        phi2 = q[..., 1]
        phi3 = phi2 + q[..., 2]
        phi4 = phi3 + q[..., 3]
        c2, s2 = np.cos(phi2), np.sin(phi2)
        c3, s3 = np.cos(phi3), np.sin(phi3)
        c4, s4 = np.cos(phi4), np.sin(phi4)
        # Rotated pitch-link offsets Ry(phi) t and their derivatives dRy/dphi t, in the yawed frame.
        wx = t1[0] + (c2 * t2[0] + s2 * t2[2]) + (c3 * t3[0] + s3 * t3[2]) + (c4 * t4[0] + s4 * t4[2])
        wy = t1[1] + t2[1] + t3[1] + t4[1]
        wz = t1[2] + (-s2 * t2[0] + c2 * t2[2]) + (-s3 * t3[0] + c3 * t3[2]) + (-s4 * t4[0] + c4 * t4[2])
        pos = np.empty(q.shape[:-1] + (3,))
        pos[..., 0] = t0[0] + c1 * wx - s1 * wy
        pos[..., 1] = t0[1] + s1 * wx + c1 * wy
        pos[..., 2] = t0[2] + wz
        if not jacobian:
            return pos, None
        d4x, d4z = -s4 * t4[0] + c4 * t4[2], -c4 * t4[0] - s4 * t4[2]
        d3x, d3z = d4x + (-s3 * t3[0] + c3 * t3[2]), d4z + (-c3 * t3[0] - s3 * t3[2])
        d2x, d2z = d3x + (-s2 * t2[0] + c2 * t2[2]), d3z + (-c2 * t2[0] - s2 * t2[2])
        jac = np.empty(q.shape[:-1] + (3, ARM_DOF))
        jac[..., 0, 0] = -s1 * wx - c1 * wy
        jac[..., 1, 0] = c1 * wx - s1 * wy
        jac[..., 2, 0] = 0.0
        for col, (dx, dz) in enumerate(((d2x, d2z), (d3x, d3z), (d4x, d4z)), start=1):
            jac[..., 0, col] = c1 * dx
            jac[..., 1, col] = s1 * dx
            jac[..., 2, col] = dz
        return pos, jac


def _regressor(q: np.ndarray) -> np.ndarray:
    """(n, 3, 15) matrices M(q) with p(q) = M(q) [t0; t1; t2; t3; t4]."""
    n = q.shape[0]
    rz = _rot_z(q[:, 0])
    blocks = [np.broadcast_to(np.eye(3), (n, 3, 3)), rz]
    phi = np.cumsum(q[:, 1:], axis=1)
    for j in range(3):
        blocks.append(rz @ _rot_y(phi[:, j]))
    return np.concatenate(blocks, axis=2)


def _rot_z(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    r = np.zeros(a.shape + (3, 3))
    r[..., 0, 0], r[..., 0, 1], r[..., 1, 0], r[..., 1, 1], r[..., 2, 2] = c, -s, s, c, 1.0
    return r


def _rot_y(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    r = np.zeros(a.shape + (3, 3))
    r[..., 0, 0], r[..., 0, 2], r[..., 2, 0], r[..., 2, 2], r[..., 1, 1] = c, s, -s, c, 1.0
    return r
