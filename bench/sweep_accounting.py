"""A sweep's planned points, written when it starts, so that every point is accounted for afterwards.

``sweep_points.json`` in the sweep directory lists each job Hydra will launch (its number and
overrides). A point whose run folder never appeared never ran (the sweep was killed, a worker
died); `never_ran` finds them, and the end-of-sweep table and ``bench.report`` say how many.
"""

from __future__ import annotations

import json
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

#: The file in the sweep directory that lists the planned points.
SWEEP_POINTS_FILE = "sweep_points.json"
#: The sweeper whose points can be listed in advance (others choose them as they go).
BASIC_SWEEPER = "hydra._internal.core_plugins.basic_sweeper.BasicSweeper"


def planned_points(sweeper: Mapping[str, Any], task_overrides: Sequence[str]) -> list[list[str]] | None:
    """The overrides of each job, numbered as Hydra numbers them; None for a sweeper that plans as it goes.

    Args:
        sweeper: The composed ``hydra.sweeper`` node (its ``_target_`` and ``params``).
        task_overrides: The command line's task overrides (``hydra.overrides.task``).
    """
    if sweeper.get("_target_") != BASIC_SWEEPER:
        return None
    from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
    from hydra.core.global_hydra import GlobalHydra
    from hydra.core.override_parser.overrides_parser import OverridesParser

    loader = GlobalHydra.instance().hydra.config_loader if GlobalHydra.instance().is_initialized() else None
    params = [f"{k}={v}" for k, v in (sweeper.get("params") or {}).items()]
    overrides = OverridesParser.create(config_loader=loader).parse_overrides([*params, *task_overrides])
    batches = BasicSweeper.split_arguments(overrides, None)
    return [list(point) for batch in batches for point in batch]


def write_sweep_points(sweep_dir: Path, points: Sequence[Sequence[str]]) -> Path:
    """Write ``sweep_points.json`` (atomically) and return its path."""
    sweep_dir.mkdir(parents=True, exist_ok=True)
    path = sweep_dir / SWEEP_POINTS_FILE
    body = {"planned": len(points), "points": [{"job": i, "overrides": list(p)} for i, p in enumerate(points)]}
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(body, indent=2) + "\n")
    os.replace(tmp, path)
    return path


def read_sweep_points(sweep_dir: Path) -> list[list[str]] | None:
    """The planned points of the sweep in ``sweep_dir``, or None when it has no (readable) ``sweep_points.json``."""
    try:
        body = json.loads((Path(sweep_dir) / SWEEP_POINTS_FILE).read_text())
        return [list(p["overrides"]) for p in body["points"]]
    except (OSError, ValueError, KeyError, TypeError):
        return None


def never_ran(sweep_dir: Path) -> tuple[int, list[tuple[int, list[str]]]] | None:
    """(planned count, the points that have no run folder), or None without ``sweep_points.json``.

    A job's run folder is named ``<job number>_...`` (``hydra.sweep.subdir``); a point with a
    folder started (its row says how it ended, or that it ended before writing its metrics).
    """
    points = read_sweep_points(sweep_dir)
    if points is None:
        return None
    started = {num for child in Path(sweep_dir).iterdir() if (num := _job_number(child)) is not None}
    return len(points), [(i, p) for i, p in enumerate(points) if i not in started]


def _job_number(run_dir: Path) -> int | None:
    """The Hydra job number of a run folder: its name's ``<n>_`` prefix, else ``.hydra/hydra.yaml``."""
    if not run_dir.is_dir():
        return None
    head = run_dir.name.split("_", 1)[0]
    if head.isdigit():
        return int(head)
    try:
        import yaml

        num = yaml.safe_load((run_dir / ".hydra" / "hydra.yaml").read_text())["hydra"]["job"]["num"]
        return int(num)
    except (OSError, ValueError, KeyError, TypeError, yaml.YAMLError):
        return None


def never_ran_note(directory: Path) -> str | None:
    """``4 of 10 planned points never ran (#6 seed=6, ...)``, or None when all ran or nothing was planned."""
    counted = never_ran(directory) if Path(directory).is_dir() else None
    if counted is None or not counted[1]:
        return None
    planned, missing = counted
    shown = ", ".join(f"#{i} {' '.join(p)}" for i, p in missing[:3]) + (", ..." if len(missing) > 3 else "")
    return f"{len(missing)} of {planned} planned points never ran ({shown})"


#: The sweep directory of the multirun started in this process (set by the sweep callback).
_current: list[Path] = []


def remember_sweep(sweep_dir: Path) -> None:
    """Note the sweep this process runs (the callback's ``on_multirun_start``)."""
    _current[:] = [Path(sweep_dir)]


def current_sweep() -> Path | None:
    """The sweep directory of this process's multirun, or None outside one."""
    return _current[0] if _current else None


def account_for_interrupted_runs(sweep_dir: Path, reason: str, *, settle_s: float = 2.0) -> list[Path]:
    """Give every started run of ``sweep_dir`` without ``metrics.json`` its metrics and its row.

    After Ctrl-C the launcher may kill its workers before their trials wrote anything (joblib
    does); each such run folder gets ``metrics.json`` saying so and a row, so every started point
    is accounted for. Runs that finish writing within ``settle_s`` keep their own record.

    Returns:
        The run folders given a record here.
    """
    import time

    from bench.results_table import append_trial_row
    from bench.run_dir_row import trial_row_from_run_dir

    def unrecorded() -> list[Path]:
        return [d for d in sorted(Path(sweep_dir).iterdir())
                if _job_number(d) is not None and (d / ".hydra").is_dir() and not (d / "metrics.json").exists()]

    deadline = time.monotonic() + settle_s
    while unrecorded() and time.monotonic() < deadline:
        time.sleep(0.2)
    done = []
    for run_dir in unrecorded():
        record_interrupted_run(run_dir, Path(sweep_dir), reason)
        done.append(run_dir)
    # a trial stopped by the Ctrl-C in its loop writes its own metrics.json, then ends before its row
    with_rows = _run_dirs_with_rows(Path(sweep_dir))
    for run_dir in sorted(Path(sweep_dir).iterdir()):
        if (_job_number(run_dir) is not None and (run_dir / "metrics.json").is_file()
                and run_dir.resolve() not in with_rows):
            append_trial_row(Path(sweep_dir), trial_row_from_run_dir(run_dir, sweep_dir=Path(sweep_dir)))
            done.append(run_dir)
    return done


def record_interrupted_run(run_dir: Path, sweep_dir: Path, reason: str, *, gather: bool = True) -> None:
    """Give ``run_dir`` (started, no ``metrics.json``) the metrics of a failed trial with ``reason``, and its row.

    ``gather=False`` (a sweep's worker): write the row file only, the tables are gathered later.
    """
    from bench.results_table import append_trial_row
    from bench.run_dir_row import trial_row_from_run_dir

    metrics = {"reached_goal": False, "failure": reason, "steps": 0, "duration_s": 0.0}
    tmp = run_dir / "metrics.json.tmp"
    tmp.write_text(json.dumps(metrics, indent=2, sort_keys=True) + "\n")
    os.replace(tmp, run_dir / "metrics.json")
    append_trial_row(Path(sweep_dir), trial_row_from_run_dir(run_dir, sweep_dir=Path(sweep_dir)), gather=gather)


def _run_dirs_with_rows(sweep_dir: Path) -> set[Path]:
    """The run folders that the row files of ``sweep_dir`` name (resolved)."""
    from bench.results_table import ROWS_DIR

    named = set()
    for path in (sweep_dir / ROWS_DIR).glob("*.json"):
        try:
            run_dir = json.loads(path.read_text()).get("run_dir")
        except (OSError, ValueError):
            continue
        if isinstance(run_dir, str) and run_dir:
            named.add(Path(run_dir).resolve())
    return named
