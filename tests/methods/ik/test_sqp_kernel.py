"""The compiled SQP loop: the same kinematics as ArmModel, and its inputs checked (skipped where it is not built)."""

import functools
import re

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from methods.errors import ConfigError, IKError
from methods.ik.arm_model import ARM_JOINT_NAMES, EE_FRAME, ArmModel
from methods.ik.proxsuite_sqp import ProxsuiteSQP
from sims.assets import urdf_path

_sqp_kernel = pytest.importorskip("methods.ik._sqp_kernel", reason="the compiled SQP kernel is not built")
Settings, SqpKernel = _sqp_kernel.Settings, _sqp_kernel.SqpKernel

SETTINGS = Settings(20, 1e-7, 1e-7, 1e-8, 1.0, 1e-5, 1e-10, 100, 1e-8, 1e-5)


@functools.cache
def arm() -> ArmModel:
    return ArmModel.from_urdf(urdf_path())


def kernel_of(model_arm: ArmModel) -> SqpKernel:
    c = model_arm.revolute_chain()
    return SqpKernel(c.parents, c.placements, c.axes, c.ee_parent, c.ee_placement, SETTINGS)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=4, max_size=4))
def test_kernel_kinematics_equal_the_arm_models(u):
    a = arm()
    q = a.lower + np.array(u) * (a.upper - a.lower)
    pos, jac = kernel_of(a).fk_jacobian(q)
    ref_pos, ref_jac = a.fk_jacobian(q)
    np.testing.assert_allclose(pos, ref_pos, rtol=0, atol=1e-14)
    np.testing.assert_allclose(jac, ref_jac, rtol=0, atol=1e-14)


def tilted_arm(axis: np.ndarray) -> ArmModel:
    """A 4-joint arm whose second joint turns about ``axis`` (an unaligned revolute joint)."""
    model = pin.Model()
    parent = 0
    for i, name in enumerate(ARM_JOINT_NAMES):
        joint = pin.JointModelRevoluteUnaligned(axis) if i == 1 else pin.JointModelRY()
        placement = pin.SE3(np.eye(3), np.array([0.02 * i, 0.01, 0.1]))
        parent = model.addJoint(parent, joint, placement, name)
    model.addFrame(pin.Frame(EE_FRAME, parent, pin.SE3(np.eye(3), np.array([0.1, 0.0, 0.0])), pin.OP_FRAME))
    return ArmModel(model)


def test_unaligned_revolute_axes_carry_over():
    a = tilted_arm(np.array([0.3, 0.8, -0.2]) / np.linalg.norm([0.3, 0.8, -0.2]))
    q = np.array([0.3, -0.4, 0.5, 0.2])
    pos, jac = kernel_of(a).fk_jacobian(q)
    ref_pos, ref_jac = a.fk_jacobian(q)
    np.testing.assert_allclose(pos, ref_pos, rtol=0, atol=1e-14)
    np.testing.assert_allclose(jac, ref_jac, rtol=0, atol=1e-14)


def test_a_prismatic_joint_is_refused_with_its_name():
    model = pin.Model()
    parent = 0
    for i, name in enumerate(ARM_JOINT_NAMES):
        joint = pin.JointModelPZ() if i == 2 else pin.JointModelRY()
        parent = model.addJoint(parent, joint, pin.SE3.Identity(), name)
    model.addFrame(pin.Frame(EE_FRAME, parent, pin.SE3.Identity(), pin.OP_FRAME))
    with pytest.raises(IKError, match="'joint3' is JointModelPZ; allowed: revolute joints"):
        ProxsuiteSQP(ArmModel(model))


def test_kernel_refuses_a_tree_it_cannot_hold():
    c = arm().revolute_chain()
    with pytest.raises(ValueError, match="exactly 4 joints"):
        SqpKernel(c.parents[:3], c.placements[:3], c.axes[:3], 3, c.ee_placement, SETTINGS)
    with pytest.raises(ValueError, match=re.escape("joint 2 has parent 5, allowed 0..1")):
        SqpKernel([0, 5, 2, 3], c.placements, c.axes, c.ee_parent, c.ee_placement, SETTINGS)
    with pytest.raises(ValueError, match=re.escape("end-effector parent joint must be in 0..4, got 7")):
        SqpKernel(c.parents, c.placements, c.axes, 7, c.ee_placement, SETTINGS)
    with pytest.raises(ValueError, match="max_iterations and qp_max_iterations must be >= 1"):
        SqpKernel(c.parents, c.placements, c.axes, c.ee_parent, c.ee_placement, Settings(0, *[1.0] * 6, 1, 1.0, 1.0))


def test_every_setting_reaches_the_kernel_in_its_place():
    values = {
        "max_iterations": 7,
        "load_tolerance_m": 2e-7,
        "pitch_tolerance_rad": 3e-7,
        "damping": 4e-8,
        "residual_damping": 0.5,
        "step_tolerance_rad": 6e-6,
        "qp_eps_abs": 7e-11,
        "qp_max_iterations": 80,
        "qp_rho": 9e-9,
        "qp_mu_eq": 1.1e-5,
    }
    solver = ProxsuiteSQP(arm(), tolerance_m=1e-4, **values)
    for source in (solver.settings, solver._kernel.settings):
        assert {name: getattr(source, name) for name in values} == values
    with pytest.raises(AttributeError):
        solver.settings.damping = 1.0


def test_a_kernel_built_from_another_source_is_refused(tmp_path, monkeypatch):
    from methods.ik import proxsuite_sqp

    edited = tmp_path / "sqp_kernel.cpp"
    edited.write_bytes(proxsuite_sqp._KERNEL_SOURCE.read_bytes() + b"// edited\n")
    monkeypatch.setattr(proxsuite_sqp, "_KERNEL_SOURCE", edited)
    monkeypatch.setenv(proxsuite_sqp.PATH_VARIABLE, "compiled")
    proxsuite_sqp.kernel_problem.cache_clear()
    proxsuite_sqp._kernel_module.cache_clear()
    try:
        with pytest.raises(ConfigError, match=re.escape("rebuild it with `pip install -e .`, or use ik=slsqp")):
            ProxsuiteSQP(arm())
    finally:
        proxsuite_sqp.kernel_problem.cache_clear()
        proxsuite_sqp._kernel_module.cache_clear()


def test_solver_settings_reach_the_kernel():
    """max_iterations=1 stops the compiled loop after one iteration (a setting not passed would not)."""
    a = arm()
    q_prev = np.array([0.0, -0.3, 0.4, -0.1])
    target = a.fk(np.array([0.1, -0.2, 0.3, -0.1])) + np.array([0.0, 0.0, 0.005])
    one = ProxsuiteSQP(a, max_iterations=1).solve_leader(target, q_prev, 0.08)
    many = ProxsuiteSQP(a).solve_leader(target, q_prev, 0.08)
    assert one.iterations == 1
    assert many.iterations > 1
    assert many.target_residual_m < one.target_residual_m


def test_solve_step_is_the_box_the_clipped_start_solve_and_the_clipped_answer():
    from bench.ik_benchmark import role_problems
    from methods.ik.ik_problem import IKProblem
    from methods.ik.sqp_python_loop import SqpPythonLoop, SqpSettings

    a = arm()
    fields = SqpSettings.__dataclass_fields__
    compiled, python = kernel_of(a), SqpPythonLoop(a, SqpSettings(*[getattr(SETTINGS, f) for f in fields]))
    with pytest.raises(RuntimeError, match="set_limits"):
        compiled.solve_step(np.zeros(3), np.zeros(4), 0.08, False, np.zeros(3), 0.0)
    with pytest.raises(ValueError, match="lower <= upper"):
        compiled.set_limits(a.upper, a.lower, a.velocity_limit)
    none = np.zeros(3)
    for loop in (compiled, python):
        loop.set_limits(a.lower, a.upper, a.velocity_limit)
        for target, q_prev, dt_s in role_problems("random", "leader")[:20]:
            p = IKProblem.build(a, target, q_prev, dt_s)
            q_ref, it_ref = loop.solve(target, p.start(), p.box_lower, p.box_upper, False, none, 0.0)
            q_ref = np.minimum(np.maximum(q_ref, p.box_lower), p.box_upper)
            q, iterations, code = loop.solve_step(target, q_prev, dt_s, False, none, 0.0)
            assert code == 0 and iterations == it_ref and np.array_equal(q, q_ref)
        q_out = a.upper + 0.5  # beyond the limits by more than a step: the box is empty, nothing solved
        q, iterations, code = loop.solve_step(np.array([0.2, 0.0, 0.2]), q_out, 0.08, False, none, 0.0)
        assert code == 1 and iterations == 0 and np.array_equal(q, q_out)
        bad = [  # not finite, or a period / length not > 0: nothing solved, q_prev back, code 3
            (np.array([np.nan, 0.0, 0.2]), np.zeros(4), 0.08, False, none, 0.0),
            (np.zeros(3), np.array([0.0, np.inf, 0.0, 0.0]), 0.08, False, none, 0.0),
            (np.zeros(3), np.zeros(4), 0.0, False, none, 0.0),
            (np.zeros(3), np.zeros(4), 0.08, True, np.array([0.0, np.nan, 0.0]), 0.65),
            (np.zeros(3), np.zeros(4), 0.08, True, none, -1.0),
        ]
        for args in bad:
            q, iterations, code = loop.solve_step(*args)
            assert code == 3 and iterations == 0 and np.array_equal(q, args[1])
