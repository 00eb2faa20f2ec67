"""SLQ MPC's control period for both robots, compiled kernel beside the Python loop (issue 19: median <= 0.6 ms).

``pytest tests/benchmarks/test_bench_slq_kernel.py --benchmark-only`` prints both paths in one
table (group ``slq-period``), measured in the same run: the paper scenario, N = 20, three
warm-started iterations, both robots' periods through `SlqMpcGroup` (one kernel call).
"""

import math

import numpy as np
import pytest

from methods.ik.arm_model import ArmModel
from methods.mpc.omx_kinematics import OmxKinematics
from methods.mpc.reference_trajectory import ReferenceTrajectory
from methods.mpc.slq_kernel_path import PATH_VARIABLE, kernel_problem
from methods.mpc.slq_mpc import SlqMpc
from methods.mpc.slq_mpc_group import SlqMpcGroup
from methods.robot_state import Pose2D
from methods.unicycle import integrate_unicycle
from sims.assets import urdf_path

Q0 = np.array([0.0, 0.08599610, 0.89377138, -0.97976748])  # ee 0.15 m ahead of the base, z = 0.2 m
DT_S = 0.08


def paper_path(r, n_line=5, n_arc=20, z=0.2):
    pts = [(r, -1 + i / n_line) for i in range(n_line)]
    pts += [(r * math.cos(a), r * math.sin(a)) for a in np.linspace(0, math.pi, n_arc + 1)]
    pts += [(-r, -i / n_line) for i in range(1, n_line + 1)]
    return np.array([(x, y, z) for x, y in pts])


@pytest.mark.parametrize("path", ["compiled", "python"])
def test_bench_slq_period_both_robots(benchmark, monkeypatch, path):
    """One control period of both robots' SLQ MPC (warm-started, paper scenario, moving on)."""
    if path == "compiled" and kernel_problem() is not None:
        pytest.skip(f"methods.mpc._slq_kernel is {kernel_problem()}")
    monkeypatch.setenv(PATH_VARIABLE, path)
    kin = OmxKinematics.from_arm_model(ArmModel.from_urdf(urdf_path()))
    paths = [paper_path(1.0), paper_path(1.65)]
    times = ReferenceTrajectory.synchronised_times(np.stack(paths), 0.15)
    group = SlqMpcGroup([SlqMpc(p, kin, waypoint_times_s=times, horizon=20, iterations=3) for p in paths])
    assert group.compiled == (path == "compiled")
    state = {"poses": [Pose2D(1.0, -1.15, math.pi / 2), Pose2D(1.65, -1.15, math.pi / 2)], "q": [Q0, Q0], "t": 0.0}

    def period():
        cmds = group.commands(state["poses"], state["q"], state["t"])
        for a, cmd in enumerate(cmds):
            state["poses"][a] = integrate_unicycle(state["poses"][a], cmd.v, cmd.omega, DT_S)
            state["q"][a] = cmd.joints
        state["t"] += DT_S

    for _ in range(10):  # past the cold start
        period()
    benchmark.group = "slq-period"
    benchmark.extra_info["path"] = path
    benchmark.pedantic(period, rounds=200, iterations=1, warmup_rounds=2)  # the same 200 periods on each path
    ee = state["poses"][0].to_world(kin.fk(state["q"][0]))
    assert np.linalg.norm(ee - group.mpcs[0].reference.sample(np.array([state["t"]]))[0]) < 0.02
