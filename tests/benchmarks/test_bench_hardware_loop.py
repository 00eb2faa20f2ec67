"""Benchmarks of the hardware loop against the emulators: bus round trips and loop-period jitter.

- ``test_bench_full_exchange_*``: one control period's complete bus exchange for BOTH robots
  (write the base and arm commands, then read wheels and joints) through the real dynamixel_sdk
  on the pty emulators, without pacing: the median is the software + pty cost of a period.
- ``test_bench_loop_jitter``: a short real-time trial (the backend paces at dt = 0.08 s); reports
  the period jitter p99 and the bus round-trip percentiles in ``extra_info``. ``-m slow`` runs
  a longer one.

Run ``pytest tests/benchmarks/test_bench_hardware_loop.py --benchmark-only -s`` to see the table;
the figures depend on the machine's load (the emulators share the CPU with the host).
"""

import functools
import math

import numpy as np
import pytest

from hardware.hardware_backend import HardwareBackend
from methods.backend_protocol import BackendContext, RobotLimits
from methods.ik.arm_model import ArmModel
from methods.robot_state import Pose2D, RobotCommand
from sims.assets import urdf_path

JOINTS = np.array([0.0, -0.5, 0.6, -0.1])
POSES = (Pose2D(1.0, -1.0, math.pi), Pose2D(1.65, -1.0, math.pi))


@functools.cache
def context() -> BackendContext:
    arm = ArmModel.from_urdf(urdf_path())
    limits = RobotLimits(0.26, 1.82, 1.0, 4.0, 0.033, 0.287, arm.lower, arm.upper, arm.velocity_limit)
    return BackendContext(dt_s=0.08, seed=0, arm=arm, urdf_path=urdf_path(), limits=limits, load_length_m=0.65)


def _backend(device: str, realtime: bool):
    sim = {"name": "hardware", "realtime": realtime, "reset_joint_speed_radps": 4.0}
    hardware = {"kind": "emulated", "device": device, "initial_joints_rad": JOINTS.tolist()}
    backend = HardwareBackend.from_config(sim, hardware, context())
    assert backend.reset(POSES, (JOINTS, JOINTS)).failure is None
    return backend


@pytest.mark.parametrize("device", ["dynamixel", "opencr", "canopen"])
def test_bench_full_exchange_both_robots(benchmark, device):
    backend = _backend(device, realtime=False)
    ios = backend.ios
    ticks = iter(range(10**9))

    def exchange():
        k = next(ticks)
        q = JOINTS + 0.05 * math.sin(0.1 * k)
        for io in ios:
            io.heartbeat()
            io.write(0.1, 0.2, q)
        return [io.read() for io in ios]

    try:
        outcomes = benchmark(exchange)
        assert all(o.ok for o in outcomes)
        metrics = backend.metrics()
        benchmark.extra_info.update(
            device=device,
            transactions_per_period={"dynamixel": 6, "opencr": 10, "canopen": 5}[device],  # canopen: 2 arm + 1 SYNC
            bus_round_trip_p50_s=metrics["bus_round_trip_p50_s"],
            bus_round_trip_p99_s=metrics["bus_round_trip_p99_s"],
        )
    finally:
        backend.close()


def _paced_trial(benchmark, steps: int) -> None:
    def run():
        backend = _backend("opencr", realtime=True)
        try:
            for k in range(steps):
                q = JOINTS + 0.05 * math.sin(0.1 * k)
                result = backend.step([RobotCommand(0.1, 0.2, q), RobotCommand(0.1, -0.2, q)])
                assert result.failure is None, result.failure
            return backend.metrics()
        finally:
            backend.close()

    metrics = benchmark.pedantic(run, rounds=1, iterations=1)
    benchmark.extra_info.update(
        steps=steps,
        loop_period_p50_s=metrics["loop_period_p50_s"],
        loop_period_jitter_p99_s=metrics["loop_period_jitter_p99_s"],
        loop_period_jitter_max_s=metrics["loop_period_jitter_max_s"],
        deadline_misses=metrics["deadline_misses"],
        bus_round_trip_p50_s=metrics["bus_round_trip_p50_s"],
        bus_round_trip_p99_s=metrics["bus_round_trip_p99_s"],
        step_bus_exchange_p50_s=metrics["step_bus_exchange_p50_s"],
        step_bus_exchange_p99_s=metrics["step_bus_exchange_p99_s"],
    )
    assert metrics["loop_period_jitter_p99_s"] is not None


def test_bench_loop_jitter(benchmark):
    _paced_trial(benchmark, steps=25)


@pytest.mark.slow
def test_bench_loop_jitter_long(benchmark):
    _paced_trial(benchmark, steps=750)
