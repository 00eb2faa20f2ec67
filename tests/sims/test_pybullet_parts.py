"""Unit tests of the PyBullet backend's pure parts: config checks, drive limiter, wheel odometry, obstacle geometry."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml
from omegaconf import OmegaConf

from bench.trial_builder import robot_limits
from methods.errors import ConfigError
from methods.robot_state import Pose2D
from sims.pybullet_config import PybulletConfig
from sims.pybullet_drive_limiter import PybulletDriveLimiter
from sims.pybullet_wheel_odometry import PybulletWheelOdometry
from sims.pybullet_world import is_convex, prism_mesh, triangulate

CONF = Path(__file__).resolve().parents[2] / "conf" / "sim" / "pybullet.yaml"
LIMITS = robot_limits(OmegaConf.load(Path(__file__).resolve().parents[2] / "conf" / "robot" / "waffle_pi_omx.yaml"))


def sim_cfg(**overrides):
    cfg = yaml.safe_load(CONF.read_text())
    cfg.pop("defaults")  # Hydra's defaults list; composition drops it
    cfg.update(overrides)
    return cfg


# ---------------------------------------------------------------- config


def test_shipped_config_is_valid_and_gives_20_substeps():
    cfg = PybulletConfig.from_mapping(sim_cfg(), 0.08)
    assert cfg.substeps(0.08) == 20
    assert cfg.gui is False and cfg.render is False


def test_rate_ratio_check_rejects_a_fractional_number_of_physics_steps_in_one_line():
    with pytest.raises(ConfigError) as err:
        PybulletConfig.from_mapping(sim_cfg(physics_rate_hz=240), 0.08)
    message = str(err.value)
    assert err.value.key == "physics_rate_hz"
    assert "\n" not in message
    assert "240" in message and "0.08" in message and "19.2" in message


@pytest.mark.parametrize("rate", [100.0, 125.0, 250.0, 500.0, 1000.0])
def test_rate_ratio_check_accepts_whole_ratios(rate):
    assert PybulletConfig.from_mapping(sim_cfg(physics_rate_hz=rate), 0.08).substeps(0.08) == round(rate * 0.08)


def test_rate_below_the_control_rate_is_rejected():
    with pytest.raises(ConfigError, match="physics_rate_hz"):
        PybulletConfig.from_mapping(sim_cfg(physics_rate_hz=5), 0.08)


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("pose_source", "gps"),
        ("wheel_torque_nm", -1.0),
        ("arm_position_gain", 0.0),
        ("render_every", 0),
        ("gui", "yes"),
        ("solver_iterations", 2.5),
        ("rod_axial_stiffness_npm", 0.0),
    ],
)
def test_bad_values_name_their_key(key, value):
    with pytest.raises(ConfigError) as err:
        PybulletConfig.from_mapping(sim_cfg(**{key: value}), 0.08)
    assert err.value.key == key


def test_unknown_and_missing_keys_are_reported():
    with pytest.raises(ConfigError) as err:
        PybulletConfig.from_mapping(sim_cfg(physics_rate=250), 0.08)
    assert err.value.key == "physics_rate"
    cfg = sim_cfg()
    del cfg["rod_mass_kg"]
    with pytest.raises(ConfigError) as err:
        PybulletConfig.from_mapping(cfg, 0.08)
    assert err.value.key == "rod_mass_kg"


# ---------------------------------------------------------------- drive limiter


def test_limiter_clips_speeds_and_ramps_within_acceleration_limits():
    drive = PybulletDriveLimiter(LIMITS, wheel_max_speed_radps=8.06)
    assert drive.set_target(1.0, -5.0) == (0.26, -1.82)
    dt = 0.004
    refs = [drive.advance(dt) for _ in range(200)]
    v = np.array([r[0] for r in refs])
    w = np.array([r[1] for r in refs])
    assert np.all(np.abs(np.diff(v)) <= 1.0 * dt + 1e-12)
    assert np.all(np.abs(np.diff(w)) <= 4.0 * dt + 1e-12)
    assert v[-1] == pytest.approx(0.26) and w[-1] == pytest.approx(-1.82)
    # 0.26 m/s at 1 m/s^2 takes 0.26 s = 65 physics steps.
    assert v[63] < 0.26 and v[65] == pytest.approx(0.26)


def test_limiter_wheel_speeds_follow_the_differential_drive_model_and_are_capped():
    drive = PybulletDriveLimiter(LIMITS, wheel_max_speed_radps=8.06)
    left, right = drive.wheel_speeds(0.1, 0.5)
    assert left == pytest.approx((0.1 - 0.5 * 0.1435) / 0.033)
    assert right == pytest.approx((0.1 + 0.5 * 0.1435) / 0.033)
    left, right = drive.wheel_speeds(0.26, 1.82)
    assert right == 8.06 and left == pytest.approx((0.26 - 1.82 * 0.1435) / 0.033)


@pytest.mark.parametrize(
    ("start", "target"),
    [
        ((0.0, 0.0), (0.2, 0.0)),
        ((0.2, 0.3), (0.0, 0.0)),
        ((0.1, 0.1), (0.1, 0.1)),
        ((-0.0, 0.0), (0.0, -0.0)),
        ((0.0, 0.0), (0.26, 1.8)),
        ((0.05, -0.2), (0.0501, -0.2001)),
    ],
)
def test_ramp_of_a_period_is_advance_step_by_step_to_the_bit(start, target):
    stepwise, planned = (PybulletDriveLimiter(LIMITS, 8.06) for _ in range(2))
    for limiter in (stepwise, planned):
        limiter.set_target(*start)
        for _ in range(200):
            limiter.advance(0.004)  # reach start
        limiter.set_target(*target)
    expected = [stepwise.wheel_speeds(*stepwise.advance(0.004)) for _ in range(20)]
    ramp = planned.ramp_wheel_speeds(20, 0.004)
    got = ramp + [ramp[-1]] * (20 - len(ramp))
    bits = [[math.copysign(1.0, x) for x in pair] for pair in expected]
    assert got == expected and [[math.copysign(1.0, x) for x in pair] for pair in got] == bits
    assert planned.reference == stepwise.reference
    assert [math.copysign(1.0, x) for x in planned.reference] == [math.copysign(1.0, x) for x in stepwise.reference]


def test_limiter_replaces_non_finite_commands_by_a_stop():
    drive = PybulletDriveLimiter(LIMITS, wheel_max_speed_radps=8.06)
    assert drive.set_target(float("nan"), 0.3) == (0.0, 0.0)


# ---------------------------------------------------------------- odometry


def _odometry(resolution=0.0, noise=0.0, seed=0):
    return PybulletWheelOdometry(0.033, 0.287, resolution, noise, np.random.default_rng(seed))


def test_odometry_integrates_straight_lines_and_arcs_exactly():
    odo = _odometry()
    odo.reset(Pose2D(1.0, -1.0, math.pi / 2), np.zeros(2))
    # Straight: both wheels turn 10 rad -> 0.33 m.
    odo.update(np.array([10.0, 10.0]), 1.0)
    assert odo.pose.x == pytest.approx(1.0) and odo.pose.y == pytest.approx(-0.67)
    # Arc of radius R: wheel distances (R -/+ sep/2) * phi.
    odo = _odometry()
    odo.reset(Pose2D(0.0, 0.0, 0.0), np.zeros(2))
    radius, phi = 1.0, math.pi / 2
    angles = np.array([(radius - 0.1435) * phi, (radius + 0.1435) * phi]) / 0.033
    for k in range(1, 11):
        odo.update(angles * k / 10, 0.08)
    assert odo.pose.x == pytest.approx(1.0, abs=1e-9)
    assert odo.pose.y == pytest.approx(1.0, abs=1e-9)
    assert odo.pose.theta == pytest.approx(math.pi / 2)
    assert odo.velocity[1] == pytest.approx(phi / 10 / 0.08)


def test_odometry_quantises_to_the_encoder_resolution():
    res = 2 * math.pi / 4096
    odo = _odometry(resolution=res)
    odo.reset(Pose2D(0.0, 0.0, 0.0), np.zeros(2))
    odo.update(np.array([0.5 * res, 0.5 * res]), 0.08)
    assert odo.pose.x == 0.0  # below one tick
    odo.update(np.array([1000.3 * res, 1000.3 * res]), 0.08)
    assert odo.pose.x == pytest.approx(1000 * res * 0.033)


def test_odometry_ticks_on_floats_are_np_floor_to_the_bit():
    res = 2 * math.pi / 4096
    odo = _odometry(resolution=res)
    angles = [0.0, -0.0, 0.3 * res, -0.3 * res, res, -res, 1000 * res, -1000.5 * res, 123.456, -0.001, math.inf]
    expected = (np.floor(np.array(angles) / res) * res).tolist()
    got = [odo._tick(a) for a in angles]
    assert [math.copysign(1.0, x) for x in got] == [math.copysign(1.0, x) for x in expected]  # -0.0 kept
    assert got == expected
    assert math.isnan(odo._tick(math.nan))


def test_odometry_noise_is_seeded():
    poses = []
    for seed in (3, 3, 4):
        odo = _odometry(noise=0.05, seed=seed)
        odo.reset(Pose2D(0.0, 0.0, 0.0), np.zeros(2))
        for k in range(1, 21):
            odo.update(np.array([k, k], dtype=float), 0.08)
        poses.append(odo.pose)
    assert poses[0] == poses[1]
    assert poses[0] != poses[2]
    assert abs(poses[0].y) > 0.0  # the noise turned the straight line


# ---------------------------------------------------------------- obstacle geometry


def test_convexity_and_triangulation_of_a_non_convex_polygon():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    ell = np.array([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]], dtype=float)
    assert is_convex(square)
    assert not is_convex(ell)
    triangles = triangulate(ell)
    assert len(triangles) == 4

    def area(t):
        a, b, c = ell[list(t)]
        return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))

    assert all(area(t) > 0 for t in triangles)
    assert sum(area(t) for t in triangles) == pytest.approx(3.0)


def test_prism_mesh_has_caps_and_sides():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float)
    vertices, indices = prism_mesh(square, 0.5)
    assert len(vertices) == 8
    assert len(indices) == 3 * (2 * 2 + 2 * 4)
    assert max(v[2] for v in vertices) == 0.5


def test_importing_the_backend_prints_no_pybullet_banner():
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, "-c", "import sims.pybullet_backend"], capture_output=True, text=True, check=True
    )
    assert "pybullet build time" not in done.stderr + done.stdout
