"""``python -m bench.speed``: the cheap figures of the README's Speed table in one run.

Each figure is printed with the machine's load average (``os.getloadavg``) taken just before it was
measured, and the command that reproduces it on its own; the commit is printed once at the top.
Nothing is asserted about times (the machine is shared): this script measures and prints.
``--quick`` takes fewer repetitions (a test runs it and checks the output's structure only).

Figures: the whole ``python -m bench sim=kinematic`` process [s]; the kinematic PNG trial loop on the
paper scenario [s]; leader and follower IK medians on both SQP paths (compiled kernel and Python
loop) [µs]; the SLQ MPC period, both robots, N = 20 [ms]; a short kinematic sweep's per-trial
overhead beyond the trials' own ``wall_time_s`` [s]; PRM's median search on one world [ms].
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

#: Columns of every printed row, in order.
COLUMNS = ("figure", "value", "load_1min", "command")


@dataclass(frozen=True)
class Figure:
    """One measured figure.

    Attributes:
        name: What was measured (a few words, with its unit in brackets).
        value: The figure as printed (median, and the spread where there is one).
        load_1min: One-minute load average just before the measurement.
        command: The command that reproduces it on its own.
    """

    name: str
    value: str
    load_1min: float
    command: str


def _load() -> float:
    return os.getloadavg()[0]


def _spread(xs: Sequence[float], scale: float, fmt: str) -> str:
    """Median and range of ``xs`` times ``scale``, formatted with ``fmt``."""
    med = statistics.median(xs) * scale
    return f"{med:{fmt}} (min {min(xs) * scale:{fmt}}, max {max(xs) * scale:{fmt}}, n={len(xs)})"


def _env() -> dict[str, str]:
    env = dict(os.environ)
    root = str(Path(__file__).resolve().parent.parent)
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


def process_wall(runs: int, out_dir: Path) -> Figure:
    """Wall time of whole ``python -m bench sim=kinematic`` processes [s]."""
    load = _load()
    times = []
    for i in range(runs):
        cmd = [sys.executable, "-m", "bench", "sim=kinematic", f"hydra.run.dir={out_dir / f'run{i}'}"]
        tic = time.perf_counter()
        done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=_env())
        times.append(time.perf_counter() - tic)
        if done.returncode != 0:
            raise RuntimeError(f"{' '.join(cmd)} failed: {done.stderr.strip().splitlines()[-1:]}")
    return Figure("whole `python -m bench sim=kinematic` process [s]", _spread(times, 1.0, ".2f"), load,
                  "time python -m bench sim=kinematic")


def trial_loop(runs: int) -> Figure:
    """Wall time of ``Trial.run`` for the kinematic PNG trial on the paper scenario [s]."""
    from omegaconf import OmegaConf

    from bench.config_check import compose_config
    from bench.trial import Trial

    cfg = OmegaConf.to_container(compose_config(["sim=kinematic", "log_mcap=false"]), resolve=True)
    load = _load()
    times = []
    for _ in range(runs):
        trial = Trial(cfg)
        tic = time.perf_counter()
        outcome = trial.run()
        times.append(time.perf_counter() - tic)
        if not outcome.metrics["reached_goal"]:
            raise RuntimeError(f"the paper trial failed: {outcome.metrics['failure']}")
    return Figure("kinematic PNG trial loop, paper scenario [s]", _spread(times, 1.0, ".3f"), load,
                  "pytest tests/benchmarks/test_bench_trial.py --benchmark-only -k 'png and not slsqp'")


def _median_solve_s(solve: Callable, args: Sequence[tuple], passes: int) -> list[float]:
    for x in args[:5]:
        solve(*x)
    times = []
    for _ in range(passes):
        for x in args:
            tic = time.perf_counter()
            solve(*x)
            times.append(time.perf_counter() - tic)
    return times


def ik_medians(passes: int) -> list[Figure]:
    """Leader and follower IK median solve times on the compiled and the Python SQP path [µs]."""
    from bench.ik_benchmark import arm, role_problems, solve_function
    from methods.ik.proxsuite_sqp import PATH_VARIABLE, ProxsuiteSQP

    figures = []
    before = os.environ.get(PATH_VARIABLE)
    try:
        for path in ("compiled", "python"):
            os.environ[PATH_VARIABLE] = "auto" if path == "compiled" else "python"
            solver = ProxsuiteSQP(arm())
            for role in ("leader", "follower"):
                load = _load()
                times = _median_solve_s(solve_function(solver, role), role_problems("track", role), passes)
                figures.append(Figure(
                    f"{role} IK, SQP {solver.path} path, `track` set, median [µs]",
                    f"{statistics.median(times) * 1e6:.1f} (p90 {sorted(times)[int(0.9 * len(times))] * 1e6:.1f})",
                    load,
                    f"{PATH_VARIABLE}={os.environ[PATH_VARIABLE]} "
                    "pytest tests/benchmarks/test_bench_ik.py --benchmark-only -k 'proxsuite and track'"))
    finally:
        if before is None:
            os.environ.pop(PATH_VARIABLE, None)
        else:
            os.environ[PATH_VARIABLE] = before
    return figures


def mpc_period(periods: int) -> Figure:
    """One SLQ MPC control period for both robots, N = 20, warm-started on the paper scenario [ms]."""
    import numpy as np

    from methods.ik.arm_model import ArmModel
    from methods.mpc.omx_kinematics import OmxKinematics
    from methods.mpc.reference_trajectory import ReferenceTrajectory
    from methods.mpc.slq_mpc import SlqMpc
    from methods.robot_state import Pose2D
    from methods.unicycle import integrate_unicycle
    from sims.assets import urdf_path

    def paper_path(r: float, n_line: int = 5, n_arc: int = 20, z: float = 0.2) -> np.ndarray:
        pts = [(r, -1 + i / n_line) for i in range(n_line)]
        pts += [(r * math.cos(a), r * math.sin(a)) for a in np.linspace(0, math.pi, n_arc + 1)]
        pts += [(-r, -i / n_line) for i in range(1, n_line + 1)]
        return np.array([(x, y, z) for x, y in pts])

    q0 = np.array([0.0, 0.08599610, 0.89377138, -0.97976748])
    kin = OmxKinematics.from_arm_model(ArmModel.from_urdf(urdf_path()))
    paths = [paper_path(1.0), paper_path(1.65)]
    times = ReferenceTrajectory.synchronised_times(np.stack(paths), 0.15)
    mpcs = [SlqMpc(p, kin, waypoint_times_s=times, horizon=20, iterations=3) for p in paths]
    poses, qs, t = [Pose2D(1.0, -1.15, math.pi / 2), Pose2D(1.65, -1.15, math.pi / 2)], [q0, q0], 0.0
    load = _load()
    samples = []
    for k in range(10 + periods):
        tic = time.perf_counter()
        for a in range(2):
            cmd = mpcs[a].command(poses[a], qs[a], t)
            poses[a] = integrate_unicycle(poses[a], cmd.v, cmd.omega, 0.08)
            qs[a] = cmd.joints
        if k >= 10:  # past the cold start
            samples.append(time.perf_counter() - tic)
        t += 0.08
    return Figure("SLQ MPC period, both robots, N = 20 [ms]", _spread(samples, 1e3, ".2f"), load,
                  "pytest tests/benchmarks/test_bench_baselines.py --benchmark-only -k slq")


def sweep_overhead(trials: int, out_dir: Path) -> Figure:
    """Per-trial wall time of a kinematic sweep beyond the trials' own ``wall_time_s`` [s]."""
    from bench.results_table import load_results

    sweep_dir = out_dir / "sweep"
    cmd = [sys.executable, "-m", "bench", "-m", "sim=kinematic", f"seed=range({trials})", "log_mcap=false",
           "progress=false", f"hydra.sweep.dir={sweep_dir}"]
    load = _load()
    tic = time.perf_counter()
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=_env())
    wall = time.perf_counter() - tic
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed: {done.stderr.strip().splitlines()[-1:]}")
    table = load_results(sweep_dir)
    own = float(table["wall_time_s"].sum())
    per_trial = (wall - own) / len(table)
    return Figure(f"{len(table)}-trial kinematic sweep, per-trial overhead beyond the trials [s]",
                  f"{per_trial:.3f} (process {wall:.2f} s, trials' own {own:.2f} s)", load,
                  f"python -m bench -m sim=kinematic 'seed=range({trials})' log_mcap=false")


def planner_search(seeds: int, world: str = "corridor_bend") -> Figure:
    """PRM's median search time on one world [ms] (wall; CPU beside it)."""
    from bench.plan_benchmark import run

    load = _load()
    runs = run(world, "prm", range(seeds))
    if not runs.search_s:
        raise RuntimeError(f"PRM solved no seed of {world}: {runs.failures[:1]}")
    return Figure(f"PRM search, {world}, median [ms]",
                  f"{statistics.median(runs.search_s) * 1e3:.1f} wall / "
                  f"{statistics.median(runs.search_cpu_s) * 1e3:.1f} CPU ({runs.solved}/{runs.attempts} solved)",
                  load, f"python -m bench.plan_benchmark --seeds {seeds} --planners prm")


def measure(quick: bool) -> list[Figure]:
    """Every figure, in the order printed."""
    with tempfile.TemporaryDirectory(prefix="bench_speed_") as tmp:
        out = Path(tmp)
        figures = [process_wall(1 if quick else 5, out), trial_loop(1 if quick else 5)]
        figures += ik_medians(1 if quick else 20)
        figures += [mpc_period(10 if quick else 200), sweep_overhead(2 if quick else 10, out),
                    planner_search(2 if quick else 10)]
    return figures


def markdown(figures: Sequence[Figure]) -> str:
    """The figures as a Markdown table with ``COLUMNS``."""
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + " --- |" * len(COLUMNS)]
    lines += [f"| {f.name} | {f.value} | {f.load_1min:.2f} | `{f.command}` |" for f in figures]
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
          f"{'quick' if args.quick else 'full'} run")
    figures = measure(args.quick)
    print(markdown(figures))
    print(f"load average at the end {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
