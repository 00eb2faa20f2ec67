"""The measurements behind ``python -m bench.speed``: one function per row group of the README's Speed table.

Each returns `Figure` rows, the machine's one-minute load average taken just before it measured.
Nothing here asserts about times: the machine is shared; the script measures and prints.
"""

from __future__ import annotations

import math
import os
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

__all__ = [
    "Figure", "conditions_ratio", "ik_medians", "ik_speed_up", "mpc_period", "planner_search", "process_wall",
    "pybullet_trial", "rrt_period", "sweep_overhead", "trial_loop",
]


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


def load() -> float:
    """The one-minute load average."""
    return os.getloadavg()[0]


def spread(xs: Sequence[float], scale: float, fmt: str) -> str:
    """Median and range of ``xs`` times ``scale``, formatted with ``fmt``."""
    med = statistics.median(xs) * scale
    return f"{med:{fmt}} (min {min(xs) * scale:{fmt}}, max {max(xs) * scale:{fmt}}, n={len(xs)})"


def _env() -> dict[str, str]:
    env = dict(os.environ)
    root = str(Path(__file__).resolve().parent.parent)
    env["PYTHONPATH"] = root + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    return env


def _run(cmd: Sequence[str]) -> float:
    """Wall time [s] of a subprocess; raises with its last error line when it fails."""
    tic = time.perf_counter()
    done = subprocess.run(list(cmd), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=_env())
    wall = time.perf_counter() - tic
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed: {done.stderr.strip().splitlines()[-1:]}")
    return wall


def _trial(overrides: Sequence[str]):
    """A `Trial` of the composed config with ``overrides`` (no MCAP, no progress lines)."""
    from omegaconf import OmegaConf

    from bench.config_check import compose_config
    from bench.trial import Trial

    cfg = compose_config(["log_mcap=false", "progress=false", *overrides])
    return Trial(OmegaConf.to_container(cfg, resolve=True))


def process_wall(runs: int, out_dir: Path) -> Figure:
    """Wall time of whole ``python -m bench sim=kinematic`` processes [s], and its floor beside it.

    The floor, timed alternately in the same run, is what the default trial cannot do without: the
    imports of Hydra, NumPy, Pinocchio and pyarrow.parquet and one Hydra composition of the config
    (`bench.startup_benchmark`).
    """
    from bench.startup_benchmark import FLOORS, WITH_COMPOSITION

    at = load()
    times, floors = [], []
    for i in range(runs):
        times.append(_run([sys.executable, "-m", "bench", "sim=kinematic", f"hydra.run.dir={out_dir / f'run{i}'}"]))
        floors.append(_run([sys.executable, "-c", FLOORS[WITH_COMPOSITION]]))
    return Figure("whole `python -m bench sim=kinematic` process [s]",
                  f"{spread(times, 1.0, '.2f')}; floor (imports, one composition) {statistics.median(floors):.2f}",
                  at, "python -m bench.startup_benchmark")


def trial_loop(runs: int, reference: str = "polyline") -> Figure:
    """Wall time of ``Trial.run`` (planning to metrics, no sinks) of the kinematic PNG paper trial [s]."""
    at = load()
    times = []
    for _ in range(runs):
        trial = _trial(["sim=kinematic", f"reference={reference}"])
        tic = time.perf_counter()
        outcome = trial.run()
        times.append(time.perf_counter() - tic)
        if not outcome.metrics["reached_goal"]:
            raise RuntimeError(f"the paper trial failed: {outcome.metrics['failure']}")
    return Figure(f"kinematic PNG trial loop, paper scenario, reference={reference} [s]", spread(times, 1.0, ".3f"),
                  at, "pytest tests/benchmarks/test_bench_trial.py --benchmark-only -k 'png and not slsqp'"
                  + ("" if reference == "polyline" else f"  # with reference={reference}"))


def _solve_times(solve: Callable, args: Sequence[tuple], passes: int) -> list[float]:
    for x in args[:5]:
        solve(*x)
    times = []
    for _ in range(passes):
        for x in args:
            tic = time.perf_counter()
            solve(*x)
            times.append(time.perf_counter() - tic)
    return times


def _with_path(path: str, make: Callable):
    """``make()`` with ``LF_SQP_KERNEL`` set for ``path`` (``compiled``: auto, the kernel where built)."""
    from methods.ik.proxsuite_sqp import PATH_VARIABLE

    before = os.environ.get(PATH_VARIABLE)
    os.environ[PATH_VARIABLE] = "auto" if path == "compiled" else "python"
    try:
        return make()
    finally:
        if before is None:
            os.environ.pop(PATH_VARIABLE, None)
        else:
            os.environ[PATH_VARIABLE] = before


def ik_medians(passes: int) -> list[Figure]:
    """Leader and follower IK median solve times (whole call) on the compiled and the Python SQP path [µs]."""
    from bench.ik_benchmark import arm, role_problems, solve_function
    from methods.ik.proxsuite_sqp import PATH_VARIABLE, ProxsuiteSQP

    figures = []
    for path in ("compiled", "python"):
        solver = _with_path(path, lambda: ProxsuiteSQP(arm()))
        for role in ("leader", "follower"):
            at = load()
            times = _solve_times(solve_function(solver, role), role_problems("track", role), passes)
            figures.append(Figure(
                f"{role} IK, SQP {solver.path} path, `track` set, median [µs]",
                f"{statistics.median(times) * 1e6:.1f} (p90 {sorted(times)[int(0.9 * len(times))] * 1e6:.1f})", at,
                f"{PATH_VARIABLE}={'auto' if path == 'compiled' else 'python'} "
                "pytest tests/benchmarks/test_bench_ik.py --benchmark-only -k 'proxsuite and track'"))
    return figures


def ik_speed_up(rounds: int) -> list[Figure]:
    """ProxSuite SQP against SLSQP on the same problems (both sets and roles), both paths, and the residuals."""
    from bench.ik_benchmark import KINDS, ROLES, compare

    figures = []
    worst_target, worst_load, equal_or_better = 0.0, 0.0, True
    for path in ("compiled", "python"):
        at = load()
        rows = _with_path(path, lambda: [compare(kind, role, rounds) for kind in KINDS for role in ROLES])
        cells = ", ".join(f"{r.kind} {r.role} {r.proxsuite_us:.0f} µs {r.speedup:.1f}x" for r in rows)
        figures.append(Figure(f"IK speed-up over SLSQP, SQP {path} path (median per solve)", cells, at,
                              ("" if path == "compiled" else "LF_SQP_KERNEL=python ")
                              + f"python -m bench.ik_benchmark --rounds {rounds}"))
        for r in rows:
            worst_target = max(worst_target, r.target_residual_max_m[0])
            if not math.isnan(r.load_residual_max_m[0]):
                worst_load = max(worst_load, r.load_residual_max_m[0])
            equal_or_better &= r.target_equal_or_better
    figures.append(Figure(
        "IK residuals (both paths, every problem)",
        f"{worst_load:.1e} m load-length residual at most; target residual equal or better than SLSQP's: "
        f"{'yes' if equal_or_better else 'no'} (max {worst_target:.1e} m)", load(),
        "python -m bench.ik_benchmark"))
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

    from methods.mpc.slq_kernel_path import PATH_VARIABLE, kernel_problem
    from methods.mpc.slq_mpc_group import SlqMpcGroup

    q0 = np.array([0.0, 0.08599610, 0.89377138, -0.97976748])
    kin = OmxKinematics.from_arm_model(ArmModel.from_urdf(urdf_path()))
    paths = [paper_path(1.0), paper_path(1.65)]
    times = ReferenceTrajectory.synchronised_times(np.stack(paths), 0.15)

    def medians_on(path: str) -> list[float]:
        """Both robots' periods in one `SlqMpcGroup` call on ``path`` (compiled or python) [s]."""
        before = os.environ.get(PATH_VARIABLE)
        os.environ[PATH_VARIABLE] = path
        try:
            group = SlqMpcGroup([SlqMpc(p, kin, waypoint_times_s=times, horizon=20, iterations=3) for p in paths])
        finally:
            if before is None:
                os.environ.pop(PATH_VARIABLE, None)
            else:
                os.environ[PATH_VARIABLE] = before
        poses, qs, t = [Pose2D(1.0, -1.15, math.pi / 2), Pose2D(1.65, -1.15, math.pi / 2)], [q0, q0], 0.0
        samples = []
        for k in range(10 + periods):
            tic = time.perf_counter()
            commands = group.commands(poses, qs, t)
            if k >= 10:  # past the cold start
                samples.append(time.perf_counter() - tic)
            for a, cmd in enumerate(commands):
                poses[a] = integrate_unicycle(poses[a], cmd.v, cmd.omega, 0.08)
                qs[a] = cmd.joints
            t += 0.08
        return samples

    at = load()
    python = medians_on("python")
    if kernel_problem() is None:
        compiled = medians_on("compiled")
        value = (f"compiled {spread(compiled, 1e3, '.3f')}; Python loop {statistics.median(python) * 1e3:.2f} "
                 f"({statistics.median(python) / statistics.median(compiled):.0f}x)")
    else:
        value = f"Python loop {spread(python, 1e3, '.2f')} (no compiled kernel: {kernel_problem()})"
    return Figure("SLQ MPC period, both robots in one call, N = 20 [ms]", value, at,
                  "pytest tests/benchmarks/test_bench_slq_kernel.py --benchmark-only")


def rrt_period(calls: int) -> Figure:
    """One RRT-sampling base command, 500 samples [µs]."""
    import numpy as np

    from methods.base_tracking.rrt_sampling import RrtSampling
    from methods.robot_state import Pose2D

    ctrl = RrtSampling(reach_radius_m=0.152, samples=500, seed=0)
    pose, target = Pose2D(1.0, -1.0, 1.57), np.array([1.05, -0.8])
    at = load()
    times = _solve_times(lambda: ctrl.command(pose, target, 1), [()] * calls, 1)
    return Figure("RRT-sampling period, 500 samples, median [µs]", spread(times, 1e6, ".1f"), at,
                  "pytest tests/benchmarks/test_bench_baselines.py --benchmark-only -k rrt")


def conditions_ratio(rounds: int) -> Figure:
    """``conditions=lab`` over ``ideal``, kinematic PNG trial, alternated (`bench.conditions_cost`)."""
    from bench.conditions_cost import alternating

    at = load()
    r, _ = alternating(rounds)
    return Figure("`conditions=lab` against `ideal`, kinematic trial [ratio]",
                  f"harness overhead (lab, zero effect) {r['zero_effect_wall_step']:.2f}x per step; lab "
                  f"{r['lab_wall_step']:.2f}x per step, {r['lab_wall_trial']:.2f}x per trial (n={rounds} each)", at,
                  "pytest tests/benchmarks/test_bench_conditions.py --benchmark-only -s")


def pybullet_trial(max_duration_s: float | None) -> list[Figure]:
    """The PyBullet PNG paper trial: wall time and real-time factor, and the share stepSimulation takes.

    The ceiling is plain ``stepSimulation`` of the same bodies in the same trial: the CPU time
    spent inside it, against the whole trial's CPU time (``Trial.run``: planning, the controller,
    the backend's motors and readings, the records; no sinks). 1.0 would be a trial that costs
    nothing beyond its physics.
    """
    from sims import pybullet_world
    from sims.pybullet_quiet_import import p

    spent = [0.0]

    def timed_step(world) -> None:
        tic = time.thread_time()
        p.stepSimulation(world.client)  # the call PybulletWorld.step makes
        spent[0] += time.thread_time() - tic

    overrides = ["sim=pybullet"] + ([] if max_duration_s is None else [f"max_duration_s={max_duration_s:g}"])
    trial = _trial(overrides)
    at = load()
    plain = pybullet_world.PybulletWorld.step
    pybullet_world.PybulletWorld.step = timed_step
    try:
        tic, cpu = time.perf_counter(), time.thread_time()
        outcome = trial.run()
        wall, cpu = time.perf_counter() - tic, time.thread_time() - cpu
    finally:
        pybullet_world.PybulletWorld.step = plain
    m = outcome.metrics
    simulated = m["steps"] * trial.settings.dt_s
    return [
        Figure("whole PyBullet PNG trial, paper scenario [s]",
               f"{wall:.2f} wall for {simulated:.1f} s of trial: {simulated / wall:.1f}x real time "
               f"({simulated / cpu:.1f}x in CPU time); the backend's stepping {m['real_time_factor']:.1f}x", at,
               "python -m bench  # metrics.json: wall_time_s, real_time_factor"),
        Figure("PyBullet trial against its ceiling (stepSimulation's CPU / the trial's CPU)",
               f"{spent[0] / cpu:.3f} (stepSimulation {spent[0]:.2f} s of {cpu:.2f} s; ceiling "
               f"{simulated / spent[0]:.1f}x real time)", at, "python -m bench.speed  # this row"),
    ]


def sweep_overhead(trials: int, out_dir: Path) -> Figure:
    """Per-trial wall time of a kinematic sweep beyond the trials' own ``wall_time_s`` [s]."""
    from bench.results_table import load_results

    sweep_dir = out_dir / "sweep"
    cmd = [sys.executable, "-m", "bench", "-m", "sim=kinematic", f"seed=range({trials})", "log_mcap=false",
           "progress=false", f"hydra.sweep.dir={sweep_dir}"]
    at = load()
    wall = _run(cmd)
    table = load_results(sweep_dir)
    own = float(table["wall_time_s"].sum())
    return Figure(f"{len(table)}-trial kinematic sweep, per-trial overhead beyond the trials [s]",
                  f"{(wall - own) / len(table):.3f} (process {wall:.2f} s, trials' own {own:.2f} s)", at,
                  f"python -m bench -m sim=kinematic 'seed=range({trials})' log_mcap=false")


def planner_search(seeds: int, worlds: Sequence[str], planner: str = "prm") -> Figure:
    """Median search time of ``planner`` over ``worlds`` [ms] (wall; CPU beside it)."""
    from bench.plan_benchmark import run

    at = load()
    cells, solved, attempts = [], 0, 0
    for world in worlds:
        runs = run(world, planner, range(seeds))
        solved, attempts = solved + runs.solved, attempts + runs.attempts
        med = f"{statistics.median(runs.search_s) * 1e3:.1f}" if runs.search_s else "-"
        cells.append(f"{world} {med}")
    name = f"{planner} search, median [ms]" + (f", {worlds[0]}" if len(worlds) == 1 else f", {len(worlds)} worlds")
    return Figure(name, f"{'; '.join(cells)} ({solved}/{attempts} solved)", at,
                  f"python -m bench.plan_benchmark --seeds {seeds} --planners {planner}")
