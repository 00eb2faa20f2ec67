"""Benchmarks of leader and follower IK: ProxsuiteSQP against the SLSQP reference on the same problems.

Each benchmark round is one solve, cycling through a fixed problem set (`bench.ik_benchmark.problems`:
``track``, what the harness solves each period, and ``random``, reachable configurations anywhere in
the joint range), so the reported median is the median time per solve. Residuals over the set go
into ``extra_info``. The speed-up against SLSQP is printed by ``python -m bench.ik_benchmark``, which
alternates the two solvers in one run; its short form runs here too.

Run ``pytest tests/benchmarks/test_bench_ik.py --benchmark-only -s`` to see the table.
"""

import functools
import itertools

import numpy as np
import pytest

from bench.ik_benchmark import (
    RESIDUAL_FLOOR_M,
    Comparison,
    arm,
    compare,
    markdown,
    problems,
    role_problems,
    solve_function,
)
from methods.ik.proxsuite_sqp import ProxsuiteSQP
from methods.ik.slsqp_ik import SlsqpIK


@functools.cache
def solver(name: str):
    return ProxsuiteSQP(arm()) if name == "proxsuite" else SlsqpIK(arm())


def _summary(results) -> dict:
    target = np.array([r.target_residual_m for r in results])
    load = np.array([r.load_length_residual_m for r in results])
    return {
        "feasible": int(sum(r.feasible for r in results)),
        "problems": len(results),
        "target_residual_median_m": float(np.median(target)),
        "target_residual_max_m": float(np.max(target)),
        "load_residual_max_m": float(np.nanmax(load)) if np.any(np.isfinite(load)) else float("nan"),
        "iterations_mean": float(np.mean([r.iterations for r in results])),
    }


@pytest.mark.parametrize("kind", ["track", "random"])
@pytest.mark.parametrize("role", ["leader", "follower"])
@pytest.mark.parametrize("name", ["proxsuite", "slsqp"])
def test_bench_ik(benchmark, name, role, kind):
    args = role_problems(kind, role)
    solve = solve_function(solver(name), role)
    results = [solve(*x) for x in args]
    summary = _summary(results)
    benchmark.extra_info.update(summary)
    cycle = itertools.cycle(args)
    reps = 3 if name == "proxsuite" else 1
    benchmark.pedantic(lambda: solve(*next(cycle)), rounds=reps * len(args), iterations=1, warmup_rounds=5)
    print(f"\n{name:9s} {role:8s} {kind:6s} {summary}")
    assert summary["feasible"] >= 0.95 * len(args)
    for r in results:
        if r.feasible and role == "follower":
            assert r.load_length_residual_m <= 1e-6


@pytest.mark.parametrize("kind", ["track", "random"])
def test_proxsuite_residuals_match_slsqp(kind):
    """Not a timing: on the benchmark sets the SQP is at least as accurate as the reference."""
    for role in ("leader", "follower"):
        solve_p, solve_s = solve_function(solver("proxsuite"), role), solve_function(solver("slsqp"), role)
        for x in role_problems(kind, role):
            p, s = solve_p(*x), solve_s(*x)
            if not (p.feasible and s.feasible):
                continue
            if role == "leader":
                assert p.target_residual_m <= max(s.target_residual_m, 1e-9)
            else:
                # the closing projection takes the load length to round-off, as SLSQP does
                assert p.load_length_residual_m <= 1e-12
                assert p.target_residual_m <= s.target_residual_m + RESIDUAL_FLOOR_M


def test_ik_benchmark_script_short_form():
    """The ratio script runs (one pass) and reports what the README quotes; the ratio is not asserted."""
    row = compare("track", "follower", rounds=1)
    assert isinstance(row, Comparison) and row.problems == len(problems("track")[1])
    assert row.feasible == (row.problems, row.problems)
    assert row.proxsuite_us > 0.0 and row.slsqp_us > 0.0
    assert row.load_residual_max_m[0] <= 1e-12 and row.target_equal_or_better
    table = markdown([row])
    assert "| track | follower |" in table and f"{row.speedup:.1f}x" in table
