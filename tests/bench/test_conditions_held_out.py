"""Scenarios and condition levels the robustness sweep never ran give figures in the committed report's range.

The range is taken from ``results/robustness/robustness.csv`` (the trials the committed report used):
for a method at ``conditions=lab`` scale 1, the max |Δl| of its trials that reached the goal, in any
world, from half the smallest to 1.5 times the largest. A held-out scenario must reach the goal and
land in it; a held-out scale between two swept ones must land between their means.
"""

import csv
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from bench.config_check import compose_config
from bench.trial import Trial

REPORT = Path(__file__).resolve().parents[2] / "results" / "robustness" / "robustness.csv"


def _committed(method: str, scale: float, world: str | None = None) -> np.ndarray:
    """Max |Δl| [m] of the committed trials of ``method`` at ``scale`` that reached the goal."""
    with REPORT.open() as f:
        rows = [r for r in csv.DictReader(f) if r["method"] == method and float(r["conditions_scale"]) == scale
                and r["reached_goal"] == "True" and (world is None or r["scenario"] == world)]
    return np.array([float(r["load_length_error_max_m"]) for r in rows])


def _band(method: str) -> tuple[float, float]:
    values = _committed(method, 1.0)
    assert values.size >= 10, f"the committed report has {values.size} {method} trials at scale 1"
    return 0.5 * float(values.min()), 1.5 * float(values.max())


def _run(*overrides: str) -> dict:
    cfg = compose_config(["experiment=robustness", *overrides])
    return Trial(OmegaConf.to_container(cfg, resolve=True)).run().metrics


def test_a_held_out_scenario_lands_in_the_committed_range():
    low, high = _band("png")
    m = _run("scenario=s_curve", "method=png", "seed=0", "conditions.scale=1")
    assert m["reached_goal"], m["failure"]
    assert low <= m["load_length_error_max_m"] <= high, (m["load_length_error_max_m"], low, high)
    assert m["rod_spring_force_max_n"] == pytest.approx(200.0 * m["load_length_error_max_m"])


@pytest.mark.slow
@pytest.mark.parametrize("method", ["png", "rrt"])
@pytest.mark.parametrize(("scenario", "planner"), [("s_curve", "none"), ("tight_turn", "none"), ("tandem", "none"),
                                                   ("corridor_bend", "prm")])
def test_held_out_scenarios_land_in_the_committed_range(scenario, planner, method):
    low, high = _band(method)
    for seed in range(3):
        m = _run(f"scenario={scenario}", f"planner={planner}", f"method={method}", f"seed={seed}")
        assert m["reached_goal"], (seed, m["failure"])
        assert low <= m["load_length_error_max_m"] <= high, (seed, m["load_length_error_max_m"], low, high)


@pytest.mark.slow
def test_a_held_out_scale_lies_between_its_swept_neighbours():
    below = _committed("png", 1.0, "paper_semicircle").mean()
    above = _committed("png", 2.0, "paper_semicircle").mean()
    held = [_run("method=png", f"seed={seed}", "conditions.scale=1.5")["load_length_error_max_m"] for seed in range(5)]
    assert below < np.mean(held) < above, (below, np.mean(held), above)
