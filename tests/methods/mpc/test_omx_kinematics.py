import numpy as np
import pytest

from methods.errors import ConfigError
from methods.ik.arm_model import ArmModel
from methods.mpc.omx_kinematics import OmxKinematics
from sims.assets import urdf_path


@pytest.fixture(scope="module")
def arm():
    return ArmModel.from_urdf(urdf_path())


@pytest.fixture(scope="module")
def samples(arm):
    return np.random.default_rng(5).uniform(arm.lower, arm.upper, (100, 4))


def test_the_closed_form_is_a_cached_view_equal_to_the_pinocchio_arm_model(arm, samples):
    kin = OmxKinematics.from_arm_model(arm)
    assert OmxKinematics.from_arm_model(arm) is kin
    pos, jac = kin.fk_jacobian(samples)
    for q, p, j in zip(samples, pos, jac, strict=True):
        np.testing.assert_allclose(p, arm.fk(q), atol=1e-12)
        np.testing.assert_allclose(j, arm.jacobian(q), atol=1e-12)
    np.testing.assert_allclose(kin.fk(samples[0]), arm.fk(samples[0]), atol=1e-12)


def test_jacobian_matches_finite_differences(samples):
    kin = OmxKinematics(np.random.default_rng(0).normal(0.0, 0.1, (5, 3)))  # a generic chain
    eps = 1e-6
    for q in samples[:10]:
        _, jac = kin.fk_jacobian(q)
        fd = np.column_stack([(kin.fk(q + eps * e) - kin.fk(q - eps * e)) / (2 * eps) for e in np.eye(4)])
        np.testing.assert_allclose(jac, fd, atol=1e-8)


def test_identification_rejects_another_structure(arm):
    def wrong(q):  # joint2 about x instead of y
        return np.array([0.1 * np.cos(q[0]), 0.1 * np.sin(q[1]), 0.2 * np.cos(q[1] + q[2])])

    with pytest.raises(ConfigError):
        OmxKinematics.from_fk(wrong, arm.lower, arm.upper)


def test_bad_offsets():
    with pytest.raises(ConfigError):
        OmxKinematics(np.zeros((4, 3)))
