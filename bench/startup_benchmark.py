"""``python -m bench.startup_benchmark``: what a whole ``python -m bench sim=kinematic`` process costs, and its floor.

Runs, alternating, ``--runs`` times each (medians printed with the load average beside):

- the floor: ``python -c "import hydra, numpy, pinocchio"`` (what any Hydra + Pinocchio harness
  pays), the same with ``pyarrow.parquet`` (the time series' writer; the trial does not import
  pandas), and that plus one Hydra composition of this project's config (its schemas registered,
  Hydra's own ``compose``): what the default trial cannot do without;
- the whole process ``python -m bench sim=kinematic`` with ``log_mcap=false`` and with the default
  ``log_mcap=true``, and the trial's own ``wall_time_s`` from its ``metrics.json``;
- with ``--reference DIR`` (another checkout, e.g. the main branch), the same process from there,
  measured in the same run, and the ratio.

"Beyond floor and trial" is the process less the last floor and the trial's own wall time: what the
harness adds (its own imports, the config check, Hydra's run, the outputs). Nothing is asserted: it prints.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
#: The last floor composes the default config as ``python -m bench`` does, with Hydra's compose API.
_COMPOSE = (
    "from hydra import compose, initialize_config_dir; from bench.config_schema import register_schemas; "
    "from bench.project_files import CONF_DIR; register_schemas(); "
    "initialize_config_dir(config_dir=str(CONF_DIR), version_base='1.3').__enter__(); "
    "compose(config_name='config', overrides=['sim=kinematic'])"
)
FLOORS = {
    "import hydra, numpy, pinocchio": "import hydra, numpy, pinocchio",
    "... + pyarrow.parquet": "import hydra, numpy, pinocchio, pyarrow.parquet",
    "... + one composition of the config": f"import hydra, numpy, pinocchio, pyarrow.parquet; {_COMPOSE}",
}
#: The floor the process is measured against (`bench.speed` prints it beside the process).
WITH_COMPOSITION = "... + one composition of the config"


def _timed(command: list[str], root: Path) -> float:
    """Wall time [s] of ``command`` run from ``root`` (``python -m`` imports the working directory's code first)."""
    env = dict(os.environ, PYTHONPATH=str(root))
    tic = time.perf_counter()
    subprocess.run(command, env=env, cwd=root, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True)
    return time.perf_counter() - tic


def _bench(root: Path, run_dir: Path, mcap: bool) -> tuple[float, float]:
    """(process wall [s], the trial's own wall_time_s [s]) of one ``python -m bench sim=kinematic``."""
    wall = _timed([sys.executable, "-m", "bench", "sim=kinematic", "progress=false", f"log_mcap={str(mcap).lower()}",
                   f"hydra.run.dir={run_dir}"], root)
    return wall, float(json.loads((run_dir / "metrics.json").read_text())["wall_time_s"])


def main(argv: list[str] | None = None) -> int:
    """Measure and print."""
    parser = argparse.ArgumentParser(prog="python -m bench.startup_benchmark", description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=5, help="runs of each command (default 5)")
    parser.add_argument("--reference", type=Path, default=None, help="another checkout to time the same way")
    args = parser.parse_args(argv)
    roots = {"this": ROOT} | ({"reference": args.reference.resolve()} if args.reference else {})
    samples: dict[str, list[float]] = {}
    loads = [os.getloadavg()[0]]
    with tempfile.TemporaryDirectory(prefix="startup_benchmark_") as tmp:
        for i in range(args.runs):
            for name, code in FLOORS.items():
                samples.setdefault(name, []).append(_timed([sys.executable, "-c", code], ROOT))
            for label, root in roots.items():
                for mcap in (False, True):
                    wall, own = _bench(root, Path(tmp) / f"{label}{i}{mcap}", mcap)
                    samples.setdefault(f"{label}: python -m bench sim=kinematic log_mcap={mcap}", []).append(wall)
                    samples.setdefault(f"{label}: the trial's own wall_time_s, log_mcap={mcap}", []).append(own)
            loads.append(os.getloadavg()[0])
    med = {k: statistics.median(v) for k, v in samples.items()}
    print(f"{args.runs} runs each, alternating; load average {min(loads):.2f}-{max(loads):.2f} "
          f"({os.cpu_count()} CPUs)")
    for name, value in med.items():
        print(f"  {name:<62} {value:6.3f} s  (min {min(samples[name]):.3f}, max {max(samples[name]):.3f})")
    floor = med[WITH_COMPOSITION]
    for label in roots:
        for mcap in (False, True):
            beyond = med[f"{label}: python -m bench sim=kinematic log_mcap={mcap}"] - floor \
                - med[f"{label}: the trial's own wall_time_s, log_mcap={mcap}"]
            print(f"  {label}: beyond floor and trial, log_mcap={str(mcap):<33} {beyond:6.3f} s")
    if args.reference:
        for mcap in (False, True):
            name = f"python -m bench sim=kinematic log_mcap={mcap}"
            print(f"  reference / this, {name:<44} {med['reference: ' + name] / med['this: ' + name]:6.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
