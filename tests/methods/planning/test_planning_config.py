"""The scenario and planner groups compose with their dataclass schemas and parse into checked objects."""

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from hydra.errors import ConfigCompositionException
from omegaconf import OmegaConf

import methods.planning as planning
from bench.config_schema import register_schemas
from bench.group_registries import PLANNERS
from methods.planning import PlannerSettings, Scenario

CONF = Path(__file__).resolve().parents[3] / "conf"


def _compose(overrides):
    register_schemas()
    with initialize_config_dir(config_dir=str(CONF), version_base=None):
        return compose(overrides=overrides)


@pytest.mark.parametrize("name", sorted(p.stem for p in (CONF / "scenario").glob("*.yaml")))
def test_every_scenario_composes_and_parses(name):
    cfg = _compose([f"+scenario={name}"])
    scenario = Scenario.from_mapping(OmegaConf.to_container(cfg.scenario, resolve=True))
    assert scenario.name == name


@pytest.mark.parametrize("name", sorted(p.stem for p in (CONF / "planner").glob("*.yaml")))
def test_every_planner_composes_and_parses(name):
    cfg = _compose([f"+planner={name}"])
    settings = PLANNERS.parse(OmegaConf.to_container(cfg.planner, resolve=True))
    assert isinstance(settings, PlannerSettings) and settings.name == name


def test_wrong_types_fail_at_composition():
    with pytest.raises(ConfigCompositionException, match="load_length_m"):
        _compose(["+scenario=doorway", "scenario.load_length_m=long"])
    with pytest.raises(ConfigCompositionException, match="neighbours"):
        _compose(["+planner=prm", "planner.neighbours=many"])


def test_public_names_resolve():
    for name in planning.__all__:
        assert getattr(planning, name) is not None


@pytest.mark.parametrize(
    ("key", "value", "says"),
    [
        ("heading_count", 0, "integer in [1, 64]"),
        ("heading_count", 2.5, "integer in [1, 64]"),
        ("connect_positions", 0, "integer in [1, 200]"),
        ("batch_positions", -3, "integer in [1, 100000]"),
        ("max_roadmap_vertices", 1, "integer in [2, 1000000]"),
        ("passage_fraction", 1.5, "[0.0, 1.0]"),
        ("passage_spread_m", -0.1, ">= 0"),
        ("taut_spacing_m", 0.01, "0 (off) or >= 0.05 m"),
        ("name", "lazyprmstar", "must be one of"),
    ],
)
def test_bad_planner_settings_name_the_key(key, value, says):
    from methods.errors import ConfigError

    prm = OmegaConf.to_container(_compose(["+planner=prm"]).planner, resolve=True)
    with pytest.raises(ConfigError) as err:
        PLANNERS.parse(prm | {key: value})
    assert err.value.key == f"planner.{key}" and says in err.value.problem
    assert "\n" not in str(err.value)


def test_bad_planner_setting_from_the_command_line_is_one_line_and_exit_2():
    import os
    import subprocess
    import sys

    root = Path(__file__).resolve().parents[3]
    env = dict(os.environ, LF_SQP_KERNEL="python")  # whatever the state of the IK's compiled kernel
    out = subprocess.run(
        [sys.executable, "-m", "bench", "scenario=doorway", "planner=prm", "planner.heading_count=0"],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert out.returncode == 2
    assert out.stderr.strip().splitlines() == ["error: planner.heading_count: must be an integer in [1, 64], got 0"]
