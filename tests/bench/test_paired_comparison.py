"""The paired comparison over seeds: pairing, the statistics themselves, and how the report shows them."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from bench.report import build_report
from bench.report.__main__ import main as report_main
from bench.report.paired_comparison import compare_paired, holm_adjust, smallest_p, to_latex, to_markdown


def _table(rows):
    base = {"failure": None, "reached_goal": True, "load_length_error_rms_m": 1e-3, "duration_s": 40.0}
    return pd.DataFrame([{**base, **r} for r in rows])


def _random_sweep(n=10, shift=0.0004):
    """png deterministic, rrt random and worse by ``shift`` m RMS load-length error on average."""
    rng = np.random.default_rng(3)
    rows = []
    for seed in range(n):
        rows.append({"method": "png", "seed": seed, "load_length_error_rms_m": 1e-3})
        rows.append({"method": "rrt", "seed": seed, "load_length_error_rms_m": 1e-3 + shift + rng.normal(0, 1e-4)})
        rows.append({"method": "mpc", "seed": seed, "load_length_error_rms_m": 3e-3})
    return _table(rows)


def test_differences_interval_and_test_are_the_textbook_ones():
    table = _random_sweep()
    out = compare_paired(table, ["method"], "png", resamples=4000, seed=1)
    rrt = out[(out["method"] == "rrt") & (out["column"] == "load_length_error_rms_m")].iloc[0]
    d = 1e3 * (table[table.method == "rrt"]["load_length_error_rms_m"].to_numpy() - 1e-3)  # in mm
    assert rrt["pairs"] == 10
    assert rrt["mean_diff"] == pytest.approx(d.mean())
    assert rrt["ci_low"] < d.mean() < rrt["ci_high"]
    # the bootstrap interval is about the t interval for this well-behaved sample
    half = stats.t.ppf(0.975, 9) * d.std(ddof=1) / math.sqrt(10)
    assert rrt["ci_high"] - rrt["ci_low"] == pytest.approx(2 * half, rel=0.3)
    assert rrt["p_value"] == pytest.approx(stats.wilcoxon(d).pvalue)
    assert not rrt["exact"]
    # both deterministic: the difference is exact and there is nothing to test
    mpc = out[(out["method"] == "mpc") & (out["column"] == "load_length_error_rms_m")].iloc[0]
    assert mpc["exact"] and mpc["mean_diff"] == pytest.approx(2.0) and math.isnan(mpc["p_value"])
    assert math.isnan(mpc["p_holm"])
    # the reference is not compared with itself
    assert set(out["method"]) == {"rrt", "mpc"}


def test_only_seeds_both_methods_finished_are_paired():
    table = _random_sweep()
    table.loc[(table.method == "rrt") & (table.seed == 2), "failure"] = "time limit"
    table.loc[(table.method == "png") & (table.seed == 5), "reached_goal"] = False
    table = table[~((table.method == "png") & (table.seed == 7))]  # never ran
    out = compare_paired(table, ["method"], "png")
    assert set(out[out.method == "rrt"]["pairs"]) == {7}


def test_groups_are_paired_within_the_same_other_choices():
    rows = []
    for sync, offset in (("stop_and_sync", 0.0), ("speed_scaling", 0.01)):
        for seed in range(4):
            rows.append({"method": "png", "sync": sync, "seed": seed, "duration_s": 40.0 + offset})
            rows.append({"method": "rrt", "sync": sync, "seed": seed, "duration_s": 42.0 + offset + 0.1 * seed})
    out = compare_paired(_table(rows), ["method", "sync"], "png")
    durations = out[out.column == "duration_s"].set_index("sync")["mean_diff"]
    # without the pairing by sync, speed_scaling's rrt would be compared with both png rows
    assert durations["stop_and_sync"] == pytest.approx(2.15)
    assert durations["speed_scaling"] == pytest.approx(2.15)


def test_equal_methods_are_not_significant():
    rows = [{"method": m, "seed": s, "load_length_error_rms_m": v}
            for s, v in enumerate(np.random.default_rng(0).uniform(1e-3, 2e-3, 12)) for m in ("png", "rrt")]
    out = compare_paired(_table(rows), ["method"], "png")
    row = out[out.column == "load_length_error_rms_m"].iloc[0]
    assert row["mean_diff"] == 0.0 and row["p_value"] == 1.0 and row["ci_low"] == row["ci_high"] == 0.0


def test_holm_is_step_down_and_monotone():
    p = np.array([0.01, 0.04, math.nan, 0.03, 0.2])
    # sorted 0.01, 0.03, 0.04, 0.2 with m = 4: 0.04, 0.09, 0.09 (monotone), 0.2
    np.testing.assert_allclose(holm_adjust(p), [0.04, 0.09, math.nan, 0.09, 0.2])
    assert holm_adjust(np.array([0.5, 0.6]))[1] == 1.0  # capped at 1


def test_tables_render_exact_rows_without_a_test():
    out = compare_paired(_random_sweep(), ["method"], "png")
    md = to_markdown(out, ["method"], "png")
    assert "| RRT sampling | RMS Δl [mm] | 10 |" in md
    assert "| SLQ MPC | RMS Δl [mm] | 10 | +2.00 | exact | – | – |" in md
    tex = to_latex(out, ["method"], "png")
    assert tex.count(r"\toprule") == tex.count(r"\bottomrule") == 1 and tex.count("{") == tex.count("}")
    assert r"RMS $\Delta l$ [mm]" in tex and "exact & -- & --" in tex


def test_the_report_shows_the_comparison_and_refuses_an_unknown_reference(tmp_path, capsys):
    table = _random_sweep()
    path = tmp_path / "results.parquet"
    table.to_parquet(path)
    report = build_report(path, formats=())
    md = (tmp_path / "report" / "results.md").read_text()
    assert report.reference == "png" and "## Paired comparison with PNG" in md
    assert (tmp_path / "report" / "comparison.tex").exists()
    assert report_main([str(path), "--reference", "mpc", "--formats", ""]) == 0
    assert "## Paired comparison with SLQ MPC" in (tmp_path / "report" / "results.md").read_text()
    capsys.readouterr()
    assert report_main([str(path), "--reference", "slq", "--out", str(tmp_path / "bad")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no trial of method 'slq'" in err[0] and "png, rrt, mpc" in err[0]
    assert not (tmp_path / "bad").exists()  # nothing written for a bad option


def test_one_pair_is_not_called_exact_and_round_off_is_no_difference():
    rows = [{"method": "png", "seed": s, "load_length_error_rms_m": 1e-3} for s in range(3)]
    rows += [{"method": "rrt", "seed": 0, "load_length_error_rms_m": 2e-3},
             {"method": "rrt", "seed": 1, "failure": "time limit"}, {"method": "rrt", "seed": 2, "failure": "x"}]
    one = compare_paired(_table(rows), ["method"], "png")
    row = one[one.column == "load_length_error_rms_m"].iloc[0]
    assert row["pairs"] == 1 and not row["exact"] and math.isnan(row["ci_low"]) and math.isnan(row["p_value"])
    # values spread by 1e-13 mm (round-off of ideal-world runs) are one value, their difference exact zero
    tiny = [{"method": m, "seed": s, "load_length_error_rms_m": 1e-16 * (s + 1) * (m == "rrt")}
            for s in range(8) for m in ("png", "rrt")]
    row = compare_paired(_table(tiny), ["method"], "png").query("column == 'load_length_error_rms_m'").iloc[0]
    assert row["mean_diff"] == 0.0 and row["exact"] and math.isnan(row["p_value"])
    # a real spread with differences at round-off: tested, and no difference
    mixed = [{"method": m, "seed": s, "load_length_error_rms_m": 1e-3 * (s + 1) + 1e-16 * (m == "rrt")}
             for s in range(8) for m in ("png", "rrt")]
    row = compare_paired(_table(mixed), ["method"], "png").query("column == 'load_length_error_rms_m'").iloc[0]
    assert row["mean_diff"] == 0.0 and not row["exact"] and row["p_value"] == 1.0


def test_a_repeated_seed_keeps_its_last_trial_and_unrecorded_choices_form_one_group():
    rows = [{"method": m, "seed": s, "duration_s": 40.0 + (m == "rrt")} for s in range(4) for m in ("png", "rrt")]
    rows.append({"method": "rrt", "seed": 0, "duration_s": 45.0})  # a re-run of seed 0, appended last
    table = _table(rows).assign(gamma=float("nan"))  # a choice no trial recorded
    out = compare_paired(table, ["method", "gamma"], "png")
    durations = out[out.column == "duration_s"]
    assert len(durations) == 1  # one rrt group, not one per NaN row
    row = durations.iloc[0]
    assert row["pairs"] == 4 and row["mean_diff"] == pytest.approx((5.0 + 1.0 + 1.0 + 1.0) / 4)


def test_a_report_without_a_comparison_removes_an_old_comparison_tex(tmp_path):
    both = tmp_path / "both.parquet"
    _random_sweep().to_parquet(both)
    out = tmp_path / "report"
    build_report(both, out_dir=out, formats=())
    assert (out / "comparison.tex").exists()
    alone = tmp_path / "alone.parquet"
    _random_sweep().query("method == 'png'").to_parquet(alone)
    build_report(alone, out_dir=out, formats=())
    assert not (out / "comparison.tex").exists() and "Paired comparison" not in (out / "results.md").read_text()


def test_the_smallest_attainable_p_is_stated_for_few_seeds(tmp_path):
    assert smallest_p(3) == 0.25 and smallest_p(10) == pytest.approx(0.00195, rel=1e-2)
    # it is what the test gives when every difference has the same sign
    assert stats.wilcoxon([0.1, 0.2, 0.3]).pvalue == pytest.approx(smallest_p(3))
    path = tmp_path / "results.parquet"
    _random_sweep(n=3).to_parquet(path)
    build_report(path, formats=())
    assert "With 3 pairs no p can be below 0.25." in (tmp_path / "report" / "results.md").read_text()
