"""The PyBullet backend against a recording of its readings from before its substep loop was made faster.

`data/pybullet_reference.npz` holds every reading of two drives (`drive`) made with the backend
of commit 7c72942 (two keyword motor calls per robot and physics step, the drive's ramp advanced
every physics step, the reading's quantities read one by one): the formation ramping up, turning,
stopping hard, arms moving at and beyond their rate limit, a non-finite and an out-of-range joint
command; once with ground-truth poses, once with noisy odometry. Batching the motor calls and
planning the period ahead must leave every reading the same to the bit.

Remake the recording (only for a deliberate change of the physics) from the code it should pin:
``python tests/sims/test_pybullet_recording.py``.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pybullet
import pytest
import yaml
from omegaconf import OmegaConf

from bench.trial_builder import robot_limits
from methods.backend_protocol import BackendContext
from methods.robot_state import Pose2D, RobotCommand
from sims.assets import urdf_path
from sims.pybullet_backend import PybulletBackend

ROOT = Path(__file__).resolve().parents[2]
RECORDING = Path(__file__).parent / "data" / "pybullet_reference.npz"
DT = 0.08
L = 0.65
Q0 = np.array([0.0, 0.086, 0.894, -0.980])
#: The two drives: sim keys changed from conf/sim/pybullet.yaml.
CASES = {"truth": {}, "odometry": {"pose_source": "odometry", "odometry_noise_std": 0.01}}
SIGNALS = (
    "fixture_force_robot1_n",
    "fixture_force_robot2_n",
    "rod_axial_force_n",
    "odometry_error_robot1_m",
    "odometry_error_robot2_m",
)


def commands(k: int) -> list[RobotCommand]:
    """Control step ``k``'s commands: ramp up, turn, stop hard, reverse; arms swinging, one bad joint command."""
    if k < 10:
        v, omega = 0.2, 0.0
    elif k < 25:
        v, omega = 0.12, 0.12
    elif k < 30:
        v, omega = 0.0, 0.0
    else:
        v, omega = -0.1, -0.3
    swing = np.array([0.3, 0.1, -0.1, 0.2]) * math.sin(0.4 * k)
    q1 = Q0 + swing
    q2 = Q0 - swing
    if k == 12:
        q1 = np.array([0.0, math.nan, 0.9, -1.0])  # non-finite: the previous target is held
    if k == 18:
        q2 = Q0 + 2.0  # beyond the joint limits and the rate limit
    outer = 0.198 / 0.12 if omega > 0 else 1.0
    return [RobotCommand(v, omega, q1), RobotCommand(v * outer, omega, q2)]


def drive(case: str, steps: int = 40, run_dir: Path | None = None, **sim: object) -> np.ndarray:
    """(steps + 1, 2 * 15 + 5) readings: per robot pose, true pose, v, omega, joints, ee; then the signals."""
    cfg = yaml.safe_load((ROOT / "conf" / "sim" / "pybullet.yaml").read_text())
    cfg.pop("defaults")
    cfg.update(CASES[case] | sim)
    limits = robot_limits(OmegaConf.load(ROOT / "conf" / "robot" / "waffle_pi_omx.yaml"))
    ctx = BackendContext(
        dt_s=DT, seed=3, arm=None, urdf_path=urdf_path(), limits=limits, load_length_m=L, run_dir=run_dir
    )
    rows = []
    with PybulletBackend.from_config(cfg, ctx) as b:
        reading = b.reset((Pose2D(0.0, 0.0, math.pi / 2), Pose2D(L, 0.0, math.pi / 2)), [Q0, Q0])
        for k in range(steps + 1):
            row = []
            for s in reading.robots:
                row += [s.pose.x, s.pose.y, s.pose.theta, s.pose_true.x, s.pose_true.y, s.pose_true.theta]
                row += [s.v, s.omega, *s.joints.tolist(), *s.ee_position.tolist()]
            rows.append(row + [reading.signals[name] for name in SIGNALS])
            if k < steps:
                reading = b.step(commands(k))
    return np.array(rows)


@pytest.mark.parametrize("case", sorted(CASES))
def test_readings_are_the_recorded_ones_to_the_bit(case):
    recorded = np.load(RECORDING)
    if str(recorded["pybullet_version"]) != _pybullet_version():
        pytest.skip(f"recorded with pybullet {recorded['pybullet_version']}, this is {_pybullet_version()}")
    now = drive(case)
    expected = recorded[case]
    assert now.shape == expected.shape
    differs = np.argwhere(now.view(np.int64) != expected.view(np.int64))
    assert len(differs) == 0, (
        f"first difference at (step, column) {tuple(differs[0])}: "
        f"{now[tuple(differs[0])]!r} vs {expected[tuple(differs[0])]!r}"
    )


def _pybullet_version() -> str:
    from importlib.metadata import version

    return f"{version('pybullet')} api {pybullet.getAPIVersion()}"


def test_a_drawn_world_moves_as_the_undrawn_one(tmp_path):
    """Rendering adds the floor's look (plane.urdf, the collision plane's texture): no physics."""
    now = drive("truth", steps=12, run_dir=tmp_path, render=True, render_width_px=40, render_height_px=30)
    assert (tmp_path / "trial.gif").exists()
    undrawn = drive("truth", steps=12)
    assert now.view(np.int64).tolist() == undrawn.view(np.int64).tolist()


if __name__ == "__main__":
    RECORDING.parent.mkdir(exist_ok=True)
    np.savez_compressed(RECORDING, pybullet_version=_pybullet_version(), **{c: drive(c) for c in CASES})
    print(f"wrote {RECORDING}", file=sys.stderr)
