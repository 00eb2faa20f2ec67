"""The kinematic method=mpc trial on both SLQ paths: the same metrics (wall-clock ones aside), each path said once."""

import json
import math
import os
import re
import subprocess
import sys

import pytest

from methods.mpc.slq_kernel_path import PATH_VARIABLE, kernel_problem

#: Metrics that time the machine, not the trial: they differ between any two runs.
WALL_CLOCK = re.compile(r"^(control_time_|ik_\w+_time_|planning_time_s|wall_time_s)")


def mpc_trial(path: str, tmp_path) -> tuple[dict, str]:
    env = {**os.environ, PATH_VARIABLE: path}
    proc = subprocess.run(
        [sys.executable, "-m", "bench", "sim=kinematic", "method=mpc", "progress=false", "log_mcap=false",
         f"hydra.run.dir={tmp_path}/{path}"],
        env=env, cwd=tmp_path, capture_output=True, text=True, timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    return json.loads((tmp_path / path / "metrics.json").read_text()), proc.stdout


@pytest.mark.integration
@pytest.mark.skipif(kernel_problem() is not None, reason="the compiled SLQ kernel is not built or stale")
def test_the_python_path_gives_the_kernels_metrics(tmp_path):
    compiled, compiled_out = mpc_trial("compiled", tmp_path)
    python, python_out = mpc_trial("python", tmp_path)
    assert compiled_out.count("method=mpc: compiled SLQ kernel") == 1, compiled_out
    assert python_out.count(f"method=mpc: SLQ iterations in Python ({PATH_VARIABLE}=python") == 1, python_out
    assert compiled["reached_goal"] is True
    keys = [k for k in compiled if not WALL_CLOCK.match(k)]
    assert "load_length_error_max_m" in keys and "reference_error_robot2_rms_m" in keys
    assert set(keys) <= set(python)
    differ = {}
    for key in keys:
        a, b = compiled[key], python[key]
        if isinstance(a, float) and isinstance(b, float):
            # round-off only (measured: 1e-13 relative over the trial's 600 periods), not bit for bit
            if not math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12):
                differ[key] = (a, b)
        elif a != b:
            differ[key] = (a, b)
    assert differ == {}
