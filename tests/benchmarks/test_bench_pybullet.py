"""Benchmarks of the PyBullet backend: control steps of two robots carrying the rod, and a whole trial.

The real-time factor (simulated time / wall time) lands in ``extra_info`` (``--benchmark-json``);
the README records the figures. Nothing here asserts on wall-clock time.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
import pytest
import yaml
from omegaconf import OmegaConf

from bench.trial_builder import robot_limits
from methods.backend_protocol import BackendContext
from methods.robot_state import Pose2D, RobotCommand
from sims.assets import urdf_path
from sims.pybullet_backend import PybulletBackend

ROOT = Path(__file__).resolve().parents[2]
LIMITS = robot_limits(OmegaConf.load(ROOT / "conf" / "robot" / "waffle_pi_omx.yaml"))
DT = 0.08
Q0 = np.array([0.0, 0.086, 0.894, -0.980])  # ee 0.15 m ahead of the base at z = 0.2 m
STEPS = 25


@pytest.mark.parametrize("motion", ["straight", "arc"])
def test_bench_pybullet_control_steps(benchmark, motion):
    """STEPS control periods (20 physics steps each at 250 Hz) of the formation driving straight or on its arc."""
    cfg = yaml.safe_load((ROOT / "conf" / "sim" / "pybullet.yaml").read_text())
    cfg.pop("defaults")  # Hydra's defaults list; composition drops it
    ctx = BackendContext(dt_s=DT, seed=0, arm=None, urdf_path=urdf_path(), limits=LIMITS, load_length_m=0.65)
    omega = 0.0 if motion == "straight" else 0.12
    commands = [RobotCommand(0.12 if omega else 0.2, omega, Q0), RobotCommand(0.198 if omega else 0.2, omega, Q0)]
    with PybulletBackend.from_config(cfg, ctx) as b:
        b.reset((Pose2D(0.0, 0.0, math.pi / 2), Pose2D(0.65, 0.0, math.pi / 2)), [Q0, Q0])

        def periods():
            for _ in range(STEPS):
                reading = b.step(commands)
            return reading

        cpu_start = time.process_time()
        reading = benchmark.pedantic(periods, rounds=5, iterations=1, warmup_rounds=1)
        cpu_s = (time.process_time() - cpu_start) / 6  # per round, warm-up included
        # CPU time is less sensitive than wall time to other jobs on a shared machine.
        benchmark.extra_info["cpu_real_time_factor"] = STEPS * DT / cpu_s
        assert reading.failure is None
        length = np.linalg.norm(reading.robots[1].ee_position - reading.robots[0].ee_position)
        assert abs(length - 0.65) < 0.05  # open loop: the formation drifts a little
        if benchmark.stats is not None:
            benchmark.extra_info["real_time_factor"] = STEPS * DT / benchmark.stats.stats.mean
        benchmark.extra_info["backend_real_time_factor"] = b.metrics()["real_time_factor"]


@pytest.mark.slow
def test_bench_pybullet_whole_paper_trial(benchmark, tmp_path):
    """The whole paper trial (PNG + Stop-and-Sync + leader-follower) in PyBullet, planning to metrics."""
    from hydra import compose, initialize_config_dir

    from bench.config_schema import register_schemas
    from bench.run_trial import run_in_directory

    register_schemas()
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        cfg = compose(config_name="config", overrides=["sim=pybullet", "log_mcap=false", "progress=false"])
    from omegaconf import OmegaConf

    container = OmegaConf.to_container(cfg, resolve=True)
    cpu_start = time.process_time()
    outcome = benchmark.pedantic(lambda: run_in_directory(container, tmp_path), rounds=1, iterations=1)
    cpu_s = time.process_time() - cpu_start
    m = outcome.metrics
    benchmark.extra_info["cpu_real_time_factor"] = m["duration_s"] / cpu_s
    assert m["steps"] > 0
    if benchmark.stats is not None:
        benchmark.extra_info["real_time_factor"] = m["duration_s"] / benchmark.stats.stats.mean
    keys = ("reached_goal", "failure", "duration_s", "steps", "fixture_force_max_n", "real_time_factor")
    benchmark.extra_info.update({f"trial_{k}": m.get(k) for k in keys})
