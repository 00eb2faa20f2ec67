import numpy as np
import pytest

from methods.errors import ConfigError
from methods.ik.arm_model import ArmModel
from methods.mpc.mobile_manipulator_model import MobileManipulatorModel
from methods.mpc.omx_kinematics import OmxKinematics
from methods.robot_state import Pose2D
from methods.unicycle import integrate_unicycle
from sims.assets import urdf_path

MODEL = MobileManipulatorModel(OmxKinematics.from_arm_model(ArmModel.from_urdf(urdf_path())), dt_s=0.08)
RNG = np.random.default_rng(2)
STATES = np.column_stack([RNG.uniform(-2, 2, (12, 2)), RNG.uniform(-3, 3, 12), RNG.uniform(-1, 1, (12, 4))])
INPUTS = np.column_stack([RNG.uniform(-0.3, 0.3, 12), RNG.uniform(-2, 2, 12), RNG.uniform(-4, 4, (12, 4))])
INPUTS[0, 1] = 0.0  # straight line
INPUTS[1, 1] = 1e-7  # inside the series branch


def test_step_is_the_exact_arc_of_the_simulator():
    for x, u in zip(STATES, INPUTS, strict=True):
        nxt = MODEL.step(x, u)
        ref = integrate_unicycle(Pose2D(x[0], x[1], x[2]), u[0], u[1], 0.08)
        assert nxt[0] == pytest.approx(ref.x, abs=1e-12) and nxt[1] == pytest.approx(ref.y, abs=1e-12)
        assert np.cos(nxt[2] - ref.theta) == pytest.approx(1.0)
        np.testing.assert_allclose(nxt[3:], x[3:] + 0.08 * u[2:])
    np.testing.assert_allclose(
        MODEL.step_batch(STATES, INPUTS), [MODEL.step(x, u) for x, u in zip(STATES, INPUTS, strict=True)]
    )


def test_linearisation_matches_finite_differences():
    a_mat, b_mat = MODEL.linearise(STATES, INPUTS)
    eps = 1e-6
    for i, (x, u) in enumerate(zip(STATES, INPUTS, strict=True)):
        fd_a = np.column_stack(
            [(MODEL.step(x + eps * e, u) - MODEL.step(x - eps * e, u)) / (2 * eps) for e in np.eye(7)]
        )
        fd_b = np.column_stack(
            [(MODEL.step(x, u + eps * e) - MODEL.step(x, u - eps * e)) / (2 * eps) for e in np.eye(6)]
        )
        np.testing.assert_allclose(a_mat[i], fd_a, atol=1e-8)
        np.testing.assert_allclose(b_mat[i], fd_b, atol=1e-8)


def test_end_effector_is_base_pose_composed_with_the_arm():
    arm = ArmModel.from_urdf(urdf_path())
    ee, jac = MODEL.end_effector(STATES)
    eps = 1e-6
    for i, x in enumerate(STATES):
        np.testing.assert_allclose(ee[i], arm.ee_world(Pose2D(x[0], x[1], x[2]), x[3:]), atol=1e-12)
        fd = np.column_stack(
            [
                (MODEL.end_effector((x + eps * e)[None])[0][0] - MODEL.end_effector((x - eps * e)[None])[0][0])
                / (2 * eps)
                for e in np.eye(7)
            ]
        )
        np.testing.assert_allclose(jac[i], fd, atol=1e-8)


def test_bad_period():
    with pytest.raises(ConfigError):
        MobileManipulatorModel(MODEL.kinematics, dt_s=0.0)
