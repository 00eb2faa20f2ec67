"""The ik group's one road (its registry, settings, build_ik_solver), the package's names, IKProblem input checks."""

from pathlib import Path

import numpy as np
import pytest
import yaml

import methods.ik as ik_pkg
from bench.group_registries import IKS
from methods.errors import ConfigError, IKError
from methods.ik import IKProblem, ProxsuiteSQP, SlsqpIK
from methods.ik.arm_model import ArmModel
from methods.ik.ik_settings import ProxsuiteSettings, SlsqpSettings, build_ik_solver
from sims.assets import urdf_path

CONF = Path(__file__).resolve().parents[3] / "conf" / "ik"


@pytest.fixture(scope="module")
def arm():
    return ArmModel.from_urdf(urdf_path())


def test_public_names_resolve():
    for name in ik_pkg.__all__:
        assert getattr(ik_pkg, name) is not None


@pytest.mark.parametrize(("stem", "cls"), [("proxsuite", ProxsuiteSQP), ("slsqp", SlsqpIK)])
def test_config_files_build_their_solver(arm, stem, cls):
    cfg = yaml.safe_load((CONF / f"{stem}.yaml").read_text())
    assert cfg.pop("defaults") == [f"{stem}_schema", "_self_"]
    assert cfg["name"] == stem
    solver = IKS.build(stem, IKS.parse(cfg), arm=arm)
    assert isinstance(solver, cls)
    assert solver.tolerances.target_m == cfg["tolerance_m"]
    result = solver.solve_leader(arm.fk(np.array([0.1, 0.2, 0.3, -0.5])), np.array([0.1, 0.2, 0.3, -0.5]), 0.08)
    assert result.feasible


def _conf(stem, **changes):
    cfg = yaml.safe_load((CONF / f"{stem}.yaml").read_text())
    del cfg["defaults"]
    return cfg | changes


def test_unknown_name_and_parameter():
    with pytest.raises(ConfigError) as err:
        IKS.parse({"name": "ipopt"})
    assert err.value.key == "ik.name"
    with pytest.raises(ConfigError) as err:
        IKS.parse(_conf("proxsuite", tolerance=1e-3))
    assert err.value.key == "ik.tolerance"
    with pytest.raises(ConfigError) as err:
        IKS.parse(_conf("slsqp", damping=1e-3))
    assert err.value.key == "ik.damping"


@pytest.mark.parametrize(
    ("name", "params", "key"),
    [
        ("proxsuite", {"tolerance_m": -1.0}, "tolerance_m"),
        ("proxsuite", {"load_tolerance_m": 1e-5}, "load_tolerance_m"),
        ("proxsuite", {"damping": 0.0}, "damping"),
        ("proxsuite", {"max_iterations": 0}, "max_iterations"),
        ("proxsuite", {"residual_damping": -1.0}, "residual_damping"),
        ("slsqp", {"ftol": 0.0}, "ftol"),
        ("slsqp", {"pitch_tolerance_rad": float("nan")}, "pitch_tolerance_rad"),
    ],
)
def test_bad_values_name_their_key(name, params, key):
    settings = {"proxsuite": ProxsuiteSettings, "slsqp": SlsqpSettings}[name]
    values = {k: v for k, v in _conf(name, **params).items() if k != "name"}
    with pytest.raises(ConfigError) as err:
        settings(**values)
    assert err.value.key == key


def test_settings_build_their_solver_without_the_registry(arm):
    values = {k: v for k, v in _conf("slsqp").items() if k != "name"}
    solver = build_ik_solver(SlsqpSettings(**values), arm)
    assert isinstance(solver, SlsqpIK) and solver.tolerances.target_m == values["tolerance_m"]


def test_problem_bounds_intersect_limits_and_rate_box(arm):
    q_prev = np.array([arm.upper[0] - 0.1, 0.0, 0.0, 0.0])
    problem = IKProblem.build(arm, np.zeros(3), q_prev, 0.08)
    np.testing.assert_allclose(problem.box_upper, [arm.upper[0], 0.32, 0.32, 0.32])
    np.testing.assert_allclose(problem.box_lower, q_prev - 0.32)
    assert not problem.is_follower and not problem.bounds_empty
    follower = IKProblem.build(arm, np.zeros(3), q_prev, 0.08, np.ones(3), 0.65)
    assert follower.is_follower and follower.load_length_m == 0.65


@pytest.mark.parametrize(
    ("kwargs", "error"),
    [
        ({"target_base": np.zeros(2)}, IKError),
        ({"target_base": np.array([0.0, np.nan, 0.0])}, IKError),
        ({"q_prev": np.zeros(5)}, IKError),
        ({"q_prev": np.array([0.0, np.inf, 0.0, 0.0])}, IKError),
        ({"dt_s": 0.0}, ConfigError),
        ({"dt_s": float("nan")}, ConfigError),
        ({"leader_ee_base": np.ones(3), "load_length_m": 0.0}, ConfigError),
        ({"leader_ee_base": np.ones(3), "load_length_m": None}, ConfigError),
        ({"leader_ee_base": np.ones(2), "load_length_m": 0.65}, IKError),
    ],
)
def test_problem_rejects_bad_input(arm, kwargs, error):
    args = {"target_base": np.zeros(3), "q_prev": np.zeros(4), "dt_s": 0.08} | kwargs
    with pytest.raises(error):
        IKProblem.build(arm, **args)
