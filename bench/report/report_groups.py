"""Which trials a report groups, labels and shows: config differences, figure runs, box groups, stamps."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from bench.report.run_data import RunData, load_run, log_cut_note, resolve_run_dir
from bench.report.tables import group_keys, method_label, rows_of, success_mask

#: At most this many groups get a panel row in the per-run figures (more would be unreadable).
MAX_FIGURE_GROUPS = 6


def config_difference(table: pd.DataFrame, columns: Sequence[str], key: tuple, base: Path) -> str:
    """Which keys the configs of one group's trials differ in, from two run directories' ``.hydra/config.yaml``."""
    rows = rows_of(table, dict(zip(columns, key, strict=True)))
    firsts = rows.drop_duplicates("config_digest")
    dirs = [resolve_run_dir(row, base) for _, row in firsts.head(2).iterrows()]
    configs = [_read_config(d) for d in dirs if d is not None]
    if len(configs) == 2 and all(c is not None for c in configs):
        keys = [k for k in _differing_keys(configs[0], configs[1]) if k != "seed"]
        if keys:
            more = f" and {len(keys) - 4} more" if len(keys) > 4 else ""
            return "keys " + ", ".join(keys[:4]) + more
    return "config_digest " + ", ".join(str(d) for d in firsts["config_digest"].head(3))


def _read_config(run_dir: Path) -> dict | None:
    import yaml

    path = run_dir / ".hydra" / "config.yaml"
    try:
        data = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError):
        return None
    return data if isinstance(data, dict) else None


def _differing_keys(a: object, b: object, prefix: str = "") -> list[str]:
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b), key=str):
            out += _differing_keys(a.get(k), b.get(k), f"{prefix}{k}.")
        return out
    return [] if a == b else [prefix.rstrip(".")]


def group_label(key: tuple, columns: Sequence[str]) -> str:
    """A group's label: the method's display name and every other column as ``key=value``."""
    parts = []
    for column, value in zip(columns, key, strict=True):
        parts.append(method_label(value) if column == "method" else f"{column}={value}")
    return ", ".join(parts) if parts else "all trials"


def _rows_of(table: pd.DataFrame, columns: Sequence[str], key: tuple) -> pd.DataFrame:
    return rows_of(table, dict(zip(columns, key, strict=True)))


def seed_values(rows: pd.DataFrame) -> list[int]:
    """The distinct seeds of ``rows``, sorted."""
    if "seed" not in rows.columns:
        return []
    return sorted({int(s) for s in pd.to_numeric(rows["seed"], errors="coerce").dropna()})


def figure_runs(table: pd.DataFrame, columns: Sequence[str], base: Path, seed: int | None,
                notes: list[str]) -> tuple[list[RunData], int | None]:
    """One run per group for the per-run figures (at the chosen seed) and the seed shown."""
    keys = group_keys(table, columns)
    if len(keys) > MAX_FIGURE_GROUPS:
        notes.append(f"per-run figures show the first {MAX_FIGURE_GROUPS} of {len(keys)} groups")
        keys = keys[:MAX_FIGURE_GROUPS]
    ok = success_mask(table)
    if seed is None:
        seed = _default_seed(table, columns, keys, ok)
    runs = []
    for key in keys:
        rows = _rows_of(table, columns, key)
        if seed is not None and "seed" in rows.columns:
            rows = rows[pd.to_numeric(rows["seed"], errors="coerce") == seed]
        if rows.empty:
            notes.append(f"{group_label(key, columns)}: no run with seed {seed}")
            continue
        rows = rows.assign(_ok=ok.loc[rows.index]).sort_values("_ok", ascending=False, kind="stable")
        row = rows.iloc[0]
        run_dir = resolve_run_dir(row, base)
        if run_dir is None:
            notes.append(f"{group_label(key, columns)}: run directory not found, no time series")
            continue
        run = load_run(run_dir, label=group_label(key, columns), key=key, seed=seed, success=bool(row["_ok"]))
        if run is None:
            notes.append(f"{group_label(key, columns)}: {run_dir} has no timeseries.parquet")
            continue
        runs.append(run)
    return runs, seed


def _default_seed(table: pd.DataFrame, columns: Sequence[str], keys: list[tuple], ok: pd.Series) -> int | None:
    seeds = seed_values(table)
    if not seeds:
        return None
    for s in seeds:
        if all(
            ((_rows_of(table, columns, k)["seed"] == s) & ok.loc[_rows_of(table, columns, k).index]).any()
            for k in keys
        ):
            return s
    return seeds[0]


def rod_length(run: RunData) -> float:
    """The rod's length in [m] from a run's time series (0.65 m if it is not recorded)."""
    s = run.series
    if "load_length_error_m" in s.columns:
        return float(np.nanmedian(s["load_length_m"] - s["load_length_error_m"]))
    return 0.65


def error_box_groups(table: pd.DataFrame, columns: Sequence[str],
                     include_failed: bool) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """Per group: its label and the max and RMS load-length errors [m] of its trials."""
    if "load_length_error_max_m" not in table.columns or "load_length_error_rms_m" not in table.columns:
        return []
    ok = success_mask(table)
    sample = table if include_failed else table[ok]
    groups = []
    for key in group_keys(table, columns):
        rows = _rows_of(sample, columns, key)
        max_e = pd.to_numeric(rows["load_length_error_max_m"], errors="coerce").dropna().to_numpy()
        rms_e = pd.to_numeric(rows["load_length_error_rms_m"], errors="coerce").dropna().to_numpy()
        if len(max_e):
            groups.append((group_label(key, columns), max_e, rms_e))
    return groups


def failure_note(row: pd.Series, base: Path) -> str:
    """For an incomplete trial, what its run directory's log says about where it was cut; else empty."""
    reason = str(row.get("failure", ""))
    if not reason.startswith("incomplete"):
        return ""
    run_dir = resolve_run_dir(row, base)
    if run_dir is None:
        return ""
    return log_cut_note(run_dir) or ""


#: Fixed choices a figure's title names (the conditions of the runs it shows).
_STAMP_KEYS = ("sim", "scenario", "planner", "conditions", "reference")


def figure_stamp(table: pd.DataFrame, columns: Sequence[str], seed: int | None) -> str:
    """The per-run figures' title: the seed shown and the conditions common to every group."""
    parts = [f"seed {seed}"] if seed is not None else []
    for key in _STAMP_KEYS:
        if key in table.columns and key not in columns:
            values = [str(v) for v in table[key].dropna().unique() if str(v) not in ("None", "none")]
            if len(values) == 1:
                parts.append(f"{key}={values[0]}")
    return ", ".join(parts)
