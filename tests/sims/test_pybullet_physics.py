"""Physics of the PyBullet backend: the wheel model, the hinged rod and its force reading, the arm servos."""

from __future__ import annotations

import math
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

CONF = Path(__file__).resolve().parents[2] / "conf" / "sim" / "pybullet.yaml"
LIMITS = robot_limits(OmegaConf.load(Path(__file__).resolve().parents[2] / "conf" / "robot" / "waffle_pi_omx.yaml"))
DT = 0.08
L = 0.65
#: Arm holding the end effector 0.15 m ahead of the base at z = 0.2 m, gripper horizontal.
Q0 = np.array([0.0, 0.086, 0.894, -0.980])
#: Side by side, heading +Y, rod along X: robot1 inner (left of a left turn), robot2 outer.
START = (Pose2D(0.0, 0.0, math.pi / 2), Pose2D(L, 0.0, math.pi / 2))


def backend(**overrides):
    cfg = yaml.safe_load(CONF.read_text())
    cfg.pop("defaults")  # Hydra's defaults list; composition drops it
    cfg.update(overrides)
    ctx = BackendContext(dt_s=DT, seed=0, arm=None, urdf_path=urdf_path(), limits=LIMITS, load_length_m=L)
    return PybulletBackend.from_config(cfg, ctx)


def drive(b, n, cmd1, cmd2, q1=Q0, q2=Q0):
    readings = []
    for _ in range(n):
        readings.append(b.step([RobotCommand(*cmd1, q1), RobotCommand(*cmd2, q2)]))
    return readings


def ee_distance(reading) -> float:
    """Distance [m] between the two end effectors (the attachment points) of a reading."""
    return float(np.linalg.norm(reading.robots[1].ee_position - reading.robots[0].ee_position))


def ramp_distance(v, t, accel=1.0):
    """Distance covered from rest at constant acceleration up to v, then at v."""
    t_ramp = v / accel
    return v * t - 0.5 * v * t_ramp


def test_wheel_model_straight_line_matches_the_command():
    with backend(pose_source="truth") as b:
        b.reset(START, [Q0, Q0])
        n = 40  # 3.2 s
        readings = drive(b, n, (0.2, 0.0), (0.2, 0.0))
        expected = ramp_distance(0.2, n * DT)
        for i, state in enumerate(readings[-1].robots):
            travelled = state.pose_true.y - START[i].y
            assert travelled == pytest.approx(expected, rel=0.02)
            assert abs(state.pose_true.x - START[i].x) < 0.01
            assert abs(state.pose_true.theta - math.pi / 2) < 0.01
            assert state.v == pytest.approx(0.2, rel=0.02)
            assert abs(state.omega) < 0.02


def test_wheel_model_arc_matches_the_command():
    omega = 0.12
    radii = (1.0, 1.0 + L)  # turn left about (-1, 0)
    centre = np.array([-1.0, 0.0])
    with backend(pose_source="truth") as b:
        b.reset(START, [Q0, Q0])
        n = 50  # 4 s
        readings = drive(b, n, (omega * radii[0], omega), (omega * radii[1], omega))
        t_ramp = omega / 4.0  # the angular ramp is the shortest; the linear ramps finish at 0.12 and 0.198 s
        expected_turn = omega * n * DT
        for i, state in enumerate(readings[-1].robots):
            pose = state.pose_true
            assert math.dist((pose.x, pose.y), centre) == pytest.approx(radii[i], abs=0.01)
            assert pose.theta - math.pi / 2 == pytest.approx(expected_turn, rel=0.03, abs=omega * t_ramp)
            assert state.omega == pytest.approx(omega, rel=0.05)
            assert state.v == pytest.approx(omega * radii[i], rel=0.03)


def test_odometry_estimate_follows_the_truth_on_flat_ground():
    with backend(pose_source="odometry") as b:
        b.reset(START, [Q0, Q0])
        readings = drive(b, 40, (0.2, 0.1), (0.2 + 0.1 * L, 0.1))
        for state in readings[-1].robots:
            err = math.hypot(state.pose.x - state.pose_true.x, state.pose.y - state.pose_true.y)
            assert err < 0.02
            assert err > 0.0  # odometry is an estimate, not the truth
        assert b.metrics()["odometry_drift_m"] == pytest.approx(
            max(readings[-1].signals[f"odometry_error_robot{i}_m"] for i in (1, 2))
        )


def test_rod_holds_its_length_when_both_robots_stand_still():
    with backend() as b:
        first = b.reset(START, [Q0, Q0])
        assert ee_distance(first) == pytest.approx(L, abs=1e-4)
        readings = drive(b, 25, (0.0, 0.0), (0.0, 0.0))
        lengths = [ee_distance(r) for r in readings]
        assert max(abs(x - L) for x in lengths) < 5e-4
        half_weight = 0.5 * b.config.rod_mass_kg * 9.81
        last = readings[-1].signals
        assert last["fixture_force_robot1_n"] == pytest.approx(half_weight, rel=0.1)
        assert last["fixture_force_robot2_n"] == pytest.approx(half_weight, rel=0.1)
        assert abs(last["rod_axial_force_n"]) < 0.1  # below 0.5 mm of stretch
        z = [s.ee_position[2] for s in readings[-1].robots]
        assert z == pytest.approx([0.2, 0.2], abs=2e-3)  # the arms carry the rod


def test_rod_holds_its_length_when_the_robots_move_together():
    with backend() as b:
        b.reset(START, [Q0, Q0])
        readings = drive(b, 40, (0.2, 0.0), (0.2, 0.0))
        lengths = np.array([ee_distance(r) for r in readings])
        assert np.max(np.abs(lengths - L)) < 1e-3
        assert b.metrics()["fixture_force_max_n"] < 1.0
        axis = b.rod.axis()
        assert abs(axis[2]) < 0.01  # the fixtures keep the rod level


def test_force_reading_responds_when_the_bases_are_driven_apart():
    with backend() as b:
        b.reset(START, [Q0, Q0])
        rest = drive(b, 5, (0.0, 0.0), (0.0, 0.0))[-1].signals
        # Robot1 forward, robot2 backward: the rod turns on its fixtures and is pulled longer.
        readings = drive(b, 15, (0.05, 0.0), (-0.05, 0.0))
        pulled = readings[-1].signals
        pulled_length = ee_distance(readings[-1])
        assert pulled["rod_axial_force_n"] > 1.0
        assert pulled["fixture_force_robot1_n"] > rest["fixture_force_robot1_n"] + 1.0
        assert pulled["fixture_force_robot2_n"] > rest["fixture_force_robot2_n"] + 1.0
        assert pulled_length > L + 2e-3
        # The reading is the spring law of the load path: tension = k * stretch (+ damping).
        k = b.config.rod_axial_stiffness_npm
        stretch = pulled_length - L
        assert pulled["rod_axial_force_n"] == pytest.approx(k * stretch, rel=0.15)
        # Both fixtures carry the same axial force in opposite directions.
        assert pulled["fixture_force_robot1_n"] == pytest.approx(pulled["fixture_force_robot2_n"], rel=0.1)
        assert b.metrics()["fixture_force_max_n"] >= pulled["fixture_force_robot1_n"]
        # The rod turned about the vertical fixture axes, and stayed level.
        axis = b.rod.axis()
        assert abs(math.atan2(axis[1], axis[0])) > 0.05
        assert abs(axis[2]) < 0.01


def test_pushing_the_ends_together_compresses_the_rod():
    q_in = Q0 + np.array([0.02, 0.0, 0.0, 0.0])  # robot2's arm turns left, toward robot1
    with backend() as b:
        b.reset(START, [Q0, Q0])
        reading = drive(b, 1, (0.0, 0.0), (0.0, 0.0), Q0, q_in)[0]
        first, first_length = reading.signals, ee_distance(reading)
        # joint1 turns 0.02 rad at a 0.23 m lever: ~4.6 mm shorter, less what the bases give way.
        assert first_length < L - 2e-3
        assert first["rod_axial_force_n"] < -0.3
        k = b.config.rod_axial_stiffness_npm
        assert first["rod_axial_force_n"] == pytest.approx(k * (first_length - L), rel=0.25)


def test_arm_servos_respect_the_joint_rate_limit_and_reach_their_targets():
    lift = Q0 + np.array([0.0, -0.4, 0.4, 0.0])  # both arms alike: the rod moves without stretching
    with backend() as b:
        b.reset(START, [Q0, Q0])
        readings = drive(b, 12, (0.0, 0.0), (0.0, 0.0), lift, lift)
        joints = np.array([r.robots[0].joints for r in readings])
        steps = np.abs(np.diff(np.vstack([Q0, joints]), axis=0))
        assert np.all(steps <= 4.0 * DT * 1.05 + 1e-3)
        assert steps[0, 1] > 0.9 * 4.0 * DT  # the first step moves at the rate limit
        assert joints[-1] == pytest.approx(lift, abs=0.01)
        lengths = [ee_distance(r) for r in readings]
        assert max(abs(x - L) for x in lengths) < 2e-3


def test_standing_bases_hold_against_a_steady_rod_force():
    """The wheel servos have integral action: a steady pull does not make a standing base creep."""
    q_in = Q0 + np.array([0.02, 0.0, 0.0, 0.0])
    with backend(pose_source="truth") as b:
        b.reset(START, [Q0, Q0])
        readings = drive(b, 30, (0.0, 0.0), (0.0, 0.0), Q0, q_in)
        last = readings[-1]
        assert last.signals["rod_axial_force_n"] < -0.5  # still compressed after 2.4 s
        for start, state in zip(START, last.robots, strict=True):
            assert abs(state.pose_true.theta - start.theta) < 2e-3
            assert math.hypot(state.pose_true.x - start.x, state.pose_true.y - start.y) < 1e-3
