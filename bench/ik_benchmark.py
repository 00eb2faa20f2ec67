"""``python -m bench.ik_benchmark``: ProxsuiteSQP against the SLSQP reference, interleaved, as ratios.

Both solvers get the same problems in the same run, in alternating passes over the problem set
(one pass of ProxSuite, one of SLSQP, and again), so a load that comes and goes on a shared
machine slows both alike and the ratio of their median solve times stays meaningful where the
absolute times do not. (Alternating single solves instead would time each solver with caches
the other just filled, which is no use as a figure of either.) Prints, per problem set and role, the median
solve time of each solver, the speed-up (SLSQP median / ProxSuite median), the feasible count, the
largest target and load-length residuals each reaches, and whether ProxSuite's target residual (the
objective) is equal or better on every problem both solve.

Two problem sets (`problems`):

- ``track``: what the harness solves each period: the leader's target moves 2 cm per step along a
  wavy path inside the reach disc at z = 0.2 m, q_prev is the previous solution; the follower's
  anchor (the leader's ee) sits 0.65 m away with a few mm of disagreement to absorb.
- ``random``: reachable horizontal-gripper configurations anywhere in the joint range, q_prev up to
  half the rate box away.

Example::

    python -m bench.ik_benchmark              # 20 rounds over 60 problems per set
    python -m bench.ik_benchmark --rounds 5
"""

from __future__ import annotations

import argparse
import functools
import gc
import math
import statistics
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from methods.ik.arm_model import ArmModel
from methods.ik.ik_solver import IKResult
from methods.ik.planar_arm import PlanarArm
from methods.ik.proxsuite_sqp import ProxsuiteSQP
from methods.ik.reach_disc import reach_disc
from methods.ik.slsqp_ik import SlsqpIK
from sims.assets import urdf_path

DT_S = 0.08
LOAD_M = 0.65
N_PROBLEMS = 60
KINDS = ("track", "random")
ROLES = ("leader", "follower")
#: Target residuals closer than this count as equal: both solvers are then at round-off [m].
RESIDUAL_FLOOR_M = 1e-9


@functools.cache
def arm() -> ArmModel:
    """The project's arm model (cached)."""
    return ArmModel.from_urdf(urdf_path())


@functools.cache
def problems(kind: str) -> tuple[list[tuple], list[tuple]]:
    """(leader problems, follower problems) of set ``kind``: argument tuples for solve_leader / solve_follower."""
    if kind not in KINDS:
        raise ValueError(f"problem set must be one of {KINDS}, got {kind!r}")
    a = arm()
    rng = np.random.default_rng(12)
    leaders, followers = [], []
    if kind == "track":
        disc = reach_disc(a, 0.2)
        centre = np.array([*disc.center_base_xy, 0.2])
        q = PlanarArm.from_arm(a).solve_point(centre)[0]
        solver = ProxsuiteSQP(a)
        for k in range(N_PROBLEMS):
            s = 0.02 * k  # 2 cm per period along the path
            target = centre + np.array([0.05 * math.sin(s / 0.07), 0.06 * math.sin(s / 0.11), 0.0])
            leaders.append((target, q.copy(), DT_S))
            lateral = np.array([0.0, LOAD_M, 0.0]) + rng.normal(scale=0.003, size=3)
            followers.append((target + rng.normal(scale=0.002, size=3), target + lateral, LOAD_M, q.copy(), DT_S))
            q = solver.solve_leader(target, q, DT_S).q
    else:
        while len(leaders) < N_PROBLEMS:
            q_true = rng.uniform(a.lower, a.upper)
            q_true[3] = -(q_true[1] + q_true[2])
            if not a.within_limits(q_true):
                continue
            q_prev = np.clip(q_true + rng.uniform(-0.5, 0.5, 4) * a.velocity_limit * DT_S, a.lower, a.upper)
            p = a.fk(q_true)
            d = rng.normal(size=3)
            leaders.append((p, q_prev, DT_S))
            followers.append(
                (p + rng.normal(scale=0.003, size=3), p + LOAD_M * d / np.linalg.norm(d), LOAD_M, q_prev, DT_S)
            )
    return leaders, followers


def role_problems(kind: str, role: str) -> list[tuple]:
    """The argument tuples of set ``kind`` for ``role`` ("leader" or "follower")."""
    return problems(kind)[0 if role == "leader" else 1]


def solve_function(solver: ProxsuiteSQP | SlsqpIK, role: str) -> Callable[..., IKResult]:
    """The solver's entry point for ``role`` ("leader" or "follower")."""
    return solver.solve_leader if role == "leader" else solver.solve_follower


@dataclass(frozen=True)
class Comparison:
    """One set and role: median solve times, speed-up and residuals of both solvers."""

    kind: str
    role: str
    proxsuite_us: float
    slsqp_us: float
    feasible: tuple[int, int]
    problems: int
    target_residual_max_m: tuple[float, float]
    load_residual_max_m: tuple[float, float]
    target_equal_or_better: bool

    @property
    def speedup(self) -> float:
        """SLSQP median / ProxSuite median."""
        return self.slsqp_us / self.proxsuite_us


def compare(kind: str, role: str, rounds: int) -> Comparison:
    """Time both solvers on set ``kind`` for ``role`` in ``rounds`` alternating passes each."""
    args = role_problems(kind, role)
    fast = solve_function(ProxsuiteSQP(arm()), role)
    ref = solve_function(SlsqpIK(arm()), role)
    fast_results = [fast(*x) for x in args]
    ref_results = [ref(*x) for x in args]
    both = [(p, s) for p, s in zip(fast_results, ref_results, strict=True) if p.feasible and s.feasible]
    better = all(p.target_residual_m <= s.target_residual_m + RESIDUAL_FLOOR_M for p, s in both)
    fast_s, ref_s = [], []
    gc_was_enabled = gc.isenabled()
    gc.disable()
    try:
        for _ in range(rounds):
            _time_pass(fast, args, fast_s)
            _time_pass(ref, args, ref_s)
    finally:
        if gc_was_enabled:
            gc.enable()
    return Comparison(
        kind=kind,
        role=role,
        proxsuite_us=1e6 * statistics.median(fast_s),
        slsqp_us=1e6 * statistics.median(ref_s),
        feasible=(sum(r.feasible for r in fast_results), sum(r.feasible for r in ref_results)),
        problems=len(args),
        target_residual_max_m=(_max(fast_results, "target_residual_m"), _max(ref_results, "target_residual_m")),
        load_residual_max_m=(_max(fast_results, "load_length_residual_m"), _max(ref_results, "load_length_residual_m")),
        target_equal_or_better=better,
    )


def _max(results: Sequence[IKResult], name: str) -> float:
    """Largest finite value of attribute ``name`` over ``results``; NaN when there is none (leader load)."""
    values = [v for r in results if math.isfinite(v := getattr(r, name))]
    return max(values) if values else math.nan


def _time_pass(solve: Callable[..., IKResult], args: Sequence[tuple], out: list[float]) -> None:
    """Solve every problem in ``args`` once, appending each solve's wall time [s] to ``out``."""
    for x in args:
        t0 = time.perf_counter()
        solve(*x)
        out.append(time.perf_counter() - t0)


def markdown(rows: Sequence[Comparison]) -> str:
    """The comparisons as a Markdown table."""
    lines = [
        "| set | role | ProxSuite SQP median [us] | SLSQP median [us] | speed-up | feasible (SQP / SLSQP) "
        "| max target residual SQP / SLSQP [m] | target residual equal or better "
        "| max load-length residual SQP / SLSQP [m] |",
        "|---|---|---:|---:|---:|---|---|---|---|",
    ]
    for r in rows:
        load = "-" if math.isnan(r.load_residual_max_m[0]) else "{:.1e} / {:.1e}".format(*r.load_residual_max_m)
        lines.append(
            f"| {r.kind} | {r.role} | {r.proxsuite_us:.0f} | {r.slsqp_us:.0f} | {r.speedup:.1f}x "
            f"| {r.feasible[0]} / {r.feasible[1]} of {r.problems} "
            "| {:.1e} / {:.1e} ".format(*r.target_residual_max_m)
            + f"| {'yes' if r.target_equal_or_better else 'no'} | {load} |"
        )
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the comparison on every set and role; progress on stderr, the Markdown table on stdout."""
    parser = argparse.ArgumentParser(prog="python -m bench.ik_benchmark", description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=20, help="passes over each problem set (default 20)")
    ns = parser.parse_args(argv)
    if ns.rounds < 1:
        parser.error(f"--rounds must be >= 1, got {ns.rounds}")
    rows = []
    for kind in KINDS:
        for role in ROLES:
            rows.append(compare(kind, role, ns.rounds))
            r = rows[-1]
            line = f"{kind:6s} {role:8s} {r.proxsuite_us:6.0f} us vs {r.slsqp_us:6.0f} us: {r.speedup:.1f}x"
            print(line, file=sys.stderr)
    print(markdown(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
