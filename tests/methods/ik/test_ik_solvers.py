"""Both IK solvers on generated problems: limits, rate limits and pitch always hold; residuals when feasible."""

import functools
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from methods.ik.arm_model import ArmModel
from methods.ik.ik_solver import IKStatus
from methods.ik.proxsuite_sqp import ProxsuiteSQP
from methods.ik.slsqp_ik import SlsqpIK
from sims.assets import urdf_path

DT_S = 0.08
LOAD_M = 0.65
SOLVERS = ("proxsuite", "slsqp")
HYP = settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@functools.cache
def arm() -> ArmModel:
    return ArmModel.from_urdf(urdf_path())


@functools.cache
def solver(name: str):
    return ProxsuiteSQP(arm()) if name == "proxsuite" else SlsqpIK(arm())


def horizontal_q(u: np.ndarray) -> np.ndarray | None:
    """Map u in [0, 1]^3 to joints with q4 = -(q2 + q3); None if q4 leaves its limits."""
    a = arm()
    q = np.empty(4)
    q[:3] = a.lower[:3] + u * (a.upper[:3] - a.lower[:3])
    q[3] = -(q[1] + q[2])
    return q if a.within_limits(q) else None


unit3 = st.lists(st.floats(0.0, 1.0), min_size=3, max_size=3).map(np.array)
unit_step = st.lists(st.floats(-0.95, 0.95), min_size=4, max_size=4).map(np.array)
direction = (
    st.lists(st.floats(-1.0, 1.0), min_size=3, max_size=3).map(np.array).filter(lambda v: np.linalg.norm(v) > 0.1)
)


def reachable_problem(u, step):
    """(q_true, q_prev, target): q_true horizontal within limits, q_prev inside its rate box."""
    q_true = horizontal_q(u)
    if q_true is None:
        return None
    a = arm()
    q_prev = np.clip(q_true + step * a.velocity_limit * DT_S, a.lower, a.upper)
    return q_true, q_prev, a.fk(q_true)


def check_invariants(result, q_prev):
    a = arm()
    assert np.all(result.q >= a.lower - 1e-12) and np.all(result.q <= a.upper + 1e-12)
    assert np.all(np.abs(result.q - q_prev) <= a.velocity_limit * DT_S + 1e-12)
    np.testing.assert_allclose(result.position, a.fk(result.q), atol=1e-14)
    assert result.pitch_residual_rad == pytest.approx(abs(a.gripper_pitch(result.q)), abs=1e-15)
    assert result.status in (IKStatus.SOLVED, IKStatus.TARGET_OUT_OF_REACH, IKStatus.EQUALITY_INFEASIBLE)
    assert result.feasible == (result.status == IKStatus.SOLVED)
    if result.feasible:
        assert result.pitch_residual_rad <= 1e-7


@pytest.mark.parametrize("name", SOLVERS)
@HYP
@given(u=unit3, step=unit_step)
def test_leader_reaches_reachable_targets(name, u, step):
    problem = reachable_problem(u, step)
    if problem is None:
        return
    q_true, q_prev, target = problem
    result = solver(name).solve_leader(target, q_prev, DT_S)
    check_invariants(result, q_prev)
    assert math.isnan(result.load_length_residual_m)
    assert result.feasible, result
    # The SQP reaches round-off; SLSQP stops on its objective's precision goal and promises only its own
    # tolerance_m (1e-4 m): one reachable case near a joint limit ends at 3.4e-5 m.
    assert result.target_residual_m <= (1e-6 if name == "proxsuite" else solver(name).tolerances.target_m)
    assert np.linalg.norm(arm().fk(result.q) - target) == pytest.approx(result.target_residual_m, abs=1e-15)


@pytest.mark.parametrize("name", SOLVERS)
@HYP
@given(u=unit3, step=unit_step, direction=direction, offset=st.floats(-0.02, 0.02), length=st.floats(0.3, 0.8))
def test_follower_respects_constraints(name, u, step, direction, offset, length):
    problem = reachable_problem(u, step)
    if problem is None:
        return
    q_true, q_prev, p_true = problem
    leader = p_true + length * direction / np.linalg.norm(direction)
    target = p_true + offset * np.array([1.0, -0.5, 0.3])
    result = solver(name).solve_follower(target, leader, length, q_prev, DT_S)
    check_invariants(result, q_prev)
    measured = abs(np.linalg.norm(leader - arm().fk(result.q)) - length)
    assert result.load_length_residual_m == pytest.approx(measured, abs=1e-15)
    if result.feasible:
        assert measured <= 1e-6
    else:
        assert result.status == IKStatus.EQUALITY_INFEASIBLE
        assert measured > 1e-7 or result.pitch_residual_rad > 1e-7


@pytest.mark.parametrize("name", SOLVERS)
def test_follower_solves_nearly_all_feasible_problems(name):
    """Every problem has a feasible point (q_true); a local method may miss a few near singularities."""
    rng = np.random.default_rng(7)
    solved = as_good = total = 0
    while total < 150:
        problem = reachable_problem(rng.uniform(size=3), rng.uniform(-0.95, 0.95, size=4))
        if problem is None:
            continue
        q_true, q_prev, p_true = problem
        d = rng.normal(size=3)
        leader = p_true + LOAD_M * d / np.linalg.norm(d)
        target = p_true + rng.normal(scale=0.005, size=3)
        result = solver(name).solve_follower(target, leader, LOAD_M, q_prev, DT_S)
        total += 1
        solved += result.feasible
        if result.feasible:
            assert result.load_length_residual_m <= 1e-6
            # at least as close to the target as the known feasible point (a local method may
            # settle in a worse local minimum now and then)
            as_good += result.target_residual_m <= np.linalg.norm(p_true - target) + 1e-6
    assert solved >= 0.97 * total
    assert as_good >= 0.95 * total


@HYP
@given(u=unit3, step=unit_step)
def test_solvers_agree_on_the_leader(u, step):
    problem = reachable_problem(u, step)
    if problem is None:
        return
    _, q_prev, target = problem
    a, b = solver("proxsuite").solve_leader(target, q_prev, DT_S), solver("slsqp").solve_leader(target, q_prev, DT_S)
    assert a.feasible and b.feasible
    # the target is reachable by construction: the SQP gets there, at least as close as SLSQP,
    # which may stop anywhere inside its tolerance (seen: 3.4e-5 m; so no test of equal positions)
    assert a.target_residual_m <= 1e-6
    assert a.target_residual_m <= b.target_residual_m + 1e-9


def test_solvers_agree_on_the_follower():
    rng = np.random.default_rng(8)
    agree = total = 0
    while total < 100:
        problem = reachable_problem(rng.uniform(size=3), rng.uniform(-0.5, 0.5, size=4))
        if problem is None:
            continue
        _, q_prev, p_true = problem
        d = rng.normal(size=3)
        leader = p_true + LOAD_M * d / np.linalg.norm(d)
        target = p_true + rng.normal(scale=0.005, size=3)
        a = solver("proxsuite").solve_follower(target, leader, LOAD_M, q_prev, DT_S)
        b = solver("slsqp").solve_follower(target, leader, LOAD_M, q_prev, DT_S)
        if not (a.feasible and b.feasible):
            continue
        total += 1
        agree += abs(a.target_residual_m - b.target_residual_m) <= 1e-6
    # both are local methods from the same start: they may settle in different local minima rarely
    assert agree >= 0.97 * total


@pytest.mark.parametrize("name", SOLVERS)
def test_far_target_is_reported(name):
    q_prev = np.array([0.0, 0.0, 0.3, -0.3])
    result = solver(name).solve_leader(np.array([1.0, 0.5, 0.2]), q_prev, DT_S)
    check_invariants(result, q_prev)
    assert not result.feasible
    assert result.status == IKStatus.TARGET_OUT_OF_REACH
    assert result.target_residual_m > 0.3


@pytest.mark.parametrize("name", SOLVERS)
def test_target_outside_the_rate_box_is_reported(name):
    q_prev = np.array([0.0, 0.2, 0.3, -0.5])
    target = arm().fk(np.array([0.8, 0.2, 0.3, -0.5]))  # joint1 would need 0.8 rad in one 0.08 s step
    result = solver(name).solve_leader(target, q_prev, DT_S)
    check_invariants(result, q_prev)
    assert not result.feasible and result.status == IKStatus.TARGET_OUT_OF_REACH
    assert result.q[0] == pytest.approx(0.32, abs=1e-9)  # ran to the rate limit
    # a long enough period reaches it
    assert solver(name).solve_leader(target, q_prev, 1.0).feasible


@pytest.mark.parametrize("name", SOLVERS)
def test_unreachable_load_length_is_reported(name):
    q_prev = np.array([0.0, 0.2, 0.3, -0.5])
    p = arm().fk(q_prev)
    leader = p + np.array([0.0, 2.0, 0.0])  # 2 m away, the rod is 0.65 m
    result = solver(name).solve_follower(p, leader, LOAD_M, q_prev, DT_S)
    check_invariants(result, q_prev)
    assert not result.feasible and result.status == IKStatus.EQUALITY_INFEASIBLE
    assert result.load_length_residual_m > 1.0


@pytest.mark.parametrize("name", SOLVERS)
def test_pitch_unreachable_in_one_step_is_reported(name):
    q_prev = np.array([0.0, 0.5, 0.5, 0.5])  # pitch 1.5 rad; one step corrects at most 3 x 0.32 rad
    result = solver(name).solve_leader(arm().fk(q_prev), q_prev, DT_S)
    check_invariants(result, q_prev)
    assert not result.feasible and result.status == IKStatus.EQUALITY_INFEASIBLE
    assert result.pitch_residual_rad == pytest.approx(1.5 - 3 * 0.32, abs=1e-6)


@pytest.mark.parametrize("name", SOLVERS)
def test_q_prev_far_outside_limits_is_reported(name):
    q_prev = np.array([0.0, 0.0, 0.3, -0.3])
    q_prev[0] = arm().upper[0] + 1.0
    result = solver(name).solve_leader(np.array([0.2, 0.0, 0.2]), q_prev, DT_S)
    assert not result.feasible and result.status == IKStatus.EMPTY_BOUNDS
    assert result.q[0] == pytest.approx(q_prev[0] - 0.32)


@pytest.mark.parametrize("name", SOLVERS)
def test_a_non_finite_iterate_is_a_numerical_failure_not_a_solution(name):
    """A leader 1e30 m away makes the load-length terms overflow; NaN must not pass as solved."""
    a = arm()
    q_prev = np.array([0.0, -0.3, 0.4, -0.1])
    result = solver(name).solve_follower(a.fk(q_prev), np.array([1e30, 0.0, 0.0]), LOAD_M, q_prev, DT_S)
    assert not result.feasible
    assert np.isfinite(result.q).all()
    assert np.all(result.q >= a.lower) and np.all(result.q <= a.upper)
    assert np.all(np.abs(result.q - q_prev) <= a.velocity_limit * DT_S + 1e-12)
