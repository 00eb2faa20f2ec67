"""Ctrl-C and SIGTERM through the CLI: one line, exit 130 / 143, outputs written, however the CLI was launched."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.integration

#: A sweep whose pre-check composes 600 points: about 11 s at load 2 (200 took 4 s) before any trial starts.
LONG_PRE_CHECK = ["-m", "seed=range(300)", "method=png,rrt", "sim=kinematic"]


def _ignoring_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # what nohup / `&` in a script leave to the child


def _start(args, tmp_path, *, sigint_ignored=False) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "bench", *args, f"hydra.run.dir={tmp_path}/run", f"hydra.sweep.dir={tmp_path}/sweep"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path,
        preexec_fn=_ignoring_sigint if sigint_ignored else None,
    )


@pytest.mark.parametrize(
    ("signum", "status", "name", "sigint_ignored"),
    [
        (signal.SIGINT, 130, "Ctrl-C", False),
        (signal.SIGTERM, 143, "SIGTERM", False),
        (signal.SIGINT, 130, "Ctrl-C", True),
    ],
)
def test_a_stop_before_any_trial_is_one_line(tmp_path, signum, status, name, sigint_ignored):
    proc = _start(LONG_PRE_CHECK, tmp_path, sigint_ignored=sigint_ignored)
    time.sleep(2.5)  # the imports are done; the pre-check is composing its points
    assert proc.poll() is None
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == status, err
    assert err.strip() == f"error: interrupted ({name}) before any trial started"
    assert not (tmp_path / "sweep").exists()


@pytest.mark.parametrize(
    ("signum", "status", "name"), [(signal.SIGTERM, 143, "SIGTERM"), (signal.SIGINT, 130, "Ctrl-C")]
)
def test_a_stop_during_a_trial_writes_its_outputs(tmp_path, signum, status, name):
    run = tmp_path / "run"
    # ik=slsqp: a trial of about 1-1.5 s wall, still in its loop at the signal (with the default IK
    # the whole loop takes about 0.2 s and can end first)
    proc = _start(["sim=kinematic", "ik=slsqp", "progress=false", "log_mcap=true"], tmp_path, sigint_ignored=True)
    deadline = time.monotonic() + 120.0
    while not (run / "trial.mcap").exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    time.sleep(0.5)  # into the control loop
    proc.send_signal(signum)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == status, err
    lines = [ln for ln in err.splitlines() if ln.startswith(("error", "Traceback"))]
    assert len(lines) == 1 and lines[0].startswith(f"error: trial interrupted ({name}) after "), err
    metrics = json.loads((run / "metrics.json").read_text())
    assert metrics["failure"].startswith("interrupted") and metrics["stop_signal"] == name
    assert (run / "timeseries.parquet").exists()


def test_sigterm_on_the_emulated_hardware_stops_safely(tmp_path):
    """What SLURM sends at the end of a job: the same safe stop as Ctrl-C, exit 143."""
    run = tmp_path / "run"
    proc = _start(["sim=hardware", "hardware=emulated", "sim.realtime=true", "log_mcap=true"], tmp_path)
    deadline = time.monotonic() + 60.0
    while not (run / "trial.mcap").exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.1)
    time.sleep(1.0)  # into the move to the start configuration (realtime: several seconds)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert "Traceback" not in err
    metrics = json.loads((run / "metrics.json").read_text())
    assert metrics["stop_signal"] == "SIGTERM" and metrics["safe_stop_confirmed"] == 1


def test_the_signal_tests_pass_when_pytest_runs_with_sigint_ignored(tmp_path):
    """The suite under ``nohup`` / ``&``: the in-process signal tests do not rely on an inherited handler."""
    here = Path(__file__).parent
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", str(here / "test_deferred_interrupt.py")],
        capture_output=True, text=True, timeout=600, cwd=here.parent.parent, preexec_fn=_ignoring_sigint,
    )
    assert proc.returncode == 0, proc.stdout[-2000:]
