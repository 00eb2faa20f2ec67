"""Whole kinematic trials of the paper scenario, one per method (target: PNG <= 1 s wall)."""

import pytest
from omegaconf import OmegaConf

from bench.config_check import compose_config
from bench.trial import Trial


def _trial(*overrides: str) -> Trial:
    cfg = compose_config(["sim=kinematic", "log_mcap=false", *overrides])
    return Trial(OmegaConf.to_container(cfg, resolve=True))


@pytest.mark.parametrize(
    "overrides",
    [("method=png",), ("method=png", "ik=slsqp"), ("method=rrt",), ("method=png", "sync=speed_scaling")],
    ids=lambda o: "+".join(x.split("=")[1] for x in o),
)
def test_whole_kinematic_trial(benchmark, overrides):
    trial = _trial(*overrides)
    outcome = benchmark.pedantic(trial.run, rounds=3, iterations=1)
    assert outcome.metrics["reached_goal"], outcome.metrics["failure"]
    benchmark.extra_info["load_length_error_max_m"] = outcome.metrics["load_length_error_max_m"]
    benchmark.extra_info["steps"] = outcome.metrics["steps"]


def test_whole_kinematic_trial_mpc(benchmark):
    trial = _trial("method=mpc")
    outcome = benchmark.pedantic(trial.run, rounds=1, iterations=1)
    assert outcome.metrics["reached_goal"], outcome.metrics["failure"]
    benchmark.extra_info["load_length_error_max_m"] = outcome.metrics["load_length_error_max_m"]
    m = outcome.metrics
    # r(t) lies on T_a, so the distance to T_a (tracking error) cannot exceed the distance to r(t);
    # the two references are a rod's length apart, so |l - l0| <= the two reference errors together
    for robot in ("robot1", "robot2"):
        assert 0.0 < m[f"tracking_error_{robot}_rms_m"] <= m[f"reference_error_{robot}_rms_m"]
    assert m["load_length_error_max_m"] <= m["reference_error_robot1_max_m"] + m["reference_error_robot2_max_m"]
