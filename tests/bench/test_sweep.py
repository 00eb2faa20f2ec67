"""A small real sweep through the CLI: one row per trial, progress lines, the end-of-sweep table."""

import subprocess
import sys

import pandas as pd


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
