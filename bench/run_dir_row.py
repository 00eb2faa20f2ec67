"""A trial's row rebuilt from its run directory (``metrics.json``, ``.hydra/``), and finding run directories.

`bench.results_table.load_results` adds these rows for runs that no row file names (a run
folder copied in, a trial stopped before it wrote its row).
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import pandas as pd
import yaml

from bench.results_table import (
    CHOICE_GROUPS,
    ROWS_DIR,
    SWEPT_KEYS,
    ResultsError,
    cell_value,
    read_json_object,
    run_subdir,
)

__all__ = ["known_run_dirs", "run_dirs", "trial_row_from_run_dir"]


def trial_row_from_run_dir(run_dir: Path, *, sweep_dir: Path | None = None) -> dict[str, Any]:
    """Build a trial's row from its run directory (``metrics.json`` and Hydra's ``.hydra/`` files).

    The choices come from ``.hydra/hydra.yaml`` (``hydra.runtime.choices``) and the seed from
    ``.hydra/config.yaml``; a run without ``metrics.json`` is a failed, incomplete trial.

    Raises:
        ResultsError: ``metrics.json`` or a ``.hydra`` file exists but cannot be parsed.
    """
    run_dir = Path(run_dir)
    row: dict[str, Any] = {}
    hydra_yaml = _read_yaml(run_dir / ".hydra" / "hydra.yaml")
    choices = ((hydra_yaml or {}).get("hydra") or {}).get("runtime", {}).get("choices", {}) or {}
    for group in CHOICE_GROUPS:
        if choices.get(group) is not None:
            row[group] = str(choices[group])
    config = _read_yaml(run_dir / ".hydra" / "config.yaml") or {}
    if not isinstance(config, dict):
        raise ResultsError(run_dir / ".hydra" / "config.yaml", "must hold a mapping")
    if config:
        from bench.trial_row import DIGEST_COLUMN, config_digest, read_overrides, swept_values

        resolved = _resolved(config)
        row |= swept_values(resolved, choices, read_overrides(run_dir))
        row[DIGEST_COLUMN] = config_digest(resolved)
    for key in ("seed", *SWEPT_KEYS):
        if key in config and not isinstance(config[key], dict | list):
            row[key] = config[key]
    for group in CHOICE_GROUPS:
        if group not in row and isinstance(config.get(group), str):
            row[group] = config[group]
    sim = config.get("sim")
    if row.get("sim", sim.get("name") if isinstance(sim, dict) else None) != "hardware":
        row.pop("hardware", None)  # the hardware group only matters to sim=hardware (as in `trial_row`)
    metrics_path = run_dir / "metrics.json"
    if metrics_path.is_file():
        metrics = read_json_object(metrics_path, "metrics")
        row.update({str(k): cell_value(v) for k, v in metrics.items()})
    else:
        row["reached_goal"] = False
        row["failure"] = "incomplete: no metrics.json (the trial process ended before the trial finished)"
    row["run_dir"] = str(run_dir.resolve())
    if sweep_dir is not None:
        row |= run_subdir(run_dir, Path(sweep_dir))
    return row


def _resolved(config: dict) -> dict:
    """``config`` with its interpolations resolved (as the trial saw it), or as written if they fail."""
    from omegaconf import OmegaConf
    from omegaconf.errors import OmegaConfBaseException

    try:
        return OmegaConf.to_container(OmegaConf.create(config), resolve=True)
    except OmegaConfBaseException:
        return config


def _read_yaml(path: Path) -> Any:
    if not path.is_file():
        return None
    try:
        return yaml.safe_load(path.read_text())
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise ResultsError(path, f"truncated or corrupt YAML ({exc})") from exc


def run_dirs(directory: Path) -> list[Path]:
    """Run directories at or below ``directory``: those with ``metrics.json`` or ``.hydra/``."""
    found = []
    if _is_run_dir(directory):
        return [directory]
    for child in sorted(directory.iterdir(), key=_natural_key):
        if child.is_dir() and not child.name.startswith(".") and child.name not in (ROWS_DIR, "report"):
            if _is_run_dir(child):
                found.append(child)
            elif any(_is_run_dir(g) for g in child.iterdir() if g.is_dir()):
                found.extend(g for g in sorted(child.iterdir(), key=_natural_key) if _is_run_dir(g))
    return found


def _is_run_dir(path: Path) -> bool:
    return (path / "metrics.json").is_file() or (path / ".hydra" / "config.yaml").is_file()


def _natural_key(path: Path) -> tuple[int, int, str]:
    """Hydra job numbers first, in numeric order (``2_png_seed2`` before ``10_png_seed10``)."""
    match = re.match(r"\d+", path.name)
    return (0, int(match.group()), path.name) if match else (1, 0, path.name)


def known_run_dirs(table: pd.DataFrame, directory: Path) -> set[Path]:
    """The resolved run directories that rows of ``table`` name (``run_subdir`` under ``directory``, ``run_dir``)."""
    known: set[Path] = set()
    for column, base in (("run_subdir", directory), ("run_dir", None)):
        if column not in table.columns:
            continue
        for value in table[column].dropna():
            p = Path(str(value)) if base is None else base / str(value)
            known.add(p.resolve())
    return known
