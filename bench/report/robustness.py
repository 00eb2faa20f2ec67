"""``python -m bench.report.robustness DIR [DIR ...] --out OUT``: how each method degrades with ``conditions.scale``.

Reads one or more sweeps of ``experiment=robustness`` (one per world) and writes into ``OUT``:

- ``robustness.md``: per world, method and scale the success rate, max |Δl|, the believed max |Δl|,
  the follower's RMS tracking error and the largest rod force (``rod_spring_force_max_n``, the
  load path's spring on the true Δl: `methods.conditions.rod_spring_force`) (means over the seeds
  with 95 % percentile-bootstrap intervals), and the table of breaking points: the smallest scale
  at which a method's success falls below 90 % or its mean max |Δl| passes 1 cm;
- ``fig_robustness.png`` / ``.pdf``: max |Δl|, follower error and success rate against the scale,
  one row per world, with the bootstrap bands;
- ``robustness.csv``: the per-trial rows it used (with ``conditions_scale``), so the report stands alone.

max |Δl| and the follower error are taken over the trials that reached the goal (a failed trial's
figures stop where it failed); the success rate over all of them. Trials whose planner found no
path are left out (and counted in a note): planning comes before any condition acts.
"""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from bench.results_table import ResultsError, load_results

#: The limits that define a method's breaking point.
SUCCESS_FLOOR = 0.9
LENGTH_CEILING_M = 0.01
#: Where the figure's max |Δl| axis stops [mm]: an ideal world's round-off (1e-13 mm) is drawn there as ▼.
LENGTH_FLOOR_MM = 0.1
#: The metrics summarised: their column heading and the factor from the metric's unit to the heading's.
METRICS = {
    "load_length_error_max_m": ("max |Δl| [mm]", 1e3),
    "believed_load_length_error_max_m": ("believed max |Δl| [mm]", 1e3),
    "tracking_error_follower_rms_m": ("follower RMS e [mm]", 1e3),
    "rod_spring_force_max_n": ("rod force max [N]", 1.0),
}
METHOD_NAMES = {"png": "PNG", "rrt": "RRT sampling", "mpc": "SLQ MPC"}


def load_sweeps(directories: list[Path]) -> pd.DataFrame:
    """All trials of the sweeps with their ``conditions_scale`` (from each run's composed config)."""
    tables = []
    for directory in directories:
        table = load_results(directory)
        if table.empty:
            raise ResultsError(directory, "holds no trials")
        table = table.copy()
        table["conditions_scale"] = [_scale_of(Path(d), directory) for d in table["run_dir"]]
        tables.append(table)
    out = pd.concat(tables, ignore_index=True)
    out["reached_goal"] = out["reached_goal"].astype(bool)
    return out


def without_planning_failures(table: pd.DataFrame) -> tuple[pd.DataFrame, int]:
    """The trials that got to drive: a planner that found no path (before any condition acted) is left out."""
    planning = table["failure"].astype(str).str.startswith("planning:")
    return table[~planning], int(planning.sum())


def bootstrap_mean(values: np.ndarray, rng: np.random.Generator, resamples: int = 2000) -> tuple[float, float, float]:
    """Mean and its 95 % percentile-bootstrap interval (NaN without values)."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return (float("nan"),) * 3
    means = rng.choice(values, size=(resamples, values.size), replace=True).mean(axis=1)
    return float(values.mean()), float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


def summarise(table: pd.DataFrame, seed: int = 0) -> pd.DataFrame:
    """One row per world, method and scale: success rate and the metrics' means with their intervals."""
    rng = np.random.default_rng(seed)
    rows = []
    for (world, method, scale), group in table.groupby(["scenario", "method", "conditions_scale"], sort=True):
        ok = group[group["reached_goal"]]
        row = {"scenario": world, "method": method, "conditions_scale": float(scale), "trials": len(group)}
        row["success"], row["success_low"], row["success_high"] = bootstrap_mean(
            group["reached_goal"].to_numpy(float), rng
        )
        for key in METRICS:
            values = ok[key].to_numpy(float) if key in ok else np.array([])
            row[key], row[f"{key}_low"], row[f"{key}_high"] = bootstrap_mean(values, rng)
        rows.append(row)
    return pd.DataFrame(rows)


def breaking_points(summary: pd.DataFrame) -> pd.DataFrame:
    """Per world and method, the smallest scale where success < 90 % or mean max |Δl| > 1 cm (NaN: none)."""
    rows = []
    for (world, method), group in summary.groupby(["scenario", "method"], sort=True):
        group = group.sort_values("conditions_scale")
        broken = (group["success"] < SUCCESS_FLOOR) | ~(group["load_length_error_max_m"] <= LENGTH_CEILING_M)
        first = group.loc[broken, "conditions_scale"]
        reason = ""
        if not first.empty:
            at = group.loc[broken].iloc[0]
            reason = (f"success {at['success']:.0%}" if at["success"] < SUCCESS_FLOOR
                      else f"max |Δl| {at['load_length_error_max_m'] * 1e3:.1f} mm")
        rows.append({"scenario": world, "method": method,
                     "breaking_scale": float(first.iloc[0]) if not first.empty else float("nan"), "why": reason})
    return pd.DataFrame(rows)


def figure(summary: pd.DataFrame):
    """Max |Δl|, follower error and success against the scale, one row of panels per world.

    The scales sit evenly on the x axis, each labelled with its value (they double from 0.5, and 0
    has no place on a log axis): read the curves point by point, not as a function of a linear x.
    A max |Δl| below `LENGTH_FLOOR_MM` (the ideal world's round-off) is drawn on the floor as ▼.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    worlds = sorted(summary["scenario"].unique())
    scales = sorted(float(x) for x in summary["conditions_scale"].unique())
    position = {scale: i for i, scale in enumerate(scales)}
    panels = [("load_length_error_max_m", "max |Δl| [mm]", 1e3), ("tracking_error_follower_rms_m",
              "follower RMS e [mm]", 1e3), ("success", "success rate", 1.0)]
    fig, axes = plt.subplots(len(worlds), 3, figsize=(10, 2.6 * len(worlds)), squeeze=False, constrained_layout=True)
    for r, world in enumerate(worlds):
        for c, (key, label, factor) in enumerate(panels):
            ax = axes[r][c]
            floor = LENGTH_FLOOR_MM if key == "load_length_error_max_m" else -np.inf
            for method, group in summary[summary["scenario"] == world].groupby("method", sort=True):
                g = group.sort_values("conditions_scale")
                x = np.array([position[float(v)] for v in g["conditions_scale"]])
                y = np.maximum(g[key].to_numpy(float) * factor, floor)
                line, = ax.plot(x, y, marker="o", ms=3, label=METHOD_NAMES.get(method, method))
                ax.fill_between(x, np.maximum(g[f"{key}_low"] * factor, floor),
                                np.maximum(g[f"{key}_high"] * factor, floor), alpha=0.2, color=line.get_color())
                below = g[key].to_numpy(float) * factor < floor
                ax.plot(x[below], y[below], ls="none", marker="v", ms=6, color=line.get_color())
            if key == "load_length_error_max_m":
                ax.axhline(LENGTH_CEILING_M * 1e3, color="grey", lw=0.8, ls="--")
                ax.set_yscale("log")
                ax.set_ylim(bottom=0.5 * LENGTH_FLOOR_MM)
                ax.text(0.02, 0.02, f"▼ below {LENGTH_FLOOR_MM:g} mm (round-off)", transform=ax.transAxes, fontsize=7,
                        va="bottom")
            if key == "success":
                ax.axhline(SUCCESS_FLOOR, color="grey", lw=0.8, ls="--")
                ax.set_ylim(-0.05, 1.05)
            ax.set_xticks(range(len(scales)), [f"{v:g}" for v in scales])
            ax.set_xlim(-0.3, len(scales) - 0.7)
            ax.set_xlabel("conditions.scale")
            ax.set_ylabel(label)
            ax.set_title(world, fontsize=9)
    axes[0][1].legend(fontsize=8, loc="upper left")
    return fig


def to_markdown(summary: pd.DataFrame, breaks: pd.DataFrame, dirs: list[Path], table: pd.DataFrame) -> str:
    """The report's text: the breaking points, then the curves as numbers."""
    seeds = sorted(table["seed"].unique())
    lines = ["# Robustness: the methods under `conditions=lab`, scaled", "",
             f"Sweeps: {', '.join(f'`{d}`' for d in dirs)}; {len(table)} trials, seeds "
             f"{seeds[0]}-{seeds[-1]} ({len(seeds)}). Means over the seeds with 95 % percentile-bootstrap "
             "intervals; the errors over the trials that reached the goal, the success over all.", "",
             "## Breaking points", "",
             f"The smallest `conditions.scale` at which success falls below {SUCCESS_FLOOR:.0%} or the mean max "
             f"|Δl| passes {LENGTH_CEILING_M * 1e3:.0f} mm (`-`: not within the scales run).", "",
             "| world | method | breaking scale | why |", "|:--|:--|--:|:--|"]
    for _, b in breaks.iterrows():
        scale = "-" if np.isnan(b["breaking_scale"]) else f"{b['breaking_scale']:g}"
        lines.append(f"| {b['scenario']} | {METHOD_NAMES.get(b['method'], b['method'])} | {scale} | {b['why']} |")
    lines += ["", "## Against the scale", ""]
    head = "| world | method | scale | success | " + " | ".join(label for label, _ in METRICS.values()) + " |"
    lines += [head, "|:--|:--|--:|--:|" + "--:|" * len(METRICS)]
    for _, s in summary.iterrows():
        cells = [f"{s['success'] * s['trials']:.0f}/{s['trials']}"]
        for key, (_, f) in METRICS.items():
            cells.append("-" if key not in s or np.isnan(s[key]) else
                         f"{s[key] * f:.3g} [{s[f'{key}_low'] * f:.3g}, {s[f'{key}_high'] * f:.3g}]")
        lines.append(f"| {s['scenario']} | {METHOD_NAMES.get(s['method'], s['method'])} | {s['conditions_scale']:g} | "
                     + " | ".join(cells) + " |")
    paired = paired_with(table, "png")
    if not paired.empty:
        lines += ["", "## Paired with PNG, seed by seed", "",
                  "max |Δl| of each method minus PNG's on the same seed (same world, same scale, both reached "
                  "the goal): mean and 95 % bootstrap interval, and on how many seeds the method was the worse.", "",
                  "| world | scale | method | seeds | mean difference [mm] | worse on |", "|:--|--:|:--|--:|--:|--:|"]
        for _, p in paired.iterrows():
            name = METHOD_NAMES.get(p["method"], p["method"])
            lines.append(f"| {p['scenario']} | {p['conditions_scale']:g} | {name} "
                         f"| {p['seeds']} | {p['mean'] * 1e3:+.2f} [{p['low'] * 1e3:+.2f}, {p['high'] * 1e3:+.2f}] "
                         f"| {p['worse']}/{p['seeds']} |")
    failures = table.loc[~table["reached_goal"], "failure"].astype(str)
    if not failures.empty:
        kinds = failures.map(failure_kind).value_counts()
        lines += ["", "Failed trials by kind: " + ", ".join(f"{k} ({v})" for k, v in kinds.items()) + "."]
    return "\n".join(lines) + "\n"


def failure_kind(failure: str) -> str:
    """A failure's reason with its numbers taken out, so like failures count together."""
    return re.sub(r"[-+]?\d+(\.\d+)?", "#", failure.split(" (")[0]).strip()


def paired_with(table: pd.DataFrame, reference: str, seed: int = 1) -> pd.DataFrame:
    """Per world, scale and method, max |Δl| minus the reference's on the same seeds (both successful)."""
    rng = np.random.default_rng(seed)
    key = "load_length_error_max_m"
    ok = table[table["reached_goal"]]
    rows = []
    for (world, scale), group in ok.groupby(["scenario", "conditions_scale"], sort=True):
        ref = group[group["method"] == reference].set_index("seed")[key]
        for method, rows_m in group[group["method"] != reference].groupby("method", sort=True):
            other = rows_m.set_index("seed")[key]
            seeds = sorted(set(ref.index) & set(other.index))
            if not seeds:
                continue
            diff = (other.loc[seeds] - ref.loc[seeds]).to_numpy(float)
            mean, low, high = bootstrap_mean(diff, rng)
            rows.append({"scenario": world, "conditions_scale": float(scale), "method": method, "seeds": len(seeds),
                         "mean": mean, "low": low, "high": high, "worse": int((diff > 0).sum())})
    return pd.DataFrame(rows)


def build(dirs: list[Path], out_dir: Path, formats: tuple[str, ...] = ("png", "pdf")) -> list[Path]:
    """Write the robustness report of ``dirs`` into ``out_dir``; return the files written."""
    table, unplanned = without_planning_failures(load_sweeps(dirs))
    summary = summarise(table)
    breaks = breaking_points(summary)
    out_dir.mkdir(parents=True, exist_ok=True)
    files = [out_dir / "robustness.md", out_dir / "robustness.csv"]
    text = to_markdown(summary, breaks, dirs, table)
    if unplanned:
        text += (f"\n{unplanned} trial(s) whose planner found no path (the PRM's time limit on a loaded machine; "
                 "before any condition acts) are left out of every figure above.\n")
    files[0].write_text(text)
    keep = ["scenario", "method", "conditions_scale", "seed", "reached_goal", "failure", *METRICS,
            "tracking_error_leader_rms_m", "duration_s", "link_messages_lost", "link_hold_events", "run_dir"]
    table[[c for c in keep if c in table]].to_csv(files[1], index=False)
    fig = figure(summary)
    for fmt in formats:
        path = out_dir / f"fig_robustness.{fmt}"
        fig.savefig(path, dpi=150)
        files.append(path)
    return files


def main(argv: list[str] | None = None) -> int:
    """Parse the command line and build the report (exit 2 on a directory without results)."""
    parser = argparse.ArgumentParser(prog="python -m bench.report.robustness", description=__doc__.splitlines()[0])
    parser.add_argument("dirs", type=Path, nargs="+", help="sweep directories of experiment=robustness")
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    args = parser.parse_args(argv)
    try:
        files = build(args.dirs, args.out)
    except ResultsError as exc:
        print(f"bench.report.robustness: {exc}", file=sys.stderr)
        return 2
    print(f"bench.report.robustness: -> {args.out} ({', '.join(p.name for p in files)})")
    return 0


def _scale_of(run_dir: Path, sweep_dir: Path) -> float:
    """``conditions.scale`` of a run, from its ``.hydra/config.yaml`` (1.0 when it has none)."""
    path = run_dir if run_dir.is_absolute() else Path.cwd() / run_dir
    if not path.is_dir():
        path = sweep_dir / run_dir.name
    try:
        config = yaml.safe_load((path / ".hydra" / "config.yaml").read_text())
    except OSError as exc:
        raise ResultsError(path, f"has no readable .hydra/config.yaml ({exc.strerror})") from None
    return float((config.get("conditions") or {}).get("scale", 1.0))


if __name__ == "__main__":
    sys.exit(main())
