"""The one road from config to objects: every choice composes and parses, defaults live only in conf/."""

from __future__ import annotations

import dataclasses
import inspect
import subprocess
import sys

import numpy as np
import pytest
from omegaconf import OmegaConf

from bench.config_check import compose_config
from bench.group_registries import REGISTRIES
from bench.project_files import CONF_DIR
from bench.trial import Trial
from bench.trial_builder import parse_config
from bench.trial_settings import RobotSettings, TrialSettings
from methods.errors import ConfigError


def _is_planning_problem(scenario: str) -> bool:
    """A scenario with a planning problem instead of a path needs a planner."""
    return "problem" in OmegaConf.load(CONF_DIR / "scenario" / f"{scenario}.yaml")


def _yaml_values(path) -> dict:
    """The keys a choice's YAML sets, with those of the choices it extends (``defaults: [prm, _self_]``)."""
    raw = OmegaConf.to_container(OmegaConf.load(path), resolve=False)
    values: dict = {}
    for parent in raw.get("defaults", []):
        if isinstance(parent, str) and parent != "_self_" and not parent.endswith("_schema"):
            values |= _yaml_values(path.parent / f"{parent}.yaml")
    return values | {k: v for k, v in raw.items() if k not in ("defaults", "name", "hydra")}


def _settings_files():
    for group, registry in REGISTRIES.items():
        for name, choice in registry.choices.items():
            yield pytest.param(choice.settings, CONF_DIR / group / f"{name}.yaml", id=f"{group}={name}")
    yield pytest.param(RobotSettings, CONF_DIR / "robot" / "waffle_pi_omx.yaml", id="robot")
    yield pytest.param(TrialSettings, CONF_DIR / "config.yaml", id="primary")


@pytest.mark.parametrize(("settings", "path"), list(_settings_files()))
def test_each_value_is_written_once_in_the_choice_yaml(settings, path):
    """A required key is set by its YAML; a key with a schema default (None) is set there only to change it."""
    values = _yaml_values(path)
    fields = {f.name: f for f in dataclasses.fields(settings) if f.name != "name"}  # name: the file's own
    assert set(values) <= set(fields), f"{path.name} sets keys its settings do not have"
    for name, f in fields.items():
        if f.default is dataclasses.MISSING:
            assert name in values, f"{path.name} must set {name} (conf/ is the only home of its value)"
        elif name in values:
            assert values[name] != f.default, f"{name}: {path.name} repeats the schema default {f.default!r}"


#: Components whose keyword defaults (for use without the harness) must equal the values conf/ sets.
def _components():
    from methods.base_tracking.rrt_sampling import RrtSampling
    from methods.ik.proxsuite_sqp import ProxsuiteSQP
    from methods.ik.slsqp_ik import SlsqpIK
    from methods.mpc.slq_mpc import SlqMpc
    from methods.sync.speed_scaling import SpeedScaling

    return [("method=rrt", "method", RrtSampling), ("method=mpc", "method", SlqMpc),
            ("sync=speed_scaling", "sync", SpeedScaling), ("ik=proxsuite", "ik", ProxsuiteSQP),
            ("ik=slsqp", "ik", SlsqpIK)]


@pytest.mark.parametrize(("override", "group", "cls"), _components(), ids=lambda x: x if isinstance(x, str) else "")
def test_component_keyword_defaults_equal_what_conf_sets(override, group, cls):
    """``synchronised_reference`` was False in Python and true in conf/: no such pair can drift apart again."""
    cfg = OmegaConf.to_container(compose_config([override]), resolve=True)[group]
    for name, param in inspect.signature(cls).parameters.items():
        if name in cfg and param.default is not inspect.Parameter.empty:
            expected, default = cfg[name], param.default
            if expected is None or isinstance(expected, str | bool):
                assert default == expected, f"{cls.__name__}({name}={default!r}) but conf/ sets {expected!r}"
            else:
                np.testing.assert_allclose(np.asarray(default, dtype=float), np.asarray(expected, dtype=float),
                                           err_msg=f"{cls.__name__}({name}=...) default differs from conf/")


def _every_choice():
    for group_dir in sorted(p for p in CONF_DIR.iterdir() if p.is_dir() and p.name not in ("local", "experiment")):
        for yaml_file in sorted(group_dir.glob("*.yaml")):
            yield f"{group_dir.name}={yaml_file.stem}"


@pytest.mark.parametrize("override", list(_every_choice()))
def test_every_choice_of_every_group_composes_and_parses(override):
    group, choice = override.split("=")
    overrides = [override]
    if group == "scenario" and _is_planning_problem(choice):
        overrides.append("planner=prm")
    if group == "hardware":
        overrides.append("sim=hardware")
    cfg = OmegaConf.to_container(compose_config(overrides), resolve=True)
    if group == "hardware" and choice not in ("emulated",):
        with pytest.raises(ConfigError) as err:  # a real robot needs its ports (conf/local/)
            parse_config(cfg)
        assert err.value.key.startswith("hardware.robots.robot1.") and err.value.key.endswith("port")
        return
    config = parse_config(cfg)
    if group in REGISTRIES:
        parsed = getattr(config, group)  # (name, settings), or settings that carry their name (planner)
        name, settings = parsed if isinstance(parsed, tuple) else (parsed.name, parsed)
        assert name == choice and isinstance(settings, REGISTRIES[group].choices[choice].settings)


@pytest.mark.parametrize("preset", sorted(p.stem for p in (CONF_DIR / "experiment").glob("*.yaml")))
def test_every_experiment_preset_runs_in_a_tiny_form(preset):
    """Each preset, each method it sweeps (``method`` or ``tuned`` choices; else its own), a few control steps."""
    params = OmegaConf.select(OmegaConf.load(CONF_DIR / "experiment" / f"{preset}.yaml"), "hydra.sweeper.params") or {}
    key = next((k for k in ("method", "tuned") if k in params), None)
    choices = [f"{key}={value}" for value in str(params[key]).split(",")] if key else [None]
    for choice in choices:
        overrides = [f"experiment={preset}", "max_duration_s=0.4", "log_mcap=false"]
        cfg = compose_config(overrides + ([choice] if choice else []))
        outcome = Trial(OmegaConf.to_container(cfg, resolve=True)).run()
        assert outcome.metrics["steps"] == 5 and outcome.metrics["failure"].startswith("time limit"), outcome.metrics


@pytest.mark.parametrize(
    ("overrides", "key"),
    [
        (["sim=hardware", "sim.deadline_tolerance_s=-1"], "sim.deadline_tolerance_s"),
        (["sim=hardware", "sim.max_overrun_s=0"], "sim.max_overrun_s"),
        (["sim=hardware", "sim.realtime=maybe"], "sim.realtime"),
        (["sim=hardware", "sim.frozen_encoder_steps=1"], "sim.frozen_encoder_steps"),
        (["reach_margin_m=0.5"], "reach_margin_m"),
        (["scenario.height_m=1.0"], "scenario.height_m"),
        (["method=mpc", "method.v_max_mps=0.3"], "method.v_max_mps"),
        (["method=png", "method.speed_mps=0.3"], "method.speed_mps"),
        (["sim.physics_rate_hz=240"], "sim.physics_rate_hz"),
    ],
)
def test_a_bad_value_names_its_key_from_the_root_once(overrides, key):
    with pytest.raises(ConfigError) as err:
        parse_config(OmegaConf.to_container(compose_config(overrides), resolve=True))
    assert err.value.key == key


def test_the_reach_disc_is_fitted_once_per_limits_height_and_margin():
    from bench.trial_builder import arm_model, reach
    from methods.ik.reach_disc import reach_disc

    config = parse_config(OmegaConf.to_container(compose_config(["sim=kinematic"]), resolve=True))
    disc = reach(config)
    fresh = reach_disc(arm_model(config.limits), config.height_m, config.trial.reach_margin_m)
    assert reach(config) is disc and disc.radius_m == fresh.radius_m
    assert disc.radial_interval_m == fresh.radial_interval_m
    assert np.array_equal(disc.center_base_xy, fresh.center_base_xy) and not disc.center_base_xy.flags.writeable
    other = parse_config(OmegaConf.to_container(compose_config(["sim=kinematic", "reach_margin_m=0.01"]), resolve=True))
    assert reach(other).radius_m == pytest.approx(disc.radius_m - 0.005)  # another margin: its own disc
    for _ in range(2):  # an error is raised again, never cached
        with pytest.raises(ConfigError) as err:
            parse_config(OmegaConf.to_container(compose_config(["reach_margin_m=0.5"]), resolve=True))
        assert err.value.key == "reach_margin_m"


#: The four bugs of issue 15, each as the one line the CLI prints now.
CLI_LINES = [
    ("sim=hardware sim.deadline_tolerance_s=-1", "error: sim.deadline_tolerance_s: must be >= 0, got -1.0"),
    ("sim=hardware sim.frozen_encoder_steps=1", "error: sim.frozen_encoder_steps: must be an integer >= 2; got 1"),
    ("method=mpc method.v_max_mps=0.3", "error: method.v_max_mps: must be <= robot.max_linear_mps = 0.26, got 0.3"),
    ("reach_margin_m=0.5", "error: reach_margin_m: 0.5 m leaves no disc in the band [0.1680, 0.3730] m"),
    ("scenario.height_m=1.0", "error: scenario.height_m: no end-effector position reachable at z = 1.0 m"),
]


@pytest.mark.parametrize(("args", "line"), CLI_LINES)
def test_the_cli_prints_exactly_the_line(args, line, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "bench", *args.split(), f"hydra.run.dir={tmp_path}/run"],
                          capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [line]


def test_an_mpc_speed_limit_below_the_robots_takes_effect():
    """``method=mpc method.v_max_mps=0.01``: the MPC's commanded speed stays at or below it."""
    cfg = compose_config(["method=mpc", "sim=kinematic", "method.v_max_mps=0.01", "max_duration_s=2",
                          "log_mcap=false"])
    outcome = Trial(OmegaConf.to_container(cfg, resolve=True)).run()
    v = [abs(r.v_cmd) for rec in outcome.records[1:] for r in rec.robots]
    assert v and max(v) <= 0.01 + 1e-12 and max(v) > 0.005
