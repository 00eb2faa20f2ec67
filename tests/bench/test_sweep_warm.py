"""Sweeps through the warm launcher (``hydra/launcher=warm``): the basic launcher's rows, and stops."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from bench.results_table import load_results
from bench.sweep_benchmark import compare_tables

if str(Path(__file__).parent) not in sys.path:  # the process helper sits next to this file
    sys.path.insert(0, str(Path(__file__).parent))
from worker_processes import wait_gone  # noqa: E402

pytestmark = pytest.mark.integration  # each test runs `python -m bench -m` in a subprocess

WARM = ["hydra/launcher=warm", "hydra.launcher.n_jobs=2"]


def _sweep(tmp_path, name, *args):
    sweep = tmp_path / name
    proc = subprocess.run([sys.executable, "-m", "bench", "-m", *args, "log_mcap=false", "progress=false",
                           f"hydra.sweep.dir={sweep}"], capture_output=True, text=True, timeout=600, cwd=tmp_path)
    return proc, sweep


def test_the_warm_launcher_gives_the_basic_launchers_rows(tmp_path):
    """RRT-sampling's metrics differ seed by seed: each seed's row must be the basic launcher's."""
    point = ["sim=kinematic", "method=rrt", "seed=0,1,2", "max_duration_s=8"]
    warm, warm_dir = _sweep(tmp_path, "warm", *WARM, *point)
    basic, basic_dir = _sweep(tmp_path, "basic", *point)
    assert warm.returncode == 0 and basic.returncode == 0, warm.stderr + basic.stderr
    assert "Traceback" not in warm.stderr
    assert warm.stderr.count("[sweep] trial #") == 3 and "Sweep" in warm.stdout
    a, b = load_results(warm_dir), load_results(basic_dir)
    assert len(a) == 3 and compare_tables(a, b) == []
    assert a["tracking_error_follower_rms_m"].nunique() == 3  # the seeds really differ
    for run_dir in warm_dir.glob("[0-9]*_*"):
        assert {"config.yaml", "hydra.yaml", "overrides.yaml"} <= {p.name for p in (run_dir / ".hydra").iterdir()}
    assert json.loads((warm_dir / "sweep_points.json").read_text())["planned"] == 3


def test_batches_after_the_workers_fork_run_their_own_configs(tmp_path):
    """``max_batch_size=1``: a worker forked in the first batch composes every later job's own overrides."""
    proc, sweep = _sweep(tmp_path, "sweep", *WARM, "hydra.sweeper.max_batch_size=1", "sim=kinematic",
                         "method=rrt", "seed=0,1,2", "max_duration_s=8")
    assert proc.returncode == 0, proc.stderr
    table = load_results(sweep)
    assert sorted(table["seed"]) == [0, 1, 2]
    assert table["tracking_error_follower_rms_m"].nunique() == 3  # each job ran its own seed
    runs = sorted(sweep.glob("[0-9]*_*"))
    assert len(runs) == 3
    for run_dir in runs:
        overrides = yaml.safe_load((run_dir / ".hydra" / "overrides.yaml").read_text())
        config = yaml.safe_load((run_dir / ".hydra" / "config.yaml").read_text())
        assert f"seed={config['seed']}" in overrides, (run_dir.name, overrides, config["seed"])


def test_a_failed_trial_in_a_worker_is_a_row_and_the_sweep_goes_on(tmp_path):
    proc, sweep = _sweep(tmp_path, "sweep", *WARM, "sim=kinematic", "seed=0,1,2", "max_duration_s=0.5,200")
    assert proc.returncode == 0, proc.stderr
    table = load_results(sweep)
    assert len(table) == 6
    assert (table["failure"].dropna().str.startswith("time limit")).sum() == 3 and table["reached_goal"].sum() == 3


def _start_mpc_sweep(tmp_path, settle_s=1.0):
    sweep = tmp_path / "sweep"
    proc = subprocess.Popen(
        [sys.executable, "-m", "bench", "-m", *WARM, "seed=range(6)", "sim=kinematic", "method=mpc",
         "log_mcap=false", "progress=false", f"hydra.sweep.dir={sweep}"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, cwd=tmp_path, start_new_session=True,
        env={**os.environ, "LF_SLQ_KERNEL": "python"},
    )  # SLQ MPC's Python loop: trials of seconds (the compiled kernel's take 0.5 s), so the stop lands inside some
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and len(list(sweep.glob("[0-9]*_*"))) < 2:
        time.sleep(0.2)
    time.sleep(settle_s)
    workers = [int(p) for p in subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True,
                                              text=True).stdout.split()]
    assert len(workers) == 2, "two warm workers expected"
    return proc, sweep, workers


def _assert_every_started_trial_recorded(sweep):
    started = [d for d in sweep.glob("[0-9]*_*") if d.is_dir()]
    assert started
    for run_dir in started:
        metrics = json.loads((run_dir / "metrics.json").read_text())  # finished before the stop, or stopped by it
        assert metrics["reached_goal"] or metrics["failure"].startswith(("interrupted", "time limit")), metrics
    assert len(list((sweep / "rows").glob("*.json"))) == len(started)


@pytest.mark.parametrize(("signum", "status", "group"), [
    (signal.SIGTERM, 143, False),  # a scheduler stops the sweep's process only
    (signal.SIGINT, 130, True),    # a terminal's Ctrl-C reaches the whole process group
])
def test_a_stop_of_the_sweep_stops_its_workers_and_every_started_trial_has_a_row(tmp_path, signum, status, group):
    proc, sweep, workers = _start_mpc_sweep(tmp_path)
    if group:
        os.killpg(proc.pid, signum)
    else:
        proc.send_signal(signum)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == status, err
    assert "Traceback" not in err
    assert not wait_gone(workers, 5.0), "warm workers outlived the sweep"
    _assert_every_started_trial_recorded(sweep)


def test_warm_workers_end_when_the_sweep_is_killed(tmp_path):
    """``kill -9`` of the sweep: its workers stop their trials (outputs and rows written) and exit."""
    proc, sweep, workers = _start_mpc_sweep(tmp_path, settle_s=3.0)  # the trials are in their loops
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert not wait_gone(workers), "warm workers outlived the sweep"
    started = [d for d in sweep.glob("[0-9]*_*") if d.is_dir()]
    assert all((d / "metrics.json").is_file() for d in started), [sorted(p.name for p in d.iterdir()) for d in started]
