"""What ``conditions=lab`` costs in wall time against ``ideal``, on the same kinematic PNG trial (target <= 10 %).

The three alternating trials (``ideal``, ``zero_effect``: the harness's own overhead, ``lab``) are
`bench.conditions_cost`'s. Run with ``pytest tests/benchmarks/test_bench_conditions.py --benchmark-only -s``;
no assertion on time.
"""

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
