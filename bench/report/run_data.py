"""What the figures need of one run: its per-step time series and its planned world.

The world (desired trajectories, obstacles, bounds) is planned again from the run's own composed
config (``.hydra/config.yaml``: the scenario, the planner and the seed, deterministic), so a figure
does not depend on whether the run wrote ``trial.mcap``; the log's ``/world`` is the fallback for a
run without its config.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from bench.results_table import ResultsError
from bench.trial_log import TrialLogError, read_trial_log

__all__ = ["RunData", "load_run", "load_world", "log_cut_note", "resolve_run_dir"]

TIMESERIES = "timeseries.parquet"
TRIAL_LOG = "trial.mcap"


@dataclass(frozen=True)
class RunData:
    """One run shown in the figures.

    Attributes:
        label: Legend / panel title (method and any other swept choice).
        key: The group key of the run (values of the group columns).
        seed: Seed of the run.
        run_dir: Where it was read from.
        series: Per-step time series (columns of `bench.step_record.StepRecord.to_row`).
        world: Its planned world: ``waypoints_m`` and ``start_poses`` per robot, ``obstacles``,
            ``bounds_m`` (as the log's ``/world`` message), and from the config ``curves_m`` (the
            exact desired curves, densely sampled, per robot) and ``reference``; or ``None``.
        success: Whether the trial reached its goal without failure.
        config: Its composed config (``.hydra/config.yaml``), or ``None``.
    """

    label: str
    key: tuple
    seed: int | None
    run_dir: Path
    series: pd.DataFrame
    world: dict[str, Any] | None
    success: bool
    config: dict[str, Any] | None = None


def resolve_run_dir(row: pd.Series, base: Path) -> Path | None:
    """The run directory of a table row: ``base/run_subdir`` if it exists, else ``run_dir``."""
    sub = row.get("run_subdir")
    if isinstance(sub, str) and (base / sub).is_dir():
        return base / sub
    run_dir = row.get("run_dir")
    if isinstance(run_dir, str) and Path(run_dir).is_dir():
        return Path(run_dir)
    return None


def load_run(run_dir: Path, *, label: str, key: tuple, seed: int | None, success: bool) -> RunData | None:
    """Read a run's time series and world; ``None`` when it has no time series.

    Raises:
        ResultsError: ``timeseries.parquet`` or ``trial.mcap`` is corrupt.
    """
    path = run_dir / TIMESERIES
    if not path.is_file():
        return None
    try:
        series = pd.read_parquet(path)
    except Exception as exc:  # noqa: BLE001 - pyarrow raises many types for a bad file
        raise ResultsError(path, f"truncated or corrupt time series ({type(exc).__name__}: {exc})") from exc
    if "time_s" not in series.columns or series.empty:
        raise ResultsError(path, "has no rows or no time_s column")
    config = load_config(run_dir)
    world = world_from_config(config) if config is not None else None
    return RunData(label=label, key=key, seed=seed, run_dir=run_dir, series=series,
                   world=world if world is not None else load_world(run_dir), success=success, config=config)


def load_config(run_dir: Path) -> dict[str, Any] | None:
    """The run's composed config with its interpolations resolved, or ``None`` without one.

    Raises:
        ResultsError: ``.hydra/config.yaml`` is not YAML.
    """
    import yaml
    from omegaconf import OmegaConf

    path = run_dir / ".hydra" / "config.yaml"
    if not path.is_file():
        return None
    try:
        data = yaml.safe_load(path.read_text())
    except (yaml.YAMLError, UnicodeDecodeError) as exc:
        raise ResultsError(path, f"truncated or corrupt YAML ({exc})") from exc
    if not isinstance(data, dict):
        return None
    try:
        return OmegaConf.to_container(OmegaConf.create(data), resolve=True)
    except Exception:  # noqa: BLE001 - an unresolvable interpolation: use the config as written
        return data


def world_from_config(config: dict[str, Any]) -> dict[str, Any] | None:
    """Plan the run's world again from its scenario, planner and seed; ``None`` if that is not possible."""
    from bench.group_registries import PLANNERS
    from methods.errors import HarnessError
    from methods.planning import build_trajectories

    scenario, planner = config.get("scenario"), config.get("planner")
    if not isinstance(scenario, dict) or not isinstance(planner, dict):
        return None
    try:
        planned = build_trajectories(scenario, PLANNERS.parse(planner), int(config.get("seed", 0)))
    except (HarnessError, KeyError, TypeError, ValueError):
        return None
    robots = ("robot1", "robot2")
    world: dict[str, Any] = {
        "waypoints_m": {name: planned.waypoints[i].tolist() for i, name in enumerate(robots)},
        "start_poses": {name: {"x_m": p.x, "y_m": p.y, "theta_rad": p.theta}
                        for name, p in zip(robots, planned.start_poses, strict=True)},
        "obstacles": [{"name": o.name, "height_m": float(o.height_m), "polygon": np.asarray(o.polygon).tolist()}
                      for o in planned.obstacles],
        "bounds_m": None if planned.bounds is None else [float(b) for b in planned.bounds],
        "reference": str(config.get("reference", "polyline")),
    }
    if planned.curves is not None:
        world["curves_m"] = {name: planned.curves.dense(i).tolist() for i, name in enumerate(robots)}
    return world


def load_world(run_dir: Path) -> dict[str, Any] | None:
    """The ``/world`` message of ``run_dir/trial.mcap`` (read from the start of the file only).

    Raises:
        ResultsError: ``trial.mcap`` is not an MCAP file.
    """
    path = run_dir / TRIAL_LOG
    if not path.is_file():
        return None
    try:
        log = read_trial_log(path, topics=["/world"], until_topics=["/world"])
    except TrialLogError as exc:
        raise ResultsError(path, str(exc)) from exc
    return log.first("/world")


def log_cut_note(run_dir: Path) -> str | None:
    """For a run that ended early: how far its ``trial.mcap`` goes, e.g. ``"log cut at t = 12.3 s"``."""
    path = run_dir / TRIAL_LOG
    if not path.is_file():
        return None
    try:
        log = read_trial_log(path, topics=["/metrics/step"])
    except TrialLogError:
        return "trial.mcap is not an MCAP file"
    if log.complete:
        return None
    steps = log.messages.get("/metrics/step", [])
    if not steps:
        return "trial.mcap holds no complete step"
    return f"trial.mcap cut at t = {steps[-1][1]['time_s']:.2f} s ({len(steps)} steps recovered)"
