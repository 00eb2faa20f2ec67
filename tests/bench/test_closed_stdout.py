"""``python -m bench | head``: a reader that closes stdout early costs no traceback and loses no outputs."""

import json
import subprocess
import sys

import pytest

pytestmark = pytest.mark.integration  # runs `python -m bench` in a subprocess


def test_a_closed_stdout_is_no_crash(tmp_path):
    run = tmp_path / "run"
    proc = subprocess.Popen(
        [sys.executable, "-m", "bench", "sim=kinematic", "log_mcap=false", "progress=false",
         f"hydra.run.dir={run}"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, cwd=tmp_path,
    )
    proc.stdout.close()  # the reader is gone before the summary is printed
    _, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err.decode()
    assert b"Traceback" not in err and b"BrokenPipe" not in err, err.decode()
    assert json.loads((run / "metrics.json").read_text())["reached_goal"]
