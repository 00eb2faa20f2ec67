import math

import numpy as np
import pytest

from methods.base_tracking.rrt_sampling import RrtSampling
from methods.errors import ConfigError
from methods.robot_state import Pose2D
from methods.unicycle import integrate_unicycle


def _cost(pose, cmd, target, rho, dt):
    end = integrate_unicycle(pose, cmd.v, cmd.omega, dt)
    return abs(math.hypot(target[0] - end.x, target[1] - end.y) - rho)


def test_choice_is_the_best_of_the_drawn_samples():
    ctrl = RrtSampling(reach_radius_m=0.1, samples=500, seed=3)
    pose, target = Pose2D(0.0, 0.0, 0.3), np.array([0.5, 0.4])
    cmd = ctrl.command(pose, target, 1)
    # Re-draw the same samples from an identically seeded twin and check none beats the choice.
    twin = RrtSampling(reach_radius_m=0.1, samples=500, seed=3)
    v = twin._rng.uniform(0.0, 0.26, 500)
    w = twin._rng.uniform(-1.82, 1.82, 500)
    costs = [_cost(pose, type(cmd)(a, b), target, 0.1, 0.08) for a, b in zip(v, w, strict=True)]
    assert ctrl.last_cost_m == pytest.approx(min(costs), abs=1e-12)
    assert _cost(pose, cmd, target, 0.1, 0.08) == pytest.approx(min(costs), abs=1e-12)


def test_samples_respect_limits_and_seed_reproduces():
    a = RrtSampling(0.1, samples=50, v_min_mps=0.05, v_max_mps=0.2, omega_max_radps=1.0, seed=7, stream=1)
    b = RrtSampling(0.1, samples=50, v_min_mps=0.05, v_max_mps=0.2, omega_max_radps=1.0, seed=7, stream=1)
    c = RrtSampling(0.1, samples=50, v_min_mps=0.05, v_max_mps=0.2, omega_max_radps=1.0, seed=7, stream=0)
    pose, target = Pose2D(0.0, 0.0, 0.0), np.array([1.0, 0.2])
    seq_a = [a.command(pose, target, 1) for _ in range(20)]
    seq_b = [b.command(pose, target, 1) for _ in range(20)]
    seq_c = [c.command(pose, target, 1) for _ in range(20)]
    assert seq_a == seq_b
    assert seq_a != seq_c
    for cmd in seq_a:
        assert 0.05 <= cmd.v <= 0.2 and -1.0 <= cmd.omega <= 1.0
    a.reset(pose)
    assert [a.command(pose, target, 1) for _ in range(20)] == seq_a


def test_homes_on_a_target_sequence():
    ctrl = RrtSampling(reach_radius_m=0.08, seed=0)
    targets = [np.array([0.5, 0.0]), np.array([0.8, 0.4]), np.array([0.4, 0.8])]
    pose = Pose2D(0.0, 0.0, 0.0)
    k = 0
    for _ in range(400):
        if math.hypot(targets[k][0] - pose.x, targets[k][1] - pose.y) <= 0.08:
            k += 1
            if k == len(targets):
                break
        cmd = ctrl.command(pose, targets[k], k)
        pose = integrate_unicycle(pose, cmd.v, cmd.omega, 0.08)
    assert k == len(targets)


def test_one_sample_is_allowed_and_stays_in_range():
    ctrl = RrtSampling(0.1, samples=1, v_min_mps=0.1, v_max_mps=0.1, omega_min_radps=0.5, omega_max_radps=0.5)
    cmd = ctrl.command(Pose2D(0, 0, 0), np.array([1.0, 0.0]), 1)
    assert cmd.v == pytest.approx(0.1) and cmd.omega == pytest.approx(0.5)


@pytest.mark.parametrize(
    "kwargs, key",
    [
        ({"samples": 0}, "samples"),
        ({"samples": 2.5}, "samples"),
        ({"reach_radius_m": 0.0}, "reach_radius_m"),
        ({"v_max_mps": -0.1}, "v_max_mps"),
        ({"v_min_mps": 0.3, "v_max_mps": 0.2}, "v_min_mps"),
        ({"omega_max_radps": 0.0}, "omega_max_radps"),
        ({"omega_min_radps": 2.0, "omega_max_radps": 1.0}, "omega_min_radps"),
        ({"dt_s": 0.0}, "dt_s"),
        ({"seed": -1}, "seed"),
    ],
)
def test_bad_arguments_name_the_key(kwargs, key):
    args = {"reach_radius_m": 0.1} | kwargs
    with pytest.raises(ConfigError) as err:
        RrtSampling(**args)
    assert err.value.key == key


def test_nearest_objective_minimises_the_distance_itself():
    pose, target = Pose2D(0.0, 0.0, 0.0), np.array([0.02, 0.0])  # closer than rho_d
    circle = RrtSampling(0.1, seed=1).command(pose, target, 1)
    nearest = RrtSampling(0.1, seed=1, objective="nearest").command(pose, target, 1)
    end_c = integrate_unicycle(pose, circle.v, circle.omega, 0.08)
    end_n = integrate_unicycle(pose, nearest.v, nearest.omega, 0.08)
    d_c = math.hypot(target[0] - end_c.x, target[1] - end_c.y)
    d_n = math.hypot(target[0] - end_n.x, target[1] - end_n.y)
    assert d_n < 0.005  # drives onto the target
    assert abs(d_c - 0.1) > 0.05  # eq. 14 cannot reach the circle in one period from here ...
    assert d_c > d_n  # ... and heads away from the target toward it


def test_unknown_objective():
    with pytest.raises(ConfigError) as err:
        RrtSampling(0.1, objective="closest")
    assert err.value.key == "objective"
