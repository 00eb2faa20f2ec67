"""The emulated robots follow the same commands as the ideal kinematic backend, within the emulation's detail.

Commands within every limit (so neither backend clips), the same start: the base poses and the
rod length l(t) = |ee1 - ee2| agree to a few millimetres. What remains is the emulated hardware:
wheel ramps at 60 rad/s^2, joint servos tracking their goals within the period, encoder ticks
(0.05 mm of wheel travel) and, through OpenCR, cmd_vel sent as int32 x 100.
"""

import math

import numpy as np
import pytest

from hardware.hardware_backend import HardwareBackend
from methods.robot_state import Pose2D, RobotCommand
from sims.kinematic_backend import KinematicBackend

POSES = (Pose2D(1.0, -1.0, math.pi), Pose2D(1.0, -1.65, math.pi))
Q0 = np.array([0.0, -0.5, 0.6, -0.1])


def _commands(k):
    t = k * 0.08
    v = min(0.15, 0.015 * k)
    wave = np.array([0.2, 0.1, -0.1, 0.0])
    first = RobotCommand(v, 0.3 * math.sin(2 * math.pi * t / 4.0), Q0 + wave * math.sin(2 * math.pi * t / 3.0))
    second = RobotCommand(0.8 * v, 0.25 * math.cos(2 * math.pi * t / 5.0), Q0 - wave * math.sin(2 * math.pi * t / 2.5))
    return [first, second]


def _run(backend, steps):
    backend.reset(POSES, (Q0, Q0))
    rows = []
    for k in range(1, steps + 1):
        result = backend.step(_commands(k))
        assert result.failure is None
        ee = [s.ee_position for s in result.robots]
        rows.append((float(np.linalg.norm(ee[0] - ee[1])), [s.pose for s in result.robots]))
    return rows


@pytest.mark.parametrize("device", ["opencr", "dynamixel"])
def test_rod_length_and_poses_match_the_kinematic_backend(context, device):
    kinematic = _run(KinematicBackend(context), 100)
    backend = HardwareBackend.from_config(
        {"name": "hardware", "realtime": False},
        {"kind": "emulated", "device": device, "initial_joints_rad": Q0.tolist()},
        context,
    )
    with backend:
        emulated = _run(backend, 100)
        assert backend.metrics()["commands_clipped_steps"] == 0
    l_error = max(abs(a[0] - b[0]) for a, b in zip(kinematic, emulated, strict=True))
    pose_error = max(
        math.hypot(p.x - q.x, p.y - q.y)
        for a, b in zip(kinematic, emulated, strict=True)
        for p, q in zip(a[1], b[1], strict=True)
    )
    print(
        f"{device}: max |l_emulated - l_kinematic| = {l_error * 1e3:.2f} mm, "
        f"max pose difference {pose_error * 1e3:.2f} mm"
    )
    lengths = [row[0] for row in kinematic]
    assert max(lengths) - min(lengths) > 0.1  # the rod length does change: the comparison means something
    assert l_error < 0.005
    assert pose_error < 0.01
