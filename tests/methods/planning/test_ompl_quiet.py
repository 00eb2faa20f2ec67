"""Nothing of OMPL's or nanobind's own output reaches the terminal unless debug output is asked for."""

import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]

SCRIPT = textwrap.dedent(
    """
    import logging, sys, yaml
    from methods.errors import PlanningError
    from bench.plan_benchmark import planner_settings
    from methods.planning import build_trajectories
    if sys.argv[1] == "debug":
        logging.basicConfig()
        logging.getLogger("methods.planning").setLevel(logging.DEBUG)
    scenario = yaml.safe_load(open("conf/scenario/doorway.yaml"))
    scenario.pop("defaults")
    for name in ("prm", "ompl_prm", "rrtconnect"):
        build_trajectories(scenario, planner_settings(name), 1)
    scenario["problem"]["goal"] = [1.0, 4.0, 0.0]
    scenario["obstacles"].append({"name": "box", "polygon": [[0.2, 3.0], [2.0, 3.0], [2.0, 3.3], [0.2, 3.3]],
                                  "height_m": 1.0})
    quick = planner_settings("ompl_prm", time_limit_s=0.1)
    try:
        build_trajectories(scenario, quick, 0)
    except PlanningError:
        pass
    if sys.argv[1] == "raise":
        build_trajectories(scenario, quick, 0)
    """
)


def _run(mode):
    return subprocess.run(
        [sys.executable, "-c", SCRIPT, mode], cwd=ROOT, capture_output=True, text=True, timeout=300, check=False
    )


def test_no_ompl_or_nanobind_noise():
    out = _run("quiet")
    assert out.returncode == 0, out.stderr
    assert out.stdout == "" and out.stderr == ""


def test_an_uncaught_planning_error_shows_no_leak_report():
    out = _run("raise")
    assert out.returncode == 1
    assert "PlanningError" in out.stderr
    assert "leaked" not in out.stderr and "nanobind" not in out.stderr


def test_debug_logging_lets_ompl_speak():
    out = _run("debug")
    assert out.returncode == 0, out.stderr
    assert "PRM" in out.stdout + out.stderr
