"""What ``conditions=lab`` costs in wall time against ``ideal``, on the same kinematic PNG trial.

The three alternating trials (``ideal``, ``zero_effect``: the harness's own overhead, ``lab``) are
`bench.conditions_cost`'s. The target (issue #17) is the harness's overhead per step <= 1.10; ``lab``'s
per-step and whole-trial ratios are printed beside it (its extra steps are the trial's own behaviour).
Run with ``pytest tests/benchmarks/test_bench_conditions.py --benchmark-only -s``; no assertion on time.
"""

import os

import pytest

from bench.conditions_cost import KINDS, alternating, conditions_trial


@pytest.mark.parametrize("kind", list(KINDS))
def test_kinematic_trial_under_conditions(benchmark, kind):
    outcome = benchmark.pedantic(conditions_trial(KINDS[kind]).run, rounds=3, iterations=1)
    assert outcome.metrics["reached_goal"], outcome.metrics["failure"]
    benchmark.extra_info["steps"] = outcome.metrics["steps"]


def _alternating(rounds: int) -> dict[str, float]:
    ratios, metrics = alternating(rounds)
    for kind, m in metrics.items():
        assert m["reached_goal"], (kind, m["failure"])
    ideal, zero = metrics["ideal"], metrics["zero_effect"]
    same = [k for k in ideal if not k.endswith("_s") or k == "load_length_error_max_m"]
    assert {k: zero[k] for k in same} == {k: ideal[k] for k in same}, "the zero-effect trial is not the ideal one"
    return ratios


def test_lab_over_ideal_ratio(benchmark, request):
    rounds = 15 if request.config.getoption("--benchmark-only", default=False) else 1
    load = os.getloadavg()[0]
    ratios = benchmark.pedantic(_alternating, args=(rounds,), rounds=1, iterations=1)
    benchmark.extra_info |= ratios
    r = ratios
    ideal_steps, lab_steps = r["ideal_steps"], r["lab_steps"]
    print(f"\nkinematic PNG trial, medians of {rounds} alternating rounds, load average {load:.2f} at the start, "
          f"{os.getloadavg()[0]:.2f} at the end")
    print(f"  ideal: {ideal_steps} steps, {r['ideal_wall_step_us']:.1f} us a step (wall)")
    print(f"  harness overhead (lab's machinery, every effect at zero: the ideal trial to the bit): "
          f"{r['zero_effect_wall_step']:.3f}x per step (wall; target <= 1.10), {r['zero_effect_cpu_step']:.3f}x (CPU)")
    print(f"  conditions=lab: {lab_steps} steps ({100 * (lab_steps / ideal_steps - 1):+.1f} %, the trial's own steps: "
          f"README, Real-world conditions), per step {r['lab_wall_step']:.3f}x, whole trial {r['lab_wall_trial']:.3f}x "
          f"(wall); per step {r['lab_cpu_step']:.3f}x, whole trial {r['lab_cpu_trial']:.3f}x (CPU); per step without "
          f"the IK solves {r['lab_wall_step_ex_ik']:.3f}x (wall)")
    assert all(value > 0 for value in ratios.values())
