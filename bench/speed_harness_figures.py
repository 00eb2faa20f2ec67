"""The Speed table's rows about the harness around the algorithms: motion checks, the hardware loop, sweeps.

Companions of `bench.speed_figures` for ``python -m bench.speed``; same `Figure` rows, same rule
(measured and printed, never asserted).
"""

from __future__ import annotations

import math
import statistics
import sys
import tempfile
import time
from pathlib import Path

from bench.speed_figures import Figure, load

__all__ = ["hardware_loop", "motion_check", "parallel_sweep"]


def motion_check(motions: int, world: str = "doorway") -> Figure:
    """Per-motion time of the planner's motion check (compiled when built) against the replaced scalar one [µs].

    The scalar checker lives with the tests (``tests/methods/planning``); an install without
    them gives the batched check's time alone.
    """
    import numpy as np

    from bench.plan_benchmark import load_group, planner_settings
    from methods.planning.dubins_motion_checker import DubinsMotionChecker
    from methods.planning.formation_footprint import FormationFootprint
    from methods.planning.scenario import Scenario

    sc = Scenario.from_mapping(load_group("scenario", world))
    fp = FormationFootprint(sc.formation, planner_settings("prm"), sc.obstacles, sc.bounds, sc.height_m)
    rng = np.random.default_rng(0)
    xmin, ymin, xmax, ymax = sc.bounds
    a = np.column_stack([rng.uniform(xmin, xmax, 8 * motions), rng.uniform(ymin, ymax, 8 * motions),
                         rng.uniform(-math.pi, math.pi, 8 * motions)])
    a = a[fp.valid_mask(a)][:motions]
    d, phi = rng.uniform(0.3, 2.0, len(a)), rng.uniform(-math.pi, math.pi, len(a))
    b = np.column_stack([a[:, 0] + d * np.cos(phi), a[:, 1] + d * np.sin(phi), rng.uniform(-math.pi, math.pi, len(a))])
    checker = DubinsMotionChecker(fp, fp.turn_radius_m, 0.06)
    at = load()
    runs = []
    for _ in range(5):
        tic = time.process_time()
        checker.lengths(a, b)
        runs.append((time.process_time() - tic) / len(a))
    new_s = statistics.median(runs)
    kind = "compiled" if checker.kernel is not None else "NumPy"
    value = f"{kind} {new_s * 1e6:.2f}"
    try:
        sys.path.insert(0, str(Path(__file__).resolve().parent.parent))
        from tests.methods.planning.test_dubins_motion_checker import reference_forward_length
    except ImportError:
        value += " (the replaced scalar check is in tests/, not in this install)"
    else:
        tic = time.process_time()
        for p, q in zip(a, b, strict=True):
            reference_forward_length(fp, fp.turn_radius_m, 0.06, tuple(p), tuple(q))
        old_s = (time.process_time() - tic) / len(a)
        value += f" against {old_s * 1e6:.1f} for the replaced scalar check ({old_s / new_s:.0f}x)"
    return Figure(f"motion check per motion, {world} [µs]", value, at,
                  "pytest tests/benchmarks/test_bench_planning.py -k speed_up --benchmark-only")


def hardware_loop(periods: int, paced_steps: int) -> list[Figure]:
    """Both robots' bus exchange of one period on the emulated OpenCR, and the paced loop's jitter [ms]."""
    import numpy as np

    from hardware.hardware_backend import HardwareBackend
    from methods.backend_protocol import BackendContext, RobotLimits
    from methods.ik.arm_model import ArmModel
    from methods.robot_state import Pose2D, RobotCommand
    from sims.assets import urdf_path

    joints = np.array([0.0, -0.5, 0.6, -0.1])
    poses = (Pose2D(1.0, -1.0, math.pi), Pose2D(1.65, -1.0, math.pi))
    arm = ArmModel.from_urdf(urdf_path())
    limits = RobotLimits(0.26, 1.82, 1.0, 4.0, 0.033, 0.287, arm.lower, arm.upper, arm.velocity_limit)
    context = BackendContext(dt_s=0.08, seed=0, arm=arm, urdf_path=urdf_path(), limits=limits, load_length_m=0.65)

    def backend(realtime: bool) -> HardwareBackend:
        sim = {"name": "hardware", "realtime": realtime, "reset_joint_speed_radps": 4.0}
        hw = {"kind": "emulated", "device": "opencr", "initial_joints_rad": joints.tolist()}
        made = HardwareBackend.from_config(sim, hw, context)
        if made.reset(poses, (joints, joints)).failure is not None:
            made.close()
            raise RuntimeError("the emulated OpenCR robots did not reset")
        return made

    at = load()
    b = backend(realtime=False)
    try:
        times = []
        for k in range(periods):
            q = joints + 0.05 * math.sin(0.1 * k)
            tic = time.perf_counter()
            for io in b.ios:
                io.heartbeat()
                io.write(0.1, 0.2, q)
            for io in b.ios:
                io.read()
            times.append(time.perf_counter() - tic)
    finally:
        b.close()
    exchange = Figure("sync write + read, both robots, emulated OpenCR, median [ms]",
                      f"{statistics.median(times) * 1e3:.2f} (best {min(times) * 1e3:.2f}, n={periods})", at,
                      "pytest tests/benchmarks/test_bench_hardware_loop.py --benchmark-only -m 'not slow'")
    at = load()
    b = backend(realtime=True)
    try:
        for k in range(paced_steps):
            q = joints + 0.05 * math.sin(0.1 * k)
            if b.step([RobotCommand(0.1, 0.2, q), RobotCommand(0.1, -0.2, q)]).failure:
                break
        m = b.metrics()
    finally:
        b.close()
    jitter = Figure(f"control-loop jitter at 80 ms on the wall clock, {paced_steps} periods [ms]",
                    f"p99 {m['loop_period_jitter_p99_s'] * 1e3:.2f}, max {m['loop_period_jitter_max_s'] * 1e3:.2f}, "
                    f"{m['deadline_misses']} deadline misses", at,
                    "pytest tests/benchmarks/test_bench_hardware_loop.py --benchmark-only -k jitter")
    return [exchange, jitter]


def parallel_sweep(seeds: int, jobs: int = 2) -> Figure:
    """A kinematic sweep of png, rrt, mpc × ``seeds`` seeds: the warm and joblib launchers against the basic one [s]."""
    from bench.sweep_benchmark import run_sweep

    at = load()
    with tempfile.TemporaryDirectory(prefix="bench_speed_sweep_") as tmp:
        methods = ("png", "rrt", "mpc")
        kwargs = {"methods": methods, "seeds": seeds, "overrides": ("sim=kinematic", "log_mcap=false")}
        sequential = run_sweep(Path(tmp) / "sequential", jobs=None, **kwargs)
        warm = run_sweep(Path(tmp) / "warm", jobs=jobs, launcher="warm", **kwargs)
        joblib = run_sweep(Path(tmp) / "joblib", jobs=jobs, launcher="joblib", **kwargs)
    trials = len(methods) * seeds
    ok = sequential.returncode == 0 and warm.returncode == 0 and joblib.returncode == 0
    value = (f"sequential {sequential.wall_s:.1f} s; warm {warm.wall_s:.1f} s "
             f"({sequential.wall_s / warm.wall_s:.2f}x); joblib {joblib.wall_s:.1f} s "
             f"({sequential.wall_s / joblib.wall_s:.2f}x); {jobs} workers") if ok else "a sweep failed"
    return Figure(f"{trials}-trial kinematic sweep, warm and joblib launchers vs sequential", value, at,
                  f"python -m bench.sweep_benchmark --seeds {seeds} --launcher warm log_mcap=false")
