"""PyBullet under ``conditions=field``: the physics draw reaches the world and pairs across methods."""

import pytest
from omegaconf import OmegaConf

from bench.config_check import compose_config
from bench.trial import Trial

DRAW = ("payload_mass_kg", "rod_stiffness_factor", "wheel_friction_factor_robot1_left",
        "wheel_friction_factor_robot2_right")


def _run(*overrides):
    cfg = compose_config(["sim=pybullet", "log_mcap=false", "progress=false", "max_duration_s=1.0", *overrides])
    return Trial(OmegaConf.to_container(cfg, resolve=True)).run().metrics


@pytest.fixture(scope="module")
def field_png():
    return _run("conditions=field", "seed=2")


def test_the_draw_is_reported_and_paired_across_methods(field_png):
    rrt = _run("conditions=field", "seed=2", "method=rrt")
    other = _run("conditions=field", "seed=3")
    assert all(field_png[k] == rrt[k] for k in DRAW)
    assert any(field_png[k] != other[k] for k in DRAW)
    assert 0.0 < field_png["payload_mass_kg"] <= 0.2


def test_the_payload_loads_the_fixtures():
    # sensing and link ideal, only a payload: the fixtures carry the rod's weight (0.49 N) and more
    nominal = _run("seed=2")
    loaded = _run("seed=2", "conditions.payload_mass_kg=0.2")
    assert 0.0 < loaded["payload_mass_kg"] <= 0.2 and "payload_mass_kg" not in nominal
    extra_weight_n = loaded["payload_mass_kg"] * 9.81 / 2  # per fixture
    assert loaded["fixture_force_rms_n"] > nominal["fixture_force_rms_n"] + 0.5 * extra_weight_n


def test_the_rod_force_model_takes_pybullets_drawn_spring(field_png):
    # the model's k is PyBullet's own spring (sim.rod_axial_stiffness_npm = 200 N/m) with the trial's draw
    assert field_png["rod_spring_stiffness_npm"] == pytest.approx(200.0 * field_png["rod_stiffness_factor"])
    assert field_png["rod_spring_force_max_n"] == pytest.approx(
        field_png["rod_spring_stiffness_npm"] * field_png["load_length_error_max_m"])
    # its static part of the measured force: the same order (the damper and the dynamics add to the measured)
    assert 0.3 * field_png["rod_axial_force_max_n"] < field_png["rod_spring_force_max_n"]
    assert field_png["rod_spring_force_max_n"] < 3.0 * field_png["rod_axial_force_max_n"]
