"""The PyBullet backend as a `Backend`: protocol, reset, collisions, determinism, rendering, lifecycle."""

from __future__ import annotations

import math
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
import yaml
from omegaconf import OmegaConf

from bench.trial_builder import robot_limits
from methods.backend_protocol import Backend, BackendContext
from methods.errors import BackendError, ConfigError
from methods.ik.arm_model import ArmModel
from methods.planning.planned_trajectories import Obstacle
from methods.robot_state import Pose2D, RobotCommand
from sims.assets import urdf_path
from sims.pybullet_backend import PybulletBackend

CONF = Path(__file__).resolve().parents[2] / "conf" / "sim" / "pybullet.yaml"
LIMITS = robot_limits(OmegaConf.load(Path(__file__).resolve().parents[2] / "conf" / "robot" / "waffle_pi_omx.yaml"))
DT = 0.08
L = 0.65
Q0 = np.array([0.0, 0.086, 0.894, -0.980])
START = (Pose2D(0.0, 0.0, math.pi / 2), Pose2D(L, 0.0, math.pi / 2))


def box(x0, y0, x1, y1, name, height=0.3):
    return Obstacle(np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]), height, name)


def make(seed=0, obstacles=(), run_dir=None, arm=None, **overrides):
    cfg = yaml.safe_load(CONF.read_text())
    cfg.pop("defaults")  # Hydra's defaults list; composition drops it
    cfg.update(overrides)
    ctx = BackendContext(
        dt_s=DT,
        seed=seed,
        arm=arm,
        urdf_path=urdf_path(),
        limits=LIMITS,
        load_length_m=L,
        obstacles=tuple(obstacles),
        run_dir=run_dir,
    )
    return PybulletBackend.from_config(cfg, ctx)


def run(b, n, v=(0.15, 0.15), omega=(0.1, 0.1)):
    out = []
    for _ in range(n):
        out.append(b.step([RobotCommand(v[0], omega[0], Q0), RobotCommand(v[1], omega[1], Q0)]))
        if out[-1].failure:
            break
    return out


def test_is_a_backend_and_reset_reads_the_placed_robots():
    arm = ArmModel.from_urdf(urdf_path())
    with make(arm=arm) as b:
        assert isinstance(b, Backend)
        assert b.dt_s == DT
        first = b.reset(START, [Q0, Q0])
        assert first.time_s == 0.0 and first.failure is None
        for pose, state in zip(START, first.robots, strict=True):
            assert state.pose_true.x == pytest.approx(pose.x, abs=1e-6)
            assert state.pose_true.y == pytest.approx(pose.y, abs=1e-6)
            assert state.pose_true.theta == pytest.approx(pose.theta, abs=1e-6)
            assert state.pose.x == pytest.approx(state.pose_true.x, abs=1e-6)  # odometry starts at the truth
            assert state.joints == pytest.approx(Q0, abs=1e-9)
            # PyBullet's end_effector_link and the Pinocchio model of the same URDF agree.
            assert state.ee_position == pytest.approx(arm.ee_world(pose, Q0), abs=1e-5)
        assert set(first.signals) >= {"fixture_force_robot1_n", "fixture_force_robot2_n", "rod_axial_force_n"}


def test_ee_positions_agree_with_the_arm_model_while_driving():
    arm = ArmModel.from_urdf(urdf_path())
    with make(arm=arm, pose_source="truth") as b:
        b.reset(START, [Q0, Q0])
        last = run(b, 20)[-1]
        for state in last.robots:
            assert state.ee_position == pytest.approx(arm.ee_world(state.pose_true, state.joints), abs=2e-3)


def test_one_measure_reads_what_the_single_reads_give():
    with make() as b:
        b.reset(START, [Q0, Q0])
        run(b, 5)
        for robot in b.robots:
            m = robot.measure()
            assert m.wheels.tolist() == robot.wheel_angles().tolist()
            assert m.joints.tolist() == robot.joint_positions().tolist()
            assert m.ee.tolist() == robot.ee_frame()[0].tolist()
            assert m.v != 0.0 and m.omega != 0.0


def test_reset_reports_end_effectors_too_far_apart_for_the_rod():
    with make() as b:
        first = b.reset((START[0], Pose2D(L + 0.05, 0.0, math.pi / 2)), [Q0, Q0])
        assert first.failure is not None and first.failure.startswith("rod: the end effectors are 0.700 m apart")


def test_misuse_raises_backend_errors():
    b = make()
    with pytest.raises(BackendError, match="before reset"):
        b.step([RobotCommand.stop(Q0), RobotCommand.stop(Q0)])
    b.reset(START, [Q0, Q0])
    with pytest.raises(BackendError, match="2 commands"):
        b.step([RobotCommand.stop(Q0)])
    b.close()
    b.close()  # twice is fine
    with pytest.raises(BackendError, match="closed"):
        b.step([RobotCommand.stop(Q0), RobotCommand.stop(Q0)])


def test_from_config_rejects_a_bad_rate_ratio_with_one_line():
    with pytest.raises(ConfigError) as err:
        make(physics_rate_hz=310)
    assert err.value.key == "physics_rate_hz" and "24.8" in str(err.value) and "\n" not in str(err.value)


def test_collision_of_a_robot_with_an_obstacle_ends_the_trial_with_a_reason():
    wall = box(-0.4, 0.5, -0.05, 0.6, "wall_a")  # in front of robot1's left half, clear of the arm and rod
    with make(obstacles=[wall]) as b:
        b.reset(START, [Q0, Q0])
        readings = run(b, 60, v=(0.2, 0.2), omega=(0.0, 0.0))
        failed = readings[-1]
        assert failed.failure is not None
        assert failed.failure.startswith("collision: robot1 ")
        assert "with obstacle 'wall_a' at t=" in failed.failure
        t = float(failed.failure.split("t=")[1].split(" s")[0])
        # Front of the base is 0.069 m ahead of base_footprint; the wall is 0.5 m ahead: ~0.43 m at 0.2 m/s.
        assert 1.8 < t < 2.6
        assert all(r.failure is None for r in readings[:-1])


def test_collision_of_the_rod_with_an_obstacle_is_reported_as_the_rod():
    post = box(0.28, 0.5, 0.37, 0.6, "post", height=0.5)  # between the robots, in the rod's way
    with make(obstacles=[post]) as b:
        b.reset(START, [Q0, Q0])
        readings = run(b, 60, v=(0.2, 0.2), omega=(0.0, 0.0))
        assert readings[-1].failure is not None
        assert readings[-1].failure.startswith("collision: rod with obstacle 'post' at t=")


def test_non_convex_obstacles_collide_where_they_are_and_not_in_their_hull():
    # An L whose notch holds robot1's path: the convex hull would block it, the L does not.
    ell = Obstacle(np.array([[-0.6, 1.0], [0.9, 1.0], [0.9, 1.2], [-0.4, 1.2], [-0.4, 3.0], [-0.6, 3.0]]), 0.3, "ell")
    with make(obstacles=[ell]) as b:
        b.reset(START, [Q0, Q0])
        readings = run(b, 80, v=(0.2, 0.2), omega=(0.0, 0.0))
        assert readings[-1].failure is not None and "obstacle 'ell'" in readings[-1].failure
        t = float(readings[-1].failure.split("t=")[1].split(" s")[0])
        assert 4.0 < t < 5.5  # at the L's bottom bar (y = 1.0), not earlier


def test_the_same_seed_gives_the_same_trial_and_noise_depends_on_the_seed():
    def trial(seed):
        with make(seed=seed, odometry_noise_std=0.02, pose_source="odometry") as b:
            b.reset(START, [Q0, Q0])
            readings = run(b, 15)
            return [
                (s.pose.x, s.pose.y, s.pose.theta, s.pose_true.x, s.pose_true.y, *s.joints, *s.ee_position)
                for r in readings
                for s in r.robots
            ], [tuple(sorted(r.signals.items())) for r in readings]

    a, b_, c = trial(1), trial(1), trial(2)
    assert a == b_
    assert a[0][0] != c[0][0]


def test_pose_source_selects_truth_or_odometry():
    with make(pose_source="truth") as b:
        b.reset(START, [Q0, Q0])
        last = run(b, 20)[-1]
        assert all(s.pose == s.pose_true for s in last.robots)
    with make(pose_source="odometry") as b:
        b.reset(START, [Q0, Q0])
        last = run(b, 20)[-1]
        assert all(s.pose != s.pose_true for s in last.robots)


def test_metrics_report_forces_drift_and_speed():
    with make() as b:
        b.reset(START, [Q0, Q0])
        run(b, 20)
        m = b.metrics()
    assert m["fixture_force_max_n"] >= m["fixture_force_rms_n"] > 0.0
    assert m["odometry_drift_m"] >= 0.0
    assert m["real_time_factor"] > 0.0
    assert m["physics_rate_hz"] == 250.0
    assert "render_file" not in m


def test_render_writes_a_gif_of_the_trial(tmp_path):
    with make(run_dir=tmp_path, render=True, render_every=2, render_width_px=96, render_height_px=72) as b:
        b.reset(START, [Q0, Q0])
        run(b, 6)
    gif = tmp_path / "trial.gif"
    assert b.metrics()["render_file"] == str(gif)
    frames = iio.imread(gif, index=None)
    assert frames.shape[0] == 4  # reset, steps 2, 4, 6
    assert frames.shape[1:3] == (72, 96)
    assert frames.std() > 10  # not a blank image


def test_render_needs_a_run_directory():
    with pytest.raises(ConfigError) as err:
        make(render=True)
    assert err.value.key == "render"


def test_gui_without_a_display_is_a_clear_error(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(BackendError, match="display"):
        make(gui=True)


def test_two_backends_live_side_by_side():
    with make() as a, make() as b:
        assert isinstance(a, PybulletBackend) and a.world.client != b.world.client
        ra = a.reset(START, [Q0, Q0])
        rb = b.reset(START, [Q0, Q0])
        assert ra.robots[0].pose_true == rb.robots[0].pose_true


def test_collision_between_the_robots_ends_the_trial():
    arm = ArmModel.from_urdf(urdf_path())
    q1 = Q0 + np.array([math.pi / 4, 0.0, 0.0, 0.0])  # robot1's arm turned to its left (world -x)
    q2 = Q0 - np.array([math.pi / 4, 0.0, 0.0, 0.0])  # robot2's arm turned to its right (world +x)
    lateral = abs(arm.fk(q1)[1])
    gap = L - 2 * lateral  # base distance that puts the end effectors L apart
    assert 0.27 < gap < 0.35  # bases 0.266 m wide: a few cm apart
    poses = (Pose2D(0.0, 0.0, math.pi / 2), Pose2D(gap, 0.0, math.pi / 2))
    with make() as b:
        first = b.reset(poses, [q1, q2])
        assert first.failure is None
        readings = []
        for _ in range(40):
            readings.append(b.step([RobotCommand(0.0, 0.0, q1), RobotCommand(0.0, -1.0, q2)]))
            if readings[-1].failure:
                break
        assert readings[-1].failure is not None
        assert readings[-1].failure.startswith("collision: robot1 with robot2 at t=")


def test_robots_have_the_waffle_pi_and_omx_masses():
    with make() as b:
        for robot in b.robots:
            # Waffle Pi 1.8 kg (e-Manual) + OMX links 0.59 kg + gripper and end-effector frames.
            assert robot.mass_kg == pytest.approx(1.8 + 0.0791 + 0.0984 + 0.1385 + 0.1327 + 0.1433, abs=0.01)
