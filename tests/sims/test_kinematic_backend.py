import math
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from bench.trial_builder import robot_limits
from methods.backend_protocol import Backend, BackendContext
from methods.ik.arm_model import ArmModel
from methods.robot_state import Pose2D, RobotCommand
from sims.assets import urdf_path
from sims.kinematic_backend import KinematicBackend

ROBOT = OmegaConf.load(Path(__file__).resolve().parents[2] / "conf" / "robot" / "waffle_pi_omx.yaml")


@pytest.fixture(scope="module")
def context():
    limits = robot_limits(ROBOT)
    arm = ArmModel.from_urdf(urdf_path())
    return BackendContext(dt_s=0.08, seed=0, arm=arm, urdf_path=urdf_path(), limits=limits, load_length_m=0.65)


def test_implements_the_backend_protocol(context):
    assert isinstance(KinematicBackend(context), Backend)


def test_bases_drive_arcs_and_report_the_arm_end_effector(context):
    with KinematicBackend(context) as sim:
        first = sim.reset([Pose2D(0, 0, 0), Pose2D(0, 1, 0)], [np.zeros(4), np.zeros(4)])
        assert np.allclose(first.robots[0].ee_position, context.arm.ee_world(Pose2D(0, 0, 0), np.zeros(4)))
        r = sim.step([RobotCommand(0.2, 0.0, np.zeros(4)), RobotCommand(0.2, 0.4, np.zeros(4))])
    assert r.time_s == pytest.approx(0.08)
    assert r.robots[0].pose.x == pytest.approx(0.016) and r.robots[0].pose.theta == 0
    radius, turn = 0.2 / 0.4, 0.4 * 0.08
    assert r.robots[1].pose.x == pytest.approx(radius * math.sin(turn))
    assert r.robots[1].pose.y == pytest.approx(1 + radius * (1 - math.cos(turn)))


def test_speeds_are_limited_to_what_the_wheels_can_do(context):
    with KinematicBackend(context) as sim:
        sim.reset([Pose2D(0, 0, 0), Pose2D(0, 1, 0)], [np.zeros(4), np.zeros(4)])
        r = sim.step([RobotCommand(5.0, 0.0, np.zeros(4)), RobotCommand(0.0, -9.0, np.zeros(4))])
        assert r.robots[0].v == pytest.approx(0.26) and r.robots[0].pose.x == pytest.approx(0.26 * 0.08)
        assert r.robots[1].omega == pytest.approx(-0.26 / (0.287 / 2))  # turning in place: the wheels bind first
        # a fast turn is slowed along its arc: the outer wheel at 0.26 m/s, the curvature kept
        r = sim.step([RobotCommand(0.2, 1.0, np.zeros(4)), RobotCommand(0.1, 0.0, np.zeros(4))])
    v, omega = r.robots[0].v, r.robots[0].omega
    assert omega / v == pytest.approx(5.0)
    assert v + omega * 0.287 / 2 == pytest.approx(0.26)


def test_joints_move_within_rate_and_position_limits(context):
    with KinematicBackend(context) as sim:
        sim.reset([Pose2D(0, 0, 0), Pose2D(0, 1, 0)], [np.zeros(4), np.zeros(4)])
        far = np.array([3.0, -3.0, 0.1, 0.0])
        r = sim.step([RobotCommand(0, 0, far), RobotCommand(0, 0, far)])
        assert np.allclose(r.robots[0].joints, [0.32, -0.32, 0.1, 0.0])
        for _ in range(20):
            r = sim.step([RobotCommand(0, 0, far), RobotCommand(0, 0, far)])
    assert np.allclose(r.robots[0].joints[:2], [0.9 * math.pi, -0.57 * math.pi])


def test_acceleration_limit_when_asked(context):
    with KinematicBackend(context, limit_acceleration=True) as sim:
        sim.reset([Pose2D(0, 0, 0), Pose2D(0, 1, 0)], [np.zeros(4), np.zeros(4)])
        r = sim.step([RobotCommand(0.26, 0.0, np.zeros(4)), RobotCommand(0.0, 1.82, np.zeros(4))])
    assert r.robots[0].v == pytest.approx(0.08) and r.robots[1].omega == pytest.approx(0.32)
