"""``python -m bench.plan_benchmark``: plan every planning world with every planner over many seeds.

Worlds are the ``scenario`` configs with a planning ``problem``: the project's own and those of
any ``--config-dir`` (a folder holding ``scenario/<world>.yaml``, added to Hydra's search path as
``hydra.searchpath`` adds it: after the project's ``conf/``, so a user's world needs a name of
its own; a user's planner config, ``planner/<name>.yaml``, composes the same way). For each
world and planner it prints a Markdown table (success over the seeds, median and worst search
time on the wall clock and median processor time, which a loaded machine changes least, the
median whole `build_trajectories` call, median load-centre path length, median and worst
``path_length_ratio`` (path length over the forward Dubins distance from start to goal, which
no path beats), median roadmap size, smallest clearance) and writes it with one row per run
(``runs.csv``) and, per world, the load-centre paths of all seeds drawn from above over the
world (``<world>.png``) into ``--out``.

Example::

    python -m bench.plan_benchmark --seeds 20
    python -m bench.plan_benchmark --seeds 5 --planners prm,ompl_prm --worlds doorway
    python -m bench.plan_benchmark --config-dir my_conf --worlds my_world --out outputs/my_bench
"""

from __future__ import annotations

import argparse
import csv
import os
import statistics
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from bench.config_schema import register_schemas
from bench.group_registries import PLANNERS as PLANNER_REGISTRY
from bench.project_files import CONF_DIR
from methods.errors import ConfigError, PlanningError
from methods.planning import build_trajectories

PLANNERS = ("prm", "ompl_prm", "prmstar", "rrtconnect")


@dataclass
class Runs:
    """Per-seed figures of one world and planner."""

    world: str
    planner: str
    solved: int = 0
    attempts: int = 0
    search_s: list[float] = field(default_factory=list)
    search_cpu_s: list[float] = field(default_factory=list)
    total_s: list[float] = field(default_factory=list)
    length_m: list[float] = field(default_factory=list)
    ratio: list[float] = field(default_factory=list)
    states: list[int] = field(default_factory=list)
    clearance_m: list[float] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)
    rows: list[dict] = field(default_factory=list)
    paths: list[np.ndarray] = field(default_factory=list)


def _search_path(config_dirs: Sequence[Path]) -> list[str]:
    return (
        [f"hydra.searchpath=[{','.join('file://' + str(Path(d).resolve()) for d in config_dirs)}]"]
        if config_dirs
        else []
    )


def load_group(group: str, name: str, config_dirs: Sequence[Path] = ()) -> dict:
    """The composed config group ``group/name`` (with its schema) as a plain dict.

    Args:
        group: ``scenario`` or ``planner``.
        name: The config's name in the group.
        config_dirs: Users' config folders, searched after the project's ``conf/`` (Hydra's search path).
    """
    register_schemas()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base=None):
        cfg = compose(overrides=[*_search_path(config_dirs), f"+{group}={name}"])
    return OmegaConf.to_container(cfg[group], resolve=True)


def planning_worlds(config_dirs: Sequence[Path] = ()) -> list[str]:
    """Names of the scenarios with a planning ``problem``: the project's, then the users' new ones."""
    names: list[str] = []
    for folder in [CONF_DIR, *config_dirs]:
        for path in sorted((Path(folder) / "scenario").glob("*.yaml")):
            if path.stem not in names and "problem" in (OmegaConf.load(path) or {}):
                names.append(path.stem)
    return names


def planner_settings(name: str = "prm", config_dirs: Sequence[Path] = (), **changes: object):
    """The checked settings (`methods.planning.PlannerSettings`) of ``conf/planner/<name>.yaml`` with ``changes``.

    Raises:
        ConfigError: A changed key is unknown or out of range (named ``planner.<key>``).
    """
    return PLANNER_REGISTRY.parse(load_group("planner", name, config_dirs) | changes)


def run(
    world: str, planner: str, seeds: Sequence[int], overrides: dict | None = None, config_dirs: Sequence[Path] = ()
) -> Runs:
    """Plan ``world`` with ``planner`` once per seed."""
    scenario = load_group("scenario", world, config_dirs)
    settings = planner_settings(planner, config_dirs, **(overrides or {}))
    runs = Runs(world, planner)
    for seed in seeds:
        runs.attempts += 1
        t0 = time.perf_counter()
        row: dict = {"world": world, "planner": planner, "seed": seed}
        try:
            planned = build_trajectories(scenario, settings, seed)
        except PlanningError as err:
            runs.failures.append(f"seed {seed}: {err}")
            runs.rows.append(row | {"solved": False, "failure": str(err)})
            continue
        runs.total_s.append(time.perf_counter() - t0)
        m = planned.metrics
        runs.solved += 1
        runs.search_s.append(float(m["planning_time_s"]))
        runs.search_cpu_s.append(float(m["planning_cpu_s"]))
        runs.length_m.append(float(m["path_length_m"]))
        runs.ratio.append(float(m["path_length_ratio"]))
        runs.states.append(int(m["roadmap_vertices"]))
        runs.clearance_m.append(float(m["min_clearance_m"]))
        runs.paths.append(planned.waypoints[:, :, :2].mean(axis=0))
        runs.rows.append(
            row
            | {"solved": True, "failure": ""}
            | {k: m[k] for k in ("planning_time_s", "planning_cpu_s", "path_length_m", "path_length_ratio")}
            | {"roadmap_vertices": m["roadmap_vertices"]}
            | {"min_clearance_m": m["min_clearance_m"], "whole_call_s": runs.total_s[-1]}
        )
    return runs


def markdown_table(all_runs: Sequence[Runs]) -> str:
    """The summary table in Markdown."""
    head = (
        "| world | planner | solved | search median [ms] | search max [ms] | search CPU median [ms] "
        "| whole call median [ms] | length median [m] | ratio median | ratio max | states median | min clearance [m] |"
    )
    rows = [head, "|" + "---|" * 12]

    def med(xs: list[float], fmt: str, scale: float = 1.0) -> str:
        return format(scale * statistics.median(xs), fmt) if xs else "-"

    def worst(xs: list[float], fmt: str, scale: float = 1.0, pick=max) -> str:
        return format(scale * pick(xs), fmt) if xs else "-"

    for r in all_runs:
        rows.append(
            f"| {r.world} | {r.planner} | {r.solved}/{r.attempts} "
            f"| {med(r.search_s, '.1f', 1e3)} | {worst(r.search_s, '.0f', 1e3)} | {med(r.search_cpu_s, '.1f', 1e3)} "
            f"| {med(r.total_s, '.0f', 1e3)} "
            f"| {med(r.length_m, '.2f')} | {med(r.ratio, '.3f')} | {worst(r.ratio, '.3f')} "
            f"| {med([float(s) for s in r.states], '.0f')} | {worst(r.clearance_m, '.4f', pick=min)} |"
        )
    return "\n".join(rows)


def draw_world(world: str, runs: Sequence[Runs], path: Path, config_dirs: Sequence[Path] = ()) -> None:
    """The paths of all seeds of each planner, from above over the world, one panel per planner, as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scenario = load_group("scenario", world, config_dirs)
    xmin, ymin, xmax, ymax = scenario["bounds"]
    start, goal = scenario["problem"]["start"], scenario["problem"]["goal"]
    width = 4.2 * (xmax - xmin) / max(ymax - ymin, 1e-9)
    fig, axes = plt.subplots(1, len(runs), figsize=(max(4.0, min(width, 9.0)) * len(runs), 4.6), squeeze=False)
    for ax, r in zip(axes[0], runs, strict=True):
        ax.add_patch(plt.Rectangle((xmin, ymin), xmax - xmin, ymax - ymin, fill=False, lw=2, color="black"))
        for obstacle in scenario["obstacles"]:
            low = obstacle["height_m"] < scenario["height_m"]
            ax.add_patch(plt.Polygon(obstacle["polygon"], color="0.75" if low else "0.35", zorder=1))
        for k, xy in enumerate(r.paths):
            ax.plot(xy[:, 0], xy[:, 1], lw=1.2, alpha=0.6, color=plt.cm.viridis(k / max(len(r.paths) - 1, 1)))
        for pose, colour, label in ((start, "tab:green", "start"), (goal, "tab:red", "goal")):
            h = np.radians(pose[2])
            ax.annotate(
                "",
                xy=(pose[0] + 0.5 * np.cos(h), pose[1] + 0.5 * np.sin(h)),
                xytext=(pose[0], pose[1]),
                arrowprops={"arrowstyle": "->", "color": colour, "lw": 2},
                zorder=5,
            )
            ax.plot(pose[0], pose[1], "o", color=colour, zorder=5, label=label)
        ratio = f", ratio median {statistics.median(r.ratio):.2f}" if r.ratio else ""
        ax.set_title(f"{world} / {r.planner}: {r.solved}/{r.attempts} seeds{ratio}", fontsize=10)
        ax.set_xlim(xmin - 0.2, xmax + 0.2)
        ax.set_ylim(ymin - 0.2, ymax + 0.2)
        ax.set_aspect("equal")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def write_outputs(out: Path, all_runs: Sequence[Runs], table: str, config_dirs: Sequence[Path] = ()) -> None:
    """``table.md``, ``runs.csv`` and one ``<world>.png`` per world into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "table.md").write_text(table + "\n")
    rows = [row for r in all_runs for row in r.rows]
    keys = sorted({k for row in rows for k in row}, key=lambda k: (k not in ("world", "planner", "seed"), k))
    with open(out / "runs.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=keys)
        writer.writeheader()
        writer.writerows(rows)
    for world in dict.fromkeys(r.world for r in all_runs):
        draw_world(world, [r for r in all_runs if r.world == world], out / f"{world}.png", config_dirs)


def main(argv: Sequence[str] | None = None) -> int:
    """Command-line entry; returns the exit status (2 for bad arguments)."""
    parser = argparse.ArgumentParser(prog="python -m bench.plan_benchmark", description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, default=20, help="seeds 0 .. N-1 per world and planner (default 20)")
    parser.add_argument(
        "--planners", default="prm", help=f"comma-separated, of {', '.join(PLANNERS)}, ... (default prm)"
    )
    parser.add_argument("--worlds", default="", help="comma-separated (default: every scenario with a problem)")
    parser.add_argument(
        "--config-dir", action="append", default=[], type=Path, help="a users' config folder (repeatable)"
    )
    parser.add_argument("--out", type=Path, default=Path("outputs/plan_benchmark"), help="where tables and PNGs go")
    parser.add_argument("--time-limit", type=float, default=None, help="override planner.time_limit_s [s]")
    parser.add_argument("--improve-fraction", type=float, default=None, help="override planner.improve_fraction")
    parser.add_argument("--failures", action="store_true", help="list the reason of every failed run")
    args = parser.parse_args(argv)
    if args.seeds < 1:
        print("--seeds: must be >= 1", file=sys.stderr)
        return 2
    for folder in args.config_dir:
        if not (folder / "scenario").is_dir():
            print(f"--config-dir: {folder} has no scenario/ folder", file=sys.stderr)
            return 2
    overrides = {} if args.time_limit is None else {"time_limit_s": args.time_limit}
    if args.improve_fraction is not None:
        overrides["improve_fraction"] = args.improve_fraction
    worlds = [w for w in args.worlds.split(",") if w] or planning_worlds(args.config_dir)
    all_runs = []
    try:
        for world in worlds:
            for planner in [p for p in args.planners.split(",") if p]:
                all_runs.append(run(world, planner, range(args.seeds), overrides, args.config_dir))
    except ConfigError as err:
        print(str(err), file=sys.stderr)
        return 2
    except Exception as err:  # an unknown world or planner name: Hydra's "could not find" error
        if type(err).__name__ in ("MissingConfigException", "ConfigCompositionException"):
            print(str(err).splitlines()[0], file=sys.stderr)
            return 2
        raise
    table = markdown_table(all_runs)
    load = f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores" if hasattr(os, "getloadavg") else ""
    table += f"\n\n{args.seeds} seeds per world and planner; {load} at the end of the run"
    print(table)
    write_outputs(args.out, all_runs, table, args.config_dir)
    print(f"\n(table.md, runs.csv and one PNG per world in {args.out})")
    if args.failures:
        for r in all_runs:
            for line in r.failures:
                print(f"- {r.world} / {r.planner}, {line}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
