"""Benchmarks of the baselines' control steps (figures recorded in the README)."""

import math

import numpy as np
import pytest

from methods.base_tracking.rrt_sampling import RrtSampling
from methods.ik.arm_model import ArmModel
from methods.mpc.omx_kinematics import OmxKinematics
from methods.mpc.reference_trajectory import ReferenceTrajectory
from methods.mpc.slq_mpc import SlqMpc
from methods.robot_state import Pose2D
from methods.unicycle import integrate_unicycle
from sims.assets import urdf_path

Q0 = np.array([0.0, 0.08599610, 0.89377138, -0.97976748])  # ee 0.15 m ahead of the base, z = 0.2 m


def paper_path(r, n_line=5, n_arc=20, z=0.2):
    pts = [(r, -1 + i / n_line) for i in range(n_line)]
    pts += [(r * math.cos(a), r * math.sin(a)) for a in np.linspace(0, math.pi, n_arc + 1)]
    pts += [(-r, -i / n_line) for i in range(1, n_line + 1)]
    return np.array([(x, y, z) for x, y in pts])


def test_bench_rrt_sampling_step(benchmark):
    ctrl = RrtSampling(reach_radius_m=0.152, samples=500, seed=0)
    pose, target = Pose2D(1.0, -1.0, 1.57), np.array([1.05, -0.8])
    cmd = benchmark(ctrl.command, pose, target, 1)
    assert 0.0 <= cmd.v <= 0.26


@pytest.mark.parametrize("tolerance", [0.0, 1e-4], ids=["full-budget", "early-stop"])
@pytest.mark.parametrize("horizon", [20])
def test_bench_slq_mpc_step_both_robots(benchmark, horizon, tolerance):
    """One control period of the SLQ MPC for both robots (warm-started, paper scenario, moving on)."""
    kin = OmxKinematics.from_arm_model(ArmModel.from_urdf(urdf_path()))
    paths = [paper_path(1.0), paper_path(1.65)]
    times = ReferenceTrajectory.synchronised_times(np.stack(paths), 0.15)
    mpcs = [
        SlqMpc(p, kin, waypoint_times_s=times, horizon=horizon, iterations=3, convergence_tolerance=tolerance)
        for p in paths
    ]
    state = {"poses": [Pose2D(1.0, -1.15, math.pi / 2), Pose2D(1.65, -1.15, math.pi / 2)], "q": [Q0, Q0], "t": 0.0}

    def period():
        for a in range(2):
            cmd = mpcs[a].command(state["poses"][a], state["q"][a], state["t"])
            state["poses"][a] = integrate_unicycle(state["poses"][a], cmd.v, cmd.omega, 0.08)
            state["q"][a] = cmd.joints
        state["t"] += 0.08

    for _ in range(10):  # past the cold start
        period()
    benchmark.pedantic(period, rounds=200, iterations=1, warmup_rounds=2)
    pose, q = state["poses"][0], state["q"][0]
    ee = pose.to_world(kin.fk(q))
    assert np.linalg.norm(ee - mpcs[0].reference.sample(np.array([state["t"]]))[0]) < 0.02
