"""Trials under the ``conditions``: ideal reproduces the paper's figures, lab spreads, the link holds."""

import csv
import math
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

from bench.config_check import compose_config
from bench.trial import Trial

PAPER = Path(__file__).resolve().parents[2] / "results" / "paper" / "kinematic" / "results.csv"
#: Metrics that measure the machine, not the trial.
TIMING = ("time", "wall", "control")


def _cfg(*overrides):
    return OmegaConf.to_container(
        compose_config(["sim=kinematic", "log_mcap=false", "progress=false", *overrides]), resolve=True
    )


def _run(*overrides, sinks=()):
    return Trial(_cfg(*overrides)).run(sinks=sinks)


def _untimed(metrics):
    return {k: v for k, v in metrics.items() if not any(word in k for word in TIMING)}


def _paper_row(method, seed):
    with PAPER.open() as f:
        return next(r for r in csv.DictReader(f) if r["method"] == method and int(r["seed"]) == seed)


@pytest.mark.parametrize(("method", "seed"), [("png", 0), ("rrt", 3)])
def test_ideal_reproduces_the_committed_paper_figures_exactly(method, seed):
    metrics = _run(f"method={method}", f"seed={seed}", "conditions=ideal").metrics
    row = _paper_row(method, seed)
    for key in ("load_length_error_max_m", "load_length_error_rms_m", "tracking_error_leader_rms_m",
                "tracking_error_follower_rms_m", "duration_s", "stop_events", "steps"):
        assert float(row[key]) == metrics[key], key
    assert not any(k.startswith(("link_", "believed_")) for k in metrics)  # nothing of the conditions is added
    # the rod force model: the load path's 200 N/m spring on the ideal world's round-off
    assert metrics["rod_spring_stiffness_npm"] == 200.0
    assert metrics["rod_spring_force_max_n"] == pytest.approx(200.0 * metrics["load_length_error_max_m"], rel=1e-12)
    assert metrics["rod_spring_force_max_n"] < 1e-9


def test_lab_at_scale_zero_is_the_ideal_trial():
    ideal = _untimed(_run("conditions=ideal", "method=rrt").metrics)
    zero = _untimed(_run("conditions=lab", "conditions.scale=0", "method=rrt").metrics)
    assert zero == ideal


def test_command_delay_is_compensated_by_the_controllers_prediction():
    m = _run("conditions.command_delay_steps=2").metrics
    assert m["reached_goal"] and m["command_delay_steps"] == 2
    assert m["load_length_error_max_m"] < 1e-9  # known latency, exact kinematics: nothing lost


def test_lab_png_spreads_over_seeds_and_the_rod_feels_the_true_error():
    runs = [_run("conditions=lab", f"seed={s}").metrics for s in range(10)]
    assert all(m["reached_goal"] for m in runs)
    errors = np.array([m["load_length_error_max_m"] for m in runs])
    assert errors.std() > 1e-4  # a spread, not the ideal world's "± 0"
    assert all(m["believed_load_length_error_max_m"] > 0 and m["pose_error_max_m"] > 0 for m in runs)
    assert len({m["link_messages_lost"] for m in runs}) > 1
    # the rod force follows the true error, seed by seed: k * max |Δl| (about 1 N at 5 mm)
    forces = np.array([m["rod_spring_force_max_n"] for m in runs])
    assert np.allclose(forces, 200.0 * errors, rtol=1e-12, atol=0.0) and forces.min() > 0.2


def _sensing_errors(outcome, steps):
    return np.array([[r.robots[a].pose.x - r.robots[a].pose_true.x for a in range(2)] for r in outcome.records[:steps]])


def test_two_methods_at_the_same_seed_meet_the_same_realisation():
    png, rrt = _run("conditions=lab", "seed=4"), _run("conditions=lab", "seed=4", "method=rrt")
    other = _run("conditions=lab", "seed=5")
    # the localisation error drawn at each period is the same for both methods (they drive differently)
    assert np.allclose(_sensing_errors(png, 300), _sensing_errors(rrt, 300), atol=1e-12)
    assert not np.allclose(_sensing_errors(png, 300), _sensing_errors(other, 300), atol=1e-6)


class _Events:
    def __init__(self):
        self.events = []

    def start(self, config, trajectories):
        pass

    def step(self, record):
        pass

    def event(self, time_s, level, message):
        self.events.append((time_s, level, message))

    def finish(self, metrics):
        pass


@pytest.mark.parametrize("conditions", ["ideal", "lab"])
def test_a_one_second_outage_holds_both_robots_and_keeps_the_rod(conditions):
    abort = 0.01
    sink = _Events()
    out = _run(f"conditions={conditions}", "conditions.link_outage_start_s=15", "conditions.link_outage_s=1.0",
               f"abort_load_length_error_m={abort}", sinks=[sink])
    m = out.metrics
    assert m["reached_goal"], m["failure"]
    assert m["load_length_error_max_m"] < abort
    assert m["link_hold_events"] >= 1 and 0.6 <= m["link_longest_hold_s"] <= 1.0
    assert m["link_max_age_s"] >= 0.9
    holds = [e for e in sink.events if "holds" in e[2]]
    assert holds and 15.0 <= holds[0][0] <= 15.5, sink.events  # logged, not silent
    assert any("again" in e[2] and e[0] > holds[0][0] for e in sink.events)
    # while the link is down both bases stand
    during = [r for r in out.records if 15.5 <= r.time_s <= 15.9]
    assert during and all(rec.robots[a].v_cmd == 0.0 for rec in during for a in range(2))


def test_a_link_that_stays_down_fails_the_trial_with_its_reason():
    m = _run("conditions.link_outage_start_s=5", "conditions.link_outage_s=100", "conditions.link_abort_s=3").metrics
    assert not m["reached_goal"]
    assert m["failure"].startswith("link: ") and "3 s" in m["failure"]
    assert math.isclose(m["duration_s"], 5 + 0.24 + 3, abs_tol=0.3)
