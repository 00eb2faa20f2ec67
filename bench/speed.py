"""``python -m bench.speed``: every figure of the README's Speed table in one run, with the machine's load.

Each figure is printed with the one-minute load average (``os.getloadavg``) taken just before it
was measured, and the command that reproduces it on its own; the commit is printed once at the
top. Nothing is asserted about times (the machine is shared): this script measures and prints.
``--quick`` takes fewer repetitions and shorter forms, and skips the slowest rows (a test runs it
and checks the output's structure only).

Rows (`bench.speed_figures`, `bench.speed_harness_figures`): the whole ``python -m bench
sim=kinematic`` process; the kinematic PNG trial loop on the paper scenario with both
references; leader and follower IK on both SQP paths, their speed-up over SLSQP and residuals;
the SLQ MPC period (both robots, N = 20); the RRT-sampling period; ``conditions=lab`` against
``ideal``; the whole PyBullet trial and its share of plain ``stepSimulation``; a short sweep's
per-trial overhead and the warm and joblib launchers against a sequential sweep; PRM on one world and on every
planning world; OMPL's planners; the motion check; the emulated OpenCR bus exchange and the
paced loop's jitter. The install time is not measured here (a fresh venv: see the README).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

from bench.speed_figures import Figure, load

__all__ = ["COLUMNS", "main", "markdown", "measure"]

#: Columns of every printed row, in order.
COLUMNS = ("figure", "value", "load_1min", "command")
#: The value printed for a row ``--quick`` leaves out.
SKIPPED = "skipped in --quick"


def _guarded(name: str, command: str, measure_rows: Callable[[], Figure | list[Figure]]) -> list[Figure]:
    """The rows of ``measure_rows``, or one row saying why it could not measure (the run goes on)."""
    try:
        rows = measure_rows()
    except Exception as exc:  # noqa: BLE001 - one broken figure must not hide the others
        return [Figure(name, f"not measured: {type(exc).__name__}: {exc}", load(), command)]
    return rows if isinstance(rows, list) else [rows]


def measure(quick: bool) -> list[Figure]:
    """Every figure, in the order printed."""
    from bench import speed_figures as f
    from bench import speed_harness_figures as h
    from bench.plan_benchmark import planning_worlds

    n = 1 if quick else 5
    figures: list[Figure] = []
    with tempfile.TemporaryDirectory(prefix="bench_speed_") as tmp:
        out = Path(tmp)
        figures += _guarded("process", "time python -m bench sim=kinematic", lambda: f.process_wall(n, out))
        for reference in ("polyline", "exact"):
            figures += _guarded(f"trial loop {reference}", "python -m bench.speed",
                                lambda r=reference: f.trial_loop(n, r))
        figures += _guarded("IK medians", "python -m bench.ik_benchmark", lambda: f.ik_medians(1 if quick else 20))
        figures += _guarded("IK speed-up", "python -m bench.ik_benchmark", lambda: f.ik_speed_up(1 if quick else 5))
        figures += _guarded("SLQ MPC", "pytest tests/benchmarks/test_bench_baselines.py",
                            lambda: f.mpc_period(10 if quick else 200))
        figures += _guarded("RRT", "pytest tests/benchmarks/test_bench_baselines.py",
                            lambda: f.rrt_period(20 if quick else 500))
        figures += _guarded("conditions", "pytest tests/benchmarks/test_bench_conditions.py",
                            lambda: f.conditions_ratio(1 if quick else 15))
        figures += _guarded("PyBullet", "python -m bench", lambda: f.pybullet_trial(4.0 if quick else None))
        figures += _guarded("sweep", "python -m bench -m", lambda: f.sweep_overhead(2 if quick else 10, out))
        if quick:
            figures.append(Figure("kinematic sweep, warm and joblib launchers vs sequential", SKIPPED, load(),
                                  "python -m bench.sweep_benchmark"))
        else:
            figures += _guarded("parallel sweep", "python -m bench.sweep_benchmark", lambda: h.parallel_sweep(10))
        figures += _guarded("PRM search", "python -m bench.plan_benchmark",
                            lambda: f.planner_search(2 if quick else 10, ["corridor_bend"]))
        worlds = planning_worlds()
        figures += _guarded("PRM every world", "python -m bench.plan_benchmark",
                            lambda: f.planner_search(1 if quick else 5, worlds))
        for planner in ("ompl_prm", "prmstar", "rrtconnect", "bitstar", "fmt"):
            if quick:
                figures.append(Figure(f"{planner} search", SKIPPED, load(), "python -m bench.plan_benchmark"))
            else:
                figures += _guarded(f"{planner} search", "python -m bench.plan_benchmark",
                                    lambda pl=planner: f.planner_search(1, worlds[:4], pl))
        figures += _guarded("motion check", "pytest tests/benchmarks/test_bench_planning.py",
                            lambda: h.motion_check(100 if quick else 400))
        figures += _guarded("hardware loop", "pytest tests/benchmarks/test_bench_hardware_loop.py",
                            lambda: h.hardware_loop(20 if quick else 200, 5 if quick else 25))
    return figures


def markdown(figures: Sequence[Figure]) -> str:
    """The figures as a Markdown table with ``COLUMNS``."""
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + " --- |" * len(COLUMNS)]
    lines += [f"| {x.name} | {x.value} | {x.load_1min:.2f} | `{x.command}` |" for x in figures]
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Measure and print; returns the exit status."""
    parser = argparse.ArgumentParser(prog="python -m bench.speed", description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions (for a test; figures noisier)")
    args = parser.parse_args(argv)
    from bench.provenance import provenance

    info = provenance()
    print(f"commit {info['git_commit']}{' (dirty)' if info['git_dirty'] else ''}, "
          f"cores {os.cpu_count()}, load average {' '.join(f'{x:.2f}' for x in os.getloadavg())}, "
          f"{'quick' if args.quick else 'full'} run", flush=True)
    figures = measure(args.quick)
    print(markdown(figures))
    print(f"load average at the end {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
