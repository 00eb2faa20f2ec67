"""What ``conditions=lab`` costs in wall time against ``ideal``, on the same kinematic PNG trial (target <= 10 %).

Three trials run alternately in the same process, so load on the machine hits them alike:

- ``ideal``: the trial as the paper runs it;
- ``zero_effect``: ``lab``'s machinery with levels that change nothing (noise, bias and loss rate of 1e-300, a
  link whose every message arrives within its period, no command latency). The wrapper, the pose
  sensors with their draws, the link and the linked controller all run, and the trial is the
  ideal one to the bit (same steps, same metrics), so its ratio to ``ideal`` is the harness's own
  overhead. The command delay line is the one part left out: one period of latency changes the trial;
- ``lab``: the full ``lab`` trial. It also does the trial's own extra work (noisy poses make the IK
  iterate more, the robots stop more often and take more steps): its per-step ratio counts that,
  the whole-trial ratio the extra steps too. Its per-step ratio without the IK solves' own time
  (their wall time, from the step records, taken out of both trials) leaves the more iterations out.

Each ratio is printed in wall time and in CPU time (``time.process_time``: on a shared machine the
time the process was not running is left out). Run with
``pytest tests/benchmarks/test_bench_conditions.py --benchmark-only -s``; no assertion on time.
"""

import math
import statistics
import time

import pytest
from omegaconf import OmegaConf

from bench.config_check import compose_config
from bench.trial import Trial

#: ``lab`` with every effect at zero (module docstring); the trial equals ``ideal``'s to the bit.
ZERO_EFFECT = [
    "conditions=lab", "conditions.pose_noise_m=1e-300", "conditions.heading_noise_deg=1e-300",
    "conditions.pose_bias_m=1e-300", "conditions.heading_bias_deg=1e-300", "conditions.command_delay_steps=0",
    "conditions.link_loss_rate=1e-300", "conditions.link_jitter_s=1e-12",
]
UNITS = ("step", "trial", "step_ex_ik")
KINDS = {"ideal": ["conditions=ideal"], "zero_effect": ZERO_EFFECT, "lab": ["conditions=lab"]}


def _trial(overrides: list[str]) -> Trial:
    cfg = compose_config(["sim=kinematic", "log_mcap=false", "progress=false", *overrides])
    return Trial(OmegaConf.to_container(cfg, resolve=True))


@pytest.mark.parametrize("kind", list(KINDS))
def test_kinematic_trial_under_conditions(benchmark, kind):
    outcome = benchmark.pedantic(_trial(KINDS[kind]).run, rounds=3, iterations=1)
    assert outcome.metrics["reached_goal"], outcome.metrics["failure"]
    benchmark.extra_info["steps"] = outcome.metrics["steps"]


def _alternating(rounds: int) -> dict[str, float]:
    times = {(clock, unit, k): [] for clock in ("wall", "cpu") for unit in UNITS for k in KINDS}
    metrics = {}
    for _ in range(rounds):
        for kind, overrides in KINDS.items():
            trial = _trial(overrides)
            tic, cpu = time.perf_counter(), time.process_time()
            outcome = trial.run()
            spent = {"wall": time.perf_counter() - tic, "cpu": time.process_time() - cpu}
            assert outcome.metrics["reached_goal"], outcome.metrics["failure"]
            metrics[kind] = outcome.metrics
            ik_s = math.fsum(t for r in outcome.records for t in (r.ik_time_leader_s, r.ik_time_follower_s) if t == t)
            for clock, value in spent.items():
                times[clock, "trial", kind].append(value)
                times[clock, "step", kind].append(value / outcome.metrics["steps"])
                times[clock, "step_ex_ik", kind].append((value - ik_s) / outcome.metrics["steps"])
    ideal, zero = metrics["ideal"], metrics["zero_effect"]
    same = [k for k in ideal if not k.endswith("_s") or k == "load_length_error_max_m"]
    assert {k: zero[k] for k in same} == {k: ideal[k] for k in same}, "the zero-effect trial is not the ideal one"

    def ratio(clock: str, unit: str, kind: str) -> float:
        return statistics.median(times[clock, unit, kind]) / statistics.median(times[clock, unit, "ideal"])

    return {
        f"{kind}_{clock}_{unit}": ratio(clock, unit, kind)
        for kind in ("zero_effect", "lab") for clock in ("wall", "cpu") for unit in UNITS
    } | {f"{kind}_steps": metrics[kind]["steps"] for kind in KINDS}


def test_lab_over_ideal_ratio(benchmark, request):
    rounds = 15 if request.config.getoption("--benchmark-only", default=False) else 1
    ratios = benchmark.pedantic(_alternating, args=(rounds,), rounds=1, iterations=1)
    benchmark.extra_info |= ratios
    print(f"\nkinematic PNG trial, over ideal, median of {rounds} alternating rounds "
          f"(steps: ideal {ratios['ideal_steps']}, lab {ratios['lab_steps']}):")
    for kind, label in (("zero_effect", "harness overhead (lab machinery, zero effect)"), ("lab", "conditions=lab")):
        r = {key.removeprefix(f"{kind}_"): value for key, value in ratios.items()}
        print(f"  {label}: per step {r['wall_step']:.3f}, whole trial {r['wall_trial']:.3f} (wall); "
              f"per step {r['cpu_step']:.3f}, whole trial {r['cpu_trial']:.3f} (CPU); "
              f"per step without the IK solves {r['wall_step_ex_ik']:.3f} (wall)")
    assert all(value > 0 for value in ratios.values())
