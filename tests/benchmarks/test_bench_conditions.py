"""What ``conditions=lab`` costs in wall time against ``ideal``, on the same kinematic PNG trial (target <= 10 %).

Both trials are run alternately in the same process, so load on the machine hits both alike. The
figure that matters is the wall time per control step (a lab trial also takes more steps: it
stops more often), printed as a ratio next to the ratio of whole trials, and the same two ratios
in CPU time (``time.process_time``: on a shared machine the time the process was not running is
left out). Run with ``pytest tests/benchmarks/test_bench_conditions.py --benchmark-only -s``; no
assertion on time.
"""

import statistics
import time

import pytest
from omegaconf import OmegaConf

from bench.config_check import compose_config
from bench.trial import Trial


def _trial(conditions: str) -> Trial:
    cfg = compose_config(["sim=kinematic", "log_mcap=false", "progress=false", f"conditions={conditions}"])
    return Trial(OmegaConf.to_container(cfg, resolve=True))


@pytest.mark.parametrize("conditions", ["ideal", "lab"])
def test_kinematic_trial_under_conditions(benchmark, conditions):
    outcome = benchmark.pedantic(_trial(conditions).run, rounds=3, iterations=1)
    assert outcome.metrics["reached_goal"], outcome.metrics["failure"]
    benchmark.extra_info["steps"] = outcome.metrics["steps"]


def _alternating_pairs(rounds: int) -> dict[str, float]:
    times = {(clock, kind, c): [] for clock in ("wall", "cpu") for kind in ("step", "trial") for c in ("ideal", "lab")}
    for _ in range(rounds):
        for conditions in ("ideal", "lab"):
            trial = _trial(conditions)
            tic, cpu = time.perf_counter(), time.process_time()
            outcome = trial.run()
            spent = {"wall": time.perf_counter() - tic, "cpu": time.process_time() - cpu}
            assert outcome.metrics["reached_goal"], outcome.metrics["failure"]
            for clock, value in spent.items():
                times[clock, "trial", conditions].append(value)
                times[clock, "step", conditions].append(value / outcome.metrics["steps"])

    def ratio(clock: str, kind: str) -> float:
        return statistics.median(times[clock, kind, "lab"]) / statistics.median(times[clock, kind, "ideal"])

    return {
        "per_step": ratio("wall", "step"),
        "whole_trial": ratio("wall", "trial"),
        "cpu_per_step": ratio("cpu", "step"),
        "cpu_whole_trial": ratio("cpu", "trial"),
    }


def test_lab_over_ideal_ratio(benchmark, request):
    rounds = 9 if request.config.getoption("--benchmark-only", default=False) else 1
    ratios = benchmark.pedantic(_alternating_pairs, args=(rounds,), rounds=1, iterations=1)
    benchmark.extra_info |= ratios
    print(f"\nconditions=lab / ideal, kinematic PNG trial, median of {rounds} alternating pairs: "
          f"per step {ratios['per_step']:.3f}, whole trial {ratios['whole_trial']:.3f} (wall); "
          f"per step {ratios['cpu_per_step']:.3f}, whole trial {ratios['cpu_whole_trial']:.3f} (CPU)")
    assert all(value > 0 for value in ratios.values())
