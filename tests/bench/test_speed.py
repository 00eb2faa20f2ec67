"""``python -m bench.speed --quick``: the output's structure (never its times: the machine is shared)."""

import os
import re
import subprocess
import sys
from pathlib import Path

from bench.speed import COLUMNS, SKIPPED

ROOT = Path(__file__).resolve().parents[2]


def test_speed_quick_prints_every_figure_with_load_and_command():
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    done = subprocess.run([sys.executable, "-m", "bench.speed", "--quick"], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    lines = done.stdout.splitlines()
    assert re.match(r"commit \S+.*load average [\d.]+ [\d.]+ [\d.]+", lines[0])
    header = lines.index("| " + " | ".join(COLUMNS) + " |")
    rows = [line for line in lines[header + 2:] if line.startswith("| ")]
    names = [row.split(" | ")[0][2:] for row in rows]
    # the first IK pair is the compiled path where the kernel is built (else the Python loop again)
    expected = ["process", "reference=polyline", "reference=exact", "leader IK, SQP", "follower IK, SQP",
                "leader IK, SQP python", "follower IK, SQP python", "speed-up over SLSQP", "speed-up over SLSQP",
                "IK residuals", "SLQ MPC", "RRT-sampling", "conditions=lab", "whole PyBullet", "ceiling", "sweep",
                "launchers vs sequential", "prm search", "prm search", "ompl_prm", "prmstar", "rrtconnect", "bitstar",
                "fmt", "motion check", "emulated OpenCR", "jitter"]
    assert len(rows) == len(expected), names
    for name, word in zip(names, expected, strict=True):
        assert word in name, (name, word)
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split(" | ")]
        assert len(cells) == len(COLUMNS), row
        # a figure, whatever its size (words first where a row holds several), or a row --quick leaves out
        assert re.search(r"\d", cells[1]) or cells[1] == SKIPPED, row
        assert not cells[1].startswith("not measured"), row
        float(cells[2])  # the load beside it
        assert cells[3].startswith("`") and cells[3].endswith("`"), row
