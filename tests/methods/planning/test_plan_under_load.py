"""A seed plans the byte-identical path whatever the machine's load: the search is bounded by counts.

The plan is made once on a quiet machine and once while busy subprocesses burn both cores, in a
fresh interpreter each time, and the planned waypoints must be equal byte for byte.
"""

import hashlib
import os
import subprocess
import sys
import textwrap
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]

PLAN = textwrap.dedent(
    """
    import hashlib, sys
    from bench.plan_benchmark import load_group, planner_settings
    from methods.planning import build_trajectories
    planned = build_trajectories(load_group("scenario", sys.argv[1]), planner_settings("prm"), int(sys.argv[2]))
    print(hashlib.sha256(planned.waypoints.tobytes()).hexdigest(), planned.metrics["roadmap_vertices"])
    """
)

BURN = "import time\nend = time.time() + 120\nwhile time.time() < end:\n    pass\n"


def _plan(world: str, seed: int) -> str:
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    out = subprocess.run(
        [sys.executable, "-c", PLAN, world, str(seed)], cwd=ROOT, env=env, capture_output=True, text=True, timeout=300
    )
    assert out.returncode == 0, out.stderr
    return out.stdout.strip()


def test_the_same_plan_under_a_cpu_burner():
    quiet = {(w, s): _plan(w, s) for w, s in (("pillar_grid", 2), ("doorway", 1))}
    burners = [subprocess.Popen([sys.executable, "-c", BURN]) for _ in range(2)]
    try:
        busy = {key: _plan(*key) for key in quiet}
    finally:
        for p in burners:
            p.kill()
            p.wait()
    assert busy == quiet
    assert all(len(v.split()[0]) == len(hashlib.sha256().hexdigest()) for v in quiet.values())
