import json
import shutil
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from bench.results_table import (
    ResultsError,
    append_trial_row,
    gather_results,
    load_results,
)
from bench.run_dir_row import trial_row_from_run_dir

if str(Path(__file__).parent) not in sys.path:  # the synthetic-trial helper sits next to this file
    sys.path.insert(0, str(Path(__file__).parent))
from synthetic_trials import write_run, write_sweep  # noqa: E402


def _row(sweep: Path, worker: int, k: int) -> dict:
    run_dir = sweep / f"{worker * 100 + k}"
    return {
        "method": ("png", "rrt", "mpc")[k % 3],
        "sim": "kinematic",
        "seed": k,
        "git_commit": "abc",
        "run_dir": str(run_dir),
        "reached_goal": k % 4 != 0,
        "failure": None if k % 4 else "time limit 60 s reached",
        "load_length_error_max_m": 0.001 * (worker + k),
        "stop_events": k,
    }


APPENDER = """
import sys
from pathlib import Path
from bench.results_table import append_trial_row
sweep, worker = Path(sys.argv[1]), int(sys.argv[2])
for k in range(6):
    run_dir = str(sweep / f"{worker * 100 + k}")
    append_trial_row(sweep, {"method": ("png", "rrt", "mpc")[k % 3], "seed": k, "run_dir": run_dir,
                             "reached_goal": True, "failure": None, "load_length_error_max_m": 0.001 * (worker + k)})
"""


def test_parallel_appends_from_many_processes_lose_no_row(tmp_path):
    sweep = tmp_path / "multirun"
    workers = [subprocess.Popen([sys.executable, "-c", APPENDER, str(sweep), str(w)]) for w in range(6)]
    for p in workers:
        assert p.wait(timeout=120) == 0
    table = load_results(sweep)
    assert len(table) == 36
    assert len(pd.read_parquet(sweep / "results.parquet")) == 36  # the last gather saw every row
    assert len(pd.read_csv(sweep / "results.csv")) == 36
    assert not list(sweep.rglob("*.tmp"))
    assert set(table["run_subdir"]) == {str(w * 100 + k) for w in range(6) for k in range(6)}


def test_failed_trials_keep_their_reason_and_column_types_survive_parquet(tmp_path):
    sweep = tmp_path / "s"
    for k in range(4):
        append_trial_row(sweep, _row(sweep, 0, k))
    append_trial_row(sweep, {"method": "png", "seed": 9, "run_dir": str(sweep / "9"), "reached_goal": False,
                             "failure": "ik infeasible", "load_length_error_max_m": float("nan"),
                             "note": {"nested": 1}})
    table = pd.read_parquet(sweep / "results.parquet")
    assert pd.api.types.is_bool_dtype(table["reached_goal"])
    assert table["load_length_error_max_m"].dtype.kind == "f"
    failed = table[table["failure"].notna()]
    assert sorted(failed["failure"]) == ["ik infeasible", "time limit 60 s reached"]
    assert pd.isna(table.loc[table["seed"] == 9, "load_length_error_max_m"]).all()
    assert json.loads(table.loc[table["seed"] == 9, "note"].iloc[0]) == {"nested": 1}
    assert list(table.columns[:3]) == ["method", "sim", "seed"]


def test_appending_the_same_run_again_replaces_its_row(tmp_path):
    sweep = tmp_path / "s"
    row = _row(sweep, 0, 1)
    append_trial_row(sweep, row)
    append_trial_row(sweep, {**row, "stop_events": 42})
    table = load_results(sweep)
    assert len(table) == 1 and table["stop_events"].iloc[0] == 42


def test_rows_of_a_real_sweep_match_each_runs_metrics(tmp_path):
    sweep = tmp_path / "multirun"
    rows = write_sweep(sweep, methods=("png", "mpc"), seeds=(0,), failing=(("mpc", 0),))
    table = load_results(sweep)
    assert len(table) == 2
    for row in rows:
        got = table[table["method"] == row["method"]].iloc[0]
        metrics = json.loads((Path(row["run_dir"]) / "metrics.json").read_text())
        assert got["load_length_error_rms_m"] == pytest.approx(metrics["load_length_error_rms_m"])
        assert got["sync"] == "stop_and_sync"
    assert table.loc[table["method"] == "mpc", "failure"].iloc[0].startswith("time limit")


def test_a_multirun_without_rows_is_read_from_its_run_dirs_and_an_incomplete_run_is_a_failure(tmp_path):
    sweep = tmp_path / "multirun"
    write_run(sweep / "0", "png", 0)
    write_run(sweep / "1", "rrt", 0)
    write_run(sweep / "2", "mpc", 0)
    (sweep / "2" / "metrics.json").unlink()  # as if the process had been killed mid-trial
    table = load_results(sweep)
    assert list(table["method"]) == ["png", "rrt", "mpc"]
    assert list(table["seed"]) == [0, 0, 0]
    incomplete = table.iloc[2]
    assert not incomplete["reached_goal"] and incomplete["failure"].startswith("incomplete")
    single = load_results(sweep / "0")
    assert len(single) == 1 and single["method"].iloc[0] == "png"
    row = trial_row_from_run_dir(sweep / "1")
    assert row["method"] == "rrt" and row["reached_goal"] is True


def test_a_killed_trial_without_row_joins_the_rows_of_its_sweep(tmp_path):
    sweep = tmp_path / "multirun"
    write_sweep(sweep, methods=("png",), seeds=(0, 1))
    shutil.copytree(sweep / "1" / ".hydra", sweep / "2" / ".hydra")  # a third run that never finished
    table = load_results(sweep)
    assert len(table) == 3
    assert table["failure"].notna().sum() == 1


def test_corrupt_files_raise_results_error_naming_the_file(tmp_path):
    sweep = tmp_path / "s"
    append_trial_row(sweep, _row(sweep, 0, 1))
    (sweep / "rows" / "broken.json").write_text('{"method": "png", "se')
    with pytest.raises(ResultsError, match="broken.json"):
        load_results(sweep)
    with pytest.raises(ResultsError, match="broken.json"):
        gather_results(sweep)
    table_dir = tmp_path / "table"
    table_dir.mkdir()
    data = (sweep / "results.parquet").read_bytes()
    (table_dir / "results.parquet").write_bytes(data[: len(data) // 2])
    with pytest.raises(ResultsError, match="results.parquet"):
        load_results(table_dir)
    run = tmp_path / "run"
    run.mkdir()
    (run / "metrics.json").write_text('{"reached_goal": tr')
    with pytest.raises(ResultsError, match="metrics.json"):
        load_results(run)
    with pytest.raises(ResultsError, match="not a directory"):
        load_results(tmp_path / "nowhere")


def test_an_empty_directory_has_no_rows(tmp_path):
    assert load_results(tmp_path).empty
