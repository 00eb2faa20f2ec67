"""A small real sweep through the CLI: one row per trial, progress lines, the end-of-sweep table."""

import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

if str(Path(__file__).parent) not in sys.path:  # the process helper sits next to this file
    sys.path.insert(0, str(Path(__file__).parent))
from worker_processes import wait_gone  # noqa: E402

pytestmark = pytest.mark.integration  # each test runs `python -m bench` in a subprocess


def test_sweep_gathers_one_row_per_trial_and_prints_a_summary(tmp_path):
    sweep = tmp_path / "sweep"
    proc = subprocess.run(
        [sys.executable, "-m", "bench", "-m", "method=png,rrt", "seed=0,1", "sim=kinematic", "log_mcap=false",
         "max_duration_s=5", f"hydra.sweep.dir={sweep}"],
        capture_output=True, text=True, timeout=300, cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr.count("[sweep] trial #") == 4
    assert proc.stderr.count("finished: failed (time limit") == 4  # the progress line says it failed
    assert "Sweep" in proc.stdout and "png" in proc.stdout and "rrt" in proc.stdout
    table = pd.read_parquet(sweep / "results.parquet")
    assert len(table) == 4 and set(table["method"]) == {"png", "rrt"} and set(table["seed"]) == {0, 1}
    # a 5 s limit cannot reach the goal: every trial is a failed result with its reason, none a crash
    assert not table["reached_goal"].any()
    assert table["failure"].str.startswith("time limit").all()
    assert "failed:" in proc.stdout
    assert table["git_commit"].notna().all()


def _launcher_sweep(tmp_path, launcher: str) -> tuple[subprocess.CompletedProcess, object]:
    """PNG and RRT in the kinematic world through Hydra launcher ``launcher``; (process, sweep dir)."""
    sweep = tmp_path / "sweep"
    proc = subprocess.run(
        [sys.executable, "-m", "bench", "-m", f"hydra/launcher={launcher}", "method=png,rrt", "sim=kinematic",
         "log_mcap=false", f"hydra.sweep.dir={sweep}"],
        capture_output=True, text=True, timeout=600, cwd=tmp_path,
    )
    return proc, sweep


def test_sweep_through_submitit_local(tmp_path):
    """The cluster launcher path (submitit; SLURM on a cluster) runs here with its local executor."""
    proc, sweep = _launcher_sweep(tmp_path, "submitit_local")
    assert proc.returncode == 0, proc.stderr
    table = pd.read_parquet(sweep / "results.parquet")
    assert sorted(table["method"]) == ["png", "rrt"] and table["reached_goal"].all()
    assert (sweep / ".submitit").is_dir()


def test_sweep_through_the_ray_launcher(tmp_path):
    """Ray (the ``cluster`` extra, not installed by CI): trials as Ray tasks on a local Ray instance."""
    import importlib.util

    import pytest

    if importlib.util.find_spec("hydra_plugins.hydra_ray_launcher") is None:
        pytest.skip("the cluster extra (hydra-ray-launcher) is not installed: pip install -e '.[cluster]'")
    proc, sweep = _launcher_sweep(tmp_path, "ray")
    assert proc.returncode == 0, proc.stderr
    assert len(pd.read_parquet(sweep / "results.parquet")) == 2


def _bench_with_a_crash(args, tmp_path, crash_seed: int):
    """``python -m bench args`` with the trial of seed ``crash_seed`` raising a bug (not a HarnessError)."""
    code = (
        "import runpy, sys\n"
        "from bench import trial\n"
        "real = trial.Trial.run\n"
        "def run(self, *a, **k):\n"
        f"    if self.settings.seed == {crash_seed}:\n"
        "        raise ZeroDivisionError('injected bug')\n"
        "    return real(self, *a, **k)\n"
        "trial.Trial.run = run\n"
        f"sys.argv = ['bench', *{list(args)!r}]\n"
        "runpy.run_module('bench', run_name='__main__')\n"
    )
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=tmp_path)


def test_a_crashed_point_is_a_row_with_its_reason(tmp_path):
    sweep = tmp_path / "sweep"
    proc = _bench_with_a_crash(["-m", "seed=0,1,2,3", "sim=kinematic", "log_mcap=false", "max_duration_s=0.5",
                                f"hydra.sweep.dir={sweep}"], tmp_path, crash_seed=2)
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr
    table = pd.read_parquet(sweep / "results.parquet")
    assert sorted(table["seed"]) == [0, 1, 2, 3]
    crashed = table.loc[table["seed"] == 2].iloc[0]
    assert crashed["failure"].startswith("crashed: ZeroDivisionError: injected bug")
    (run_dir,) = sweep.glob("2_*")
    assert "ZeroDivisionError" in (run_dir / "crash_traceback.txt").read_text()


def test_the_planned_points_are_written_and_match_the_runs(tmp_path):
    from bench.sweep_accounting import never_ran, read_sweep_points

    sweep = tmp_path / "sweep"
    proc = subprocess.run(
        [sys.executable, "-m", "bench", "-m", "method=png,rrt", "seed=0,1", "sim=kinematic", "log_mcap=false",
         "max_duration_s=0.3", f"hydra.sweep.dir={sweep}"],
        capture_output=True, text=True, timeout=300, cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    points = read_sweep_points(sweep)
    assert [p[:2] for p in points] == [["method=png", "seed=0"], ["method=png", "seed=1"],
                                       ["method=rrt", "seed=0"], ["method=rrt", "seed=1"]]
    assert never_ran(sweep) == (4, [])
    assert "never ran" not in proc.stderr


def test_the_report_counts_the_points_that_never_ran(tmp_path):
    """A sweep killed before some points started (here: their run folders removed, as if never made)."""
    import shutil

    sweep = tmp_path / "sweep"
    proc = subprocess.run(
        [sys.executable, "-m", "bench", "-m", "seed=0,1,2", "sim=kinematic", "log_mcap=false", "max_duration_s=0.3",
         f"hydra.sweep.dir={sweep}"],
        capture_output=True, text=True, timeout=300, cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    for run_dir in sweep.glob("2_*"):
        shutil.rmtree(run_dir)
    (sweep / "rows" / next(p.name for p in (sweep / "rows").glob("2_*"))).unlink()
    report = subprocess.run([sys.executable, "-m", "bench.report", str(sweep), "--formats", "png"],
                            capture_output=True, text=True, timeout=300, cwd=tmp_path)
    assert report.returncode == 0, report.stderr
    assert "bench.report: 1 of 3 planned points never ran (#2 seed=2 " in report.stderr


def test_joblib_workers_end_when_the_sweep_is_killed(tmp_path):
    """``kill -9`` of a joblib sweep: its workers stop their trials (outputs and rows written) and exit."""
    import signal
    import time

    sweep = tmp_path / "sweep"
    proc = subprocess.Popen(
        [sys.executable, "-m", "bench", "-m", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "seed=range(40)",
         "sim=kinematic", "log_mcap=false", "progress=false", f"hydra.sweep.dir={sweep}"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=tmp_path,
    )
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and not list(sweep.glob("1_*")):
        time.sleep(0.2)
    time.sleep(1.0)
    workers = [int(p) for p in subprocess.run(["pgrep", "-P", str(proc.pid), "-f", "LokyProcess"],
                                              capture_output=True, text=True).stdout.split()]
    assert workers, "no joblib worker found"
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not wait_gone(workers, timeout_s=30.0, poll_s=0.5), "joblib workers outlived the sweep"
    from bench.results_table import load_results

    table = load_results(sweep)
    started = [p for p in sweep.iterdir() if p.is_dir() and p.name[0].isdigit()]
    assert 2 <= len(started) < 40, "the kill did not land mid-sweep"  # 40 trials of ~0.1 s outlast the kill
    assert len(table) == len(started)  # every started point has a row (interrupted ones say so)


def test_every_started_trial_has_a_row_after_ctrl_c_of_a_joblib_sweep(tmp_path):
    """Ctrl-C to the whole process group (a terminal's Ctrl-C): joblib kills its workers at once."""
    import json
    import os
    import signal
    import time

    sweep = tmp_path / "sweep"
    proc = subprocess.Popen(
        [sys.executable, "-m", "bench", "-m", "hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "seed=range(6)",
         "sim=kinematic", "method=mpc", "log_mcap=false", "progress=false", f"hydra.sweep.dir={sweep}"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, cwd=tmp_path, start_new_session=True,
        env={**os.environ, "LF_SLQ_KERNEL": "python"},
    )  # SLQ MPC's Python loop: trials of seconds, so the Ctrl-C lands inside some of them
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and len(list(sweep.glob("[0-9]*_*"))) < 2:
        time.sleep(0.2)
    time.sleep(1.0)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    started = [d for d in sweep.glob("[0-9]*_*") if d.is_dir()]
    assert started
    for run_dir in started:
        metrics = json.loads((run_dir / "metrics.json").read_text())  # finished before the Ctrl-C, or stopped by it
        assert metrics["reached_goal"] or metrics["failure"].startswith(("interrupted", "time limit")), metrics
    assert len(list((sweep / "rows").glob("*.json"))) == len(started)
