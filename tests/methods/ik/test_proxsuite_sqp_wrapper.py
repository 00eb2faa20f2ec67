"""ProxsuiteSQP's float wrapper against `IKProblem.build` / `IKProblem.result` (the shared path), to the bit."""

import math

import numpy as np
import pytest

from bench.ik_benchmark import arm, role_problems
from methods.errors import ConfigError, IKError
from methods.ik.ik_solver_base import IKSolverBase
from methods.ik.proxsuite_sqp import ProxsuiteSQP


def _same(a, b) -> bool:
    fields = ("target_residual_m", "load_length_residual_m", "pitch_residual_rad")
    return (
        np.array_equal(a.q, b.q) and np.array_equal(a.position, b.position) and a.iterations == b.iterations
        and a.status == b.status and a.feasible == b.feasible
        and all(np.array_equal(getattr(a, k), getattr(b, k), equal_nan=True) for k in fields)
    )


@pytest.fixture(scope="module")
def solver():
    return ProxsuiteSQP(arm())


@pytest.mark.parametrize("kind", ["track", "random"])
def test_wrapper_gives_the_shared_paths_results(solver, kind):
    for x in role_problems(kind, "leader"):
        assert _same(solver.solve_leader(*x), IKSolverBase.solve_leader(solver, *x))
    for x in role_problems(kind, "follower"):
        assert _same(solver.solve_follower(*x), IKSolverBase.solve_follower(solver, *x))


def test_empty_bounds_and_bad_inputs_take_the_shared_path(solver):
    a = solver.arm
    q_out = a.upper + 0.5  # beyond the limits by more than a step: the bounds are empty
    fast, shared = solver.solve_leader(np.array([0.2, 0.0, 0.2]), q_out, 0.08), None
    shared = IKSolverBase.solve_leader(solver, np.array([0.2, 0.0, 0.2]), q_out, 0.08)
    assert fast.status == "empty_bounds" and _same(fast, shared)
    with pytest.raises(IKError, match="target_base must be finite"):
        solver.solve_leader(np.array([math.nan, 0.0, 0.2]), np.zeros(4), 0.08)
    with pytest.raises(IKError, match="q_prev must have shape"):
        solver.solve_leader(np.zeros(3), np.zeros(3), 0.08)
    with pytest.raises(ConfigError, match="dt_s"):
        solver.solve_leader(np.zeros(3), np.zeros(4), 0.0)
    with pytest.raises(IKError, match="leader_ee_base must be finite"):
        solver.solve_follower(np.zeros(3), np.array([0.0, math.inf, 0.0]), 0.65, np.zeros(4), 0.08)
    with pytest.raises(IKError, match="q_prev must be finite"):
        solver.solve_follower(np.zeros(3), np.ones(3), 0.65, np.array([0.0, 0.0, math.nan, 0.0]), 0.08)
    with pytest.raises(ConfigError, match="load_length_m"):
        solver.solve_follower(np.zeros(3), np.ones(3), -1.0, np.zeros(4), 0.08)
