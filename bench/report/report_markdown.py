"""The ``results.md`` text and the ``results.tex`` caption of a report."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import pandas as pd

from bench.report import paired_comparison
from bench.report.report_groups import seed_values
from bench.report.tables import METRICS, is_missing, method_label, to_markdown
from bench.results_table import CHOICE_GROUPS

if TYPE_CHECKING:
    from bench.report.report_builder import Report


def table_caption(include_failed: bool, table: pd.DataFrame) -> str:
    """The results table's caption: what is averaged over which trials."""
    sample = "all trials" if include_failed else "successful trials"
    seeds = seed_values(table)
    seed_text = f"{len(seeds)} seed{'s' if len(seeds) != 1 else ''}" if seeds else "the trials"
    return (f"Mean and standard deviation over {seed_text} ({sample}) of the maximum and RMS load-length "
            "error, the RMS end-effector tracking error of leader and follower, the time to goal, the number "
            "of sync stops and the mean control compute time per step; success = successful / all trials.")


def _fixed_choices(table: pd.DataFrame, columns: Sequence[str]) -> str:
    fixed = []
    for group in CHOICE_GROUPS:
        if group in table.columns and group not in columns:
            values = [v for v in table[group].dropna().unique() if str(v) != "None"]
            if len(values) == 1:
                fixed.append(f"{group}={values[0]}")
    return ", ".join(fixed) if fixed else "none recorded"


def markdown(table: pd.DataFrame, columns: Sequence[str], summary: pd.DataFrame, failed: pd.DataFrame,
             report: Report, include_failed: bool, base: Path) -> str:
    """The report's Markdown: the trials, the table, the figures, the notes."""
    seeds = seed_values(table)
    lines = [
        f"# Results of `{base.name or base}`",
        "",
        f"{len(table)} trial{'s' if len(table) != 1 else ''}, {report.failed} failed; seeds: {_seed_text(seeds)}; "
        f"fixed choices: {_fixed_choices(table, columns)}.",
        "",
        f"Mean ± std over the {'trials' if include_failed else 'successful trials'} of each group "
        "(std needs two trials); errors in millimetres, control time per step in milliseconds.",
        "",
        to_markdown(summary, columns),
    ]
    if "method" in table.columns and "mpc" in set(table["method"].dropna().astype(str)):
        lines += ["SLQ MPC has no leader and no follower: its leader / follower columns are robot1 / robot2.", ""]
    if report.comparison is not None and not report.comparison.empty and report.reference is not None:
        ref = method_label(report.reference)
        pairs = [int(n) for n in report.comparison["pairs"] if n > 0]
        fewest = min(pairs) if pairs else 0
        lines += [
            f"## Paired comparison with {ref}",
            "",
            f"Each method against {ref} on the seeds both ran successfully: the mean of the per-seed "
            "differences (method − reference), a percentile bootstrap 95 % interval of that mean (10 000 "
            "resamples), and the two-sided Wilcoxon signed-rank p-value, also Holm-adjusted over this table. "
            "*exact*: neither method varies over the seeds, so the difference is one number and there is "
            "nothing to test. Differences and spreads up to "
            f"{paired_comparison.ROUND_OFF:g} of the unit (a picometre for lengths in mm) are round-off and "
            "count as zero. A small p says the difference has the same sign on (nearly) every seed, not that "
            "it matters: read it beside the mean difference and the metric's size."
            + (f" With {fewest} pairs no p can be below {paired_comparison.smallest_p(fewest):.2g}."
               if 0 < fewest < 10 else ""),
            "",
            paired_comparison.to_markdown(report.comparison, columns, report.reference),
        ]
    if len(failed):
        lines += ["## Failed trials", "", "| " + " | ".join([*columns, "seed", "reason", "run"]) + " |",
                  "|" + "|".join(["--"] * (len(columns) + 3)) + "|"]
        for _, row in failed.iterrows():
            group = [method_label(row[c]) if c == "method" else str(row[c]) for c in columns]
            seed = "" if is_missing(row.get("seed")) else str(int(row["seed"]))
            reason = str(row["failure"]).replace("|", "/") + (f" ({row['note']})" if row.get("note") else "")
            subdir = row.get("run_subdir")
            run = str(subdir if subdir and subdir != "." else row.get("run_dir") or "")  # "." for a run dir itself
            lines.append("| " + " | ".join([*group, seed, reason, run]) + " |")
        lines.append("")
    figure_files = sorted({p.stem for p in report.files if p.suffix == ".png"})
    if figure_files:
        lines += ["## Figures", ""]
        if report.seed_shown is not None:
            lines += [f"Per-run figures show {report.stamp or f'seed {report.seed_shown}'}.", ""]
        captions = {
            "fig_load_length": "Distance l(t) between the end effectors against the rod's length (Fig. 6); "
                               "grey: a robot held by the sync policy.",
            "fig_tracking_error": "End-effector tracking error of both robots (Fig. 7).",
            "fig_velocities": "Commanded (solid) and measured (dotted) v and ω of both robots (Figs. 8, 9).",
            "fig_joint_angles": "Joint angles of robot1 and robot2 (Fig. 10).",
            "fig_paths_top": "End-effector paths from above, one panel per run, with the path's exact geometry, "
                             "the waypoints, T_a as tracked and the obstacles, planned again from each run's "
                             "config; right: the neighbourhood of the run's largest tracking error (red square). "
                             "Each base starts behind its first waypoint by the arm's nominal reach offset (the "
                             "centre of the disc the arm reaches with the gripper horizontal, 0.19 m ahead of "
                             "the base), so that its gripper starts on the waypoint.",
            "fig_load_length_box": "Load-length error over seeds.",
        }
        for stem in ("fig_load_length", "fig_tracking_error", "fig_velocities", "fig_joint_angles",
                     "fig_paths_top", "fig_load_length_box"):
            if stem in figure_files:
                lines += [f"![{captions[stem]}]({stem}.png)", "", captions[stem], ""]
    if report.notes:
        lines += ["## Notes", "", *(f"- {n}" for n in report.notes), ""]
    commits = sorted({str(c) for c in table.get("git_commit", pd.Series(dtype=object)).dropna()})
    if commits:
        lines += [f"Git commit{'s' if len(commits) > 1 else ''}: {', '.join(c[:12] for c in commits)}.", ""]
    metrics_present = [m.column for m in METRICS if m.column in table.columns]
    lines += [f"Metrics: {', '.join(metrics_present)}.", ""]
    return "\n".join(lines)


def _seed_text(seeds: list[int]) -> str:
    if not seeds:
        return "none recorded"
    if seeds == list(range(seeds[0], seeds[-1] + 1)) and len(seeds) > 2:
        return f"{seeds[0]}–{seeds[-1]}"
    return ", ".join(map(str, seeds))
