"""The sweep's results table: one row per trial, safe to append from parallel processes.

Layout of a sweep directory::

    <sweep dir>/rows/<run>.json    one row per trial, written atomically by the trial itself
    <sweep dir>/results.parquet    the gathered table (all rows): after every append, or, for a
                                   sweep's own trials, once when the sweep ends
    <sweep dir>/results.csv        the same table as CSV
    <sweep dir>/.results.lock      lock file serialising the gathers

A trial writes only its own row file (a temporary file renamed into place, so a reader never sees
half a row), then takes an exclusive lock on the lock file and regathers both tables from all row
files. Because every gather reads every row present when it holds the lock, the last gather of a
sweep always contains every row, whatever order the parallel trials finish in; the row files stay
the source of truth and `load_results` reads them first.

A row holds the trial's config choices (``scenario``, ``planner``, ``method``, ``sync``, ``ik``,
``sim``, ``leader``), the trial-wide keys ``gamma``, ``dt_s``, ``reference``, one column per other
key its overrides set (``method.q_weight``, listed in ``overrides``), ``seed``, ``config_digest``
(the composed config without the seed), provenance (``git_commit``, ``git_dirty``, versions),
``run_dir`` and every metric of its ``metrics.json``; a failed trial is a row whose ``failure`` is
its reason.
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import math
import os
import re
import uuid
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from methods.errors import HarnessError

if TYPE_CHECKING:  # pandas is imported where a table is read or written: a trial appending its row needs none
    import pandas as pd

__all__ = [
    "CHOICE_GROUPS",
    "SWEPT_KEYS",
    "ResultsError",
    "append_trial_row",
    "override_columns",
    "gather_results",
    "load_results",
    "read_table_file",
]

#: Config groups whose choice goes into each row, in column order (``leader`` is a top-level key).
CHOICE_GROUPS = ("scenario", "planner", "method", "sync", "ik", "sim", "hardware", "conditions", "experiment", "leader")
#: Top-level trial keys a sweep may vary besides the groups; rows carry them always. Every other key a
#: trial's overrides set becomes a column too (`bench.trial_row.swept_values`), listed in ``overrides``.
SWEPT_KEYS = ("gamma", "dt_s", "reference")
ROWS_DIR = "rows"
TABLE_PARQUET = "results.parquet"
TABLE_CSV = "results.csv"
_LOCK_FILE = ".results.lock"
_TAIL_COLUMNS = ("git_commit", "run_dir", "run_subdir")


class ResultsError(HarnessError):
    """A results file exists but cannot be read (truncated, corrupt, wrong content).

    Attributes:
        path: The offending file.
        problem: What is wrong with it, one line.
    """

    def __init__(self, path: Path, problem: str) -> None:
        self.path = Path(path)
        self.problem = problem
        super().__init__(f"{path}: {problem}")


def append_trial_row(sweep_dir: Path, row: Mapping[str, Any], *, gather: bool = True) -> Path:
    """Add one trial's row to the sweep's table; safe when many processes append at once.

    Args:
        sweep_dir: The sweep's directory (Hydra's ``hydra.sweep.dir``; created if missing).
        row: Flat mapping of the trial's choices, seed, git commit, run directory and metrics.
            Values must be scalars (numbers, strings, booleans, ``None``); others are stored as
            JSON text.
        gather: Regather ``results.parquet`` and ``results.csv`` from every row file now. A
            sweep's trials pass False (the sweep gathers once at its end, `bench.sweep_callback`;
            the row files, which `load_results` reads first, are complete at every moment).

    Returns:
        The row file written.
    """
    sweep_dir = Path(sweep_dir)
    rows_dir = sweep_dir / ROWS_DIR
    rows_dir.mkdir(parents=True, exist_ok=True)
    clean = {str(k): cell_value(v) for k, v in row.items()}
    run_dir = clean.get("run_dir")
    if isinstance(run_dir, str) and run_dir:
        clean |= run_subdir(Path(run_dir), sweep_dir)
    path = rows_dir / f"{_row_key(clean)}.json"
    _atomic_write_bytes(path, json.dumps(clean, indent=1, allow_nan=False).encode())
    if gather:
        gather_results(sweep_dir)
    return path


def run_subdir(run_dir: Path, sweep_dir: Path) -> dict[str, str]:
    """``{"run_subdir": ...}``: ``run_dir`` relative to ``sweep_dir``; empty when it is not below it."""
    try:
        return {"run_subdir": run_dir.resolve().relative_to(sweep_dir.resolve()).as_posix()}
    except ValueError:
        return {}


def gather_results(sweep_dir: Path) -> pd.DataFrame:
    """Rewrite ``results.parquet`` and ``results.csv`` of ``sweep_dir`` from its row files.

    Returns:
        The gathered table (one row per trial).

    Raises:
        ResultsError: A row file is unreadable.
    """
    sweep_dir = Path(sweep_dir)
    with _locked(sweep_dir / _LOCK_FILE):
        table = _read_rows(sweep_dir / ROWS_DIR)
        _write_tables(table, sweep_dir)
    return table


def load_results(directory: Path) -> pd.DataFrame:
    """Load every trial of a sweep directory, a gathered table, or a single run directory.

    Sources, in order: the row files under ``rows/``; else ``results.parquet``, else
    ``results.csv``; then any run directory below ``directory`` (Hydra's numbered run dirs, or
    ``directory`` itself) that no row names is added from its ``metrics.json`` and ``.hydra/``
    files, and a run directory without ``metrics.json`` counts as a failed trial
    (``failure = "incomplete: ..."``: the process ended before the trial finished).

    Args:
        directory: Sweep directory, run directory, or a directory holding ``results.parquet``.

    Returns:
        One row per trial (possibly empty), columns as in `append_trial_row`.

    Raises:
        ResultsError: A results file is truncated or corrupt, or ``directory`` does not exist.
    """
    import pandas as pd

    directory = Path(directory)
    if not directory.is_dir():
        raise ResultsError(directory, "is not a directory")
    rows_dir = directory / ROWS_DIR
    if rows_dir.is_dir() and any(rows_dir.glob("*.json")):
        table = _read_rows(rows_dir)
    elif (directory / TABLE_PARQUET).is_file():
        table = read_table_file(directory / TABLE_PARQUET)
    elif (directory / TABLE_CSV).is_file():
        table = read_table_file(directory / TABLE_CSV)
    else:
        table = pd.DataFrame()
    from bench.run_dir_row import known_run_dirs, run_dirs, trial_row_from_run_dir

    known = known_run_dirs(table, directory)
    extra = []
    for run_dir in run_dirs(directory):
        if run_dir.resolve() not in known:
            extra.append(trial_row_from_run_dir(run_dir, sweep_dir=directory))
    if extra:
        table = _normalise(pd.concat([table, pd.DataFrame(extra)], ignore_index=True))
    return _order_columns(table)


# --- internals -------------------------------------------------------------------------------------


def cell_value(value: Any) -> Any:
    """A value as a table cell holds it: a scalar (None for a non-finite float), else JSON text."""
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        f = float(value)
        return f if math.isfinite(f) else None
    if isinstance(value, Path):
        return str(value)
    return json.dumps(value, default=str)


def _row_key(row: Mapping[str, Any]) -> str:
    sub = row.get("run_subdir")
    if isinstance(sub, str) and sub:
        return re.sub(r"[^A-Za-z0-9_.-]+", "__", sub).strip("_") or "run"
    run_dir = row.get("run_dir")
    if isinstance(run_dir, str) and run_dir:
        return hashlib.sha1(run_dir.encode()).hexdigest()[:16]
    return f"{os.getpid()}-{uuid.uuid4().hex[:12]}"


def _atomic_write_bytes(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{uuid.uuid4().hex[:8]}.tmp")
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


@contextmanager
def _locked(lock_path: Path) -> Iterator[None]:
    lock_path.parent.mkdir(parents=True, exist_ok=True)
    with open(lock_path, "a+b") as lock:
        fcntl.flock(lock.fileno(), fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock.fileno(), fcntl.LOCK_UN)


def read_json_object(path: Path, what: str) -> dict[str, Any]:
    """The JSON object in ``path`` (``what`` it holds names it in errors: ``row file``, ``metrics``).

    Raises:
        ResultsError: The file is truncated, corrupt, or holds something else than one object.
    """
    try:
        value = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise ResultsError(path, f"truncated or corrupt JSON {what} ({exc})") from exc
    if not isinstance(value, dict):
        raise ResultsError(path, f"must hold one JSON object ({what})")
    return value


def _read_rows(rows_dir: Path) -> pd.DataFrame:
    import pandas as pd

    rows = [read_json_object(path, "row file") for path in sorted(rows_dir.glob("*.json"))]
    return _order_columns(_normalise(pd.DataFrame(rows)))


def read_table_file(path: Path) -> pd.DataFrame:
    """Read a gathered table (``.parquet`` or ``.csv``).

    Raises:
        ResultsError: The file is truncated, corrupt or not a table.
    """
    import pandas as pd

    path = Path(path)
    try:
        if path.suffix == ".parquet":
            table = pd.read_parquet(path)
        else:
            table = pd.read_csv(path)
    except Exception as exc:  # noqa: BLE001 - pyarrow/pandas raise many types for a bad file
        raise ResultsError(path, f"truncated or corrupt table ({type(exc).__name__}: {exc})") from exc
    return _normalise(table)


def _normalise(table: pd.DataFrame) -> pd.DataFrame:
    """Give each object column one type Parquet can hold: float, boolean or string."""
    import pandas as pd

    table = table.copy()
    for column in table.columns:
        series = table[column]
        if series.dtype != object:
            continue
        values = series.dropna()
        if len(values) == 0:
            continue
        if all(isinstance(v, bool | np.bool_) for v in values):
            table[column] = series.astype("boolean")
        elif all(isinstance(v, int | float | np.integer | np.floating) and not isinstance(v, bool)
                 for v in values):
            table[column] = pd.to_numeric(series, errors="coerce")
        else:
            table[column] = series.map(lambda v: None if v is None or v is pd.NA or
                                       (isinstance(v, float) and math.isnan(v)) else str(v))
    return table


def _order_columns(table: pd.DataFrame) -> pd.DataFrame:
    config = [c for c in (*CHOICE_GROUPS, *SWEPT_KEYS) if c in table.columns]
    swept = [c for c in override_columns(table) if c not in config]
    first = config + swept + [c for c in ("seed", "reached_goal", "failure") if c in table.columns]
    tail = [c for c in _TAIL_COLUMNS if c in table.columns]
    middle = sorted(c for c in table.columns if c not in first and c not in tail)
    return table[first + middle + tail].reset_index(drop=True)


def override_columns(table: pd.DataFrame) -> list[str]:
    """The columns some row's overrides set (its ``overrides`` cell), in first-seen order, present in ``table``."""
    if "overrides" not in table.columns:
        return []
    keys: dict[str, None] = {}
    for cell in table["overrides"].dropna():
        for key in str(cell).split(","):
            if key and key in table.columns:
                keys[key] = None
    return list(keys)


def _write_tables(table: pd.DataFrame, sweep_dir: Path) -> None:
    parquet_tmp = sweep_dir / f".{TABLE_PARQUET}.{os.getpid()}.tmp"
    table.to_parquet(parquet_tmp, index=False)
    os.replace(parquet_tmp, sweep_dir / TABLE_PARQUET)
    csv_tmp = sweep_dir / f".{TABLE_CSV}.{os.getpid()}.tmp"
    table.to_csv(csv_tmp, index=False)
    os.replace(csv_tmp, sweep_dir / TABLE_CSV)
