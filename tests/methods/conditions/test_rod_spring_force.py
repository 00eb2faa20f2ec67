import numpy as np
import pytest

from methods.conditions import ConditionSettings, draw_disturbances, rod_spring_force_n, rod_spring_stiffness_npm
from methods.errors import ConfigError


def test_force_is_the_spring_on_the_true_error_tension_positive():
    assert rod_spring_force_n(0.0, 200.0) == 0.0
    assert rod_spring_force_n(0.005, 200.0) == pytest.approx(1.0)
    assert rod_spring_force_n(-0.005, 200.0) == pytest.approx(-1.0)  # compressed
    errors = np.array([0.001, 0.002, 0.004])
    assert np.allclose(rod_spring_force_n(errors, 150.0), 150.0 * errors)  # grows in proportion


def test_stiffness_is_nominal_without_a_spread():
    levels = ConditionSettings(rod_axial_stiffness_npm=350.0).effective()
    assert rod_spring_stiffness_npm(levels, seed=3) == 350.0
    assert rod_spring_stiffness_npm(levels, seed=3, nominal_npm=200.0) == 200.0  # PyBullet's own spring


def test_a_spread_draws_the_same_factor_pybullets_rod_gets_paired_by_seed():
    levels = ConditionSettings(rod_stiffness_spread=0.25).effective()
    k = [rod_spring_stiffness_npm(levels, seed) for seed in range(6)]
    assert k[2] == rod_spring_stiffness_npm(levels, 2)
    assert len(set(k)) == 6 and 200.0 * 0.25 < np.std(k) * 4 < 200.0 * 0.25 * 8
    assert k[4] == pytest.approx(200.0 * draw_disturbances(levels, 4).rod_stiffness_factor, rel=0)
    unscaled = ConditionSettings(rod_stiffness_spread=0.25, scale=0.0).effective()
    assert rod_spring_stiffness_npm(unscaled, 4) == 200.0  # scale 0: no spread, and k itself is not scaled


@pytest.mark.parametrize("value", [0.0, -1.0, float("nan")])
def test_a_stiffness_that_is_not_positive_names_its_key(value):
    with pytest.raises(ConfigError, match="rod_axial_stiffness_npm: must be > 0"):
        ConditionSettings.from_config({"rod_axial_stiffness_npm": value})
