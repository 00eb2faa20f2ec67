"""Turn a sweep (or one run) into ``report/``: the paper-style table and figures."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from bench.report import figures, paired_comparison
from bench.report.report_groups import (
    MAX_FIGURE_GROUPS,
    config_difference,
    error_box_groups,
    failure_note,
    figure_runs,
    figure_stamp,
    group_label,
    rod_length,
)
from bench.report.report_markdown import markdown, table_caption
from bench.report.run_data import log_cut_note, resolve_run_dir
from bench.report.tables import (
    failures,
    group_columns,
    group_keys,
    order_groups,
    pooled_groups,
    summarise,
    to_latex,
)
from bench.results_table import ResultsError, load_results, read_table_file

__all__ = ["MAX_FIGURE_GROUPS", "NoResultsError", "Report", "build_report"]


class NoResultsError(ResultsError):
    """The directory holds no trial results at all."""


@dataclass
class Report:
    """What `build_report` wrote.

    Attributes:
        out_dir: The ``report/`` directory.
        files: Every file written.
        trials: Number of trials in the table.
        failed: Number of failed trials.
        seed_shown: Seed of the runs in the per-run figures (``None`` without figures).
        reference: Method the paired comparison is against (``None`` without one).
        notes: Things the reader should know (skipped figures, missing time series).
        summary: The per-group table that was rendered.
        comparison: The paired comparison that was rendered (empty without one).
    """

    out_dir: Path
    files: list[Path] = field(default_factory=list)
    trials: int = 0
    failed: int = 0
    seed_shown: int | None = None
    reference: str | None = None
    comparison: pd.DataFrame | None = None
    notes: list[str] = field(default_factory=list)
    summary: pd.DataFrame | None = None
    stamp: str = ""


def build_report(
    source: Path,
    *,
    out_dir: Path | None = None,
    seed: int | None = None,
    include_failed: bool = False,
    formats: Sequence[str] = ("png", "pdf"),
    reference: str | None = None,
    pool: bool = False,
) -> Report:
    """Write ``results.md``, ``results.tex`` (and ``comparison.tex``), the per-trial table and the figures.

    Args:
        source: Sweep directory (Hydra multirun dir, with ``rows/`` or numbered run dirs), a run
            directory, a directory holding ``results.parquet``, or such a table file.
        out_dir: Where to write; ``<source dir>/report`` when ``None``.
        seed: Seed whose runs the per-run figures show; by default the smallest seed for which
            every group has a successful run (else the smallest seed).
        include_failed: Average the table over failed trials too.
        formats: Figure file formats.
        reference: Method the others are compared with seed by seed (`paired_comparison`);
            by default ``png`` if the sweep has it, else the first method in the paper's order.
        pool: Pool trials that differ in more than the seed (the keys the overrides swept, and
            configs that differ in keys no column records) instead of refusing to.

    Raises:
        NoResultsError: ``source`` holds no trial results.
        ResultsError: A results file is truncated or corrupt, or, without ``pool``, a group
            would pool trials whose configs differ in more than the seed.
    """
    source = Path(source)
    if not source.exists():
        raise ResultsError(source, "does not exist")
    if source.is_file() and source.name == "metrics.json":
        source = source.parent  # a run's metrics: report on its run directory
    if source.is_file():
        if source.suffix not in (".parquet", ".csv"):
            raise ResultsError(source, "is not a results table: give a sweep or run directory, or a .parquet/.csv")
        base = source.parent
        table = read_table_file(source)
    else:
        base = source
        table = load_results(source)
    if table.empty:
        raise NoResultsError(source, "no trial results here (no rows/, results.parquet, results.csv, "
                                     "or run directory with metrics.json or .hydra/)")
    incomplete = table["failure"].astype(str).str.startswith("incomplete") if "failure" in table.columns else None
    if incomplete is not None and bool(incomplete.all()):
        notes = []
        for _, row in table.head(3).iterrows():
            run_dir = resolve_run_dir(row, base)
            cut = log_cut_note(run_dir) if run_dir is not None else None
            notes.append(f"{run_dir or row.get('run_dir')}" + (f" ({cut})" if cut else ""))
        more = f" and {len(table) - 3} more" if len(table) > 3 else ""
        raise NoResultsError(source, "no finished trial: every run ended before writing metrics.json: "
                                     + "; ".join(notes) + more)
    columns = group_columns(table, pool=pool)
    notes: list[str] = []
    mixed = pooled_groups(table, columns)
    if mixed and not pool:
        key, _ = mixed[0]
        differ = config_difference(table, columns, key, base)
        raise ResultsError(source, f"{group_label(key, columns)}: its trials differ in more than the seed ({differ}); "
                                   "a report pools seeds only: report each configuration apart, or pass --pool")
    for key, digests in mixed:
        notes.append(f"{group_label(key, columns)}: pools {len(digests)} configurations (--pool): "
                     f"{config_difference(table, columns, key, base)}")
    chosen_reference, comparison = _comparison(table, columns, reference, notes, source)
    out = Path(out_dir) if out_dir is not None else base / "report"
    out.mkdir(parents=True, exist_ok=True)
    report = Report(out_dir=out, trials=len(table), reference=chosen_reference, comparison=comparison, notes=notes)
    summary = summarise(table, columns, include_failed=include_failed)
    report.summary = summary
    failed = failures(table, columns)
    report.failed = len(failed)
    failed["note"] = [failure_note(row, base) for _, row in failed.iterrows()]
    for _, row in failed[failed["note"] != ""].iterrows():
        report.notes.append(f"{row.get('run_subdir') or row.get('run_dir')}: {row['failure']}; {row['note']}")

    # one colour map for all figures
    colours = figures.group_colours([group_label(k, columns) for k in group_keys(table, columns)])
    runs, chosen = figure_runs(table, columns, base, seed, report.notes)
    report.seed_shown = chosen if runs else None
    if runs:
        rod = rod_length(runs[0])
        world = next((r.world for r in runs if r.world is not None), None)
        stamp = figure_stamp(table, columns, chosen)
        report.stamp = stamp
        report.files += figures.save_figure(figures.load_length_figure(runs, rod, colours, stamp), out,
                                            "fig_load_length", formats)
        report.files += figures.save_figure(figures.tracking_error_figure(runs, stamp), out, "fig_tracking_error",
                                            formats)
        report.files += figures.save_figure(figures.velocity_figure(runs, stamp), out, "fig_velocities", formats)
        report.files += figures.save_figure(figures.joint_angle_figure(runs, stamp), out, "fig_joint_angles", formats)
        report.files += figures.save_figure(figures.paths_figure(runs, world, colours, stamp), out, "fig_paths_top",
                                            formats)
    box_groups = error_box_groups(table, columns, include_failed)
    shown = {g[0] for g in box_groups}
    for label in (group_label(k, columns) for k in group_keys(table, columns)):
        if label not in shown:
            report.notes.append(f"fig_load_length_box: {label} has no successful trial to show (--include-failed)")
    if box_groups:
        report.files += figures.save_figure(figures.load_length_box_figure(box_groups, colours), out,
                                            "fig_load_length_box", formats)

    table_csv, table_parquet = out / "results.csv", out / "results.parquet"
    table.to_csv(table_csv, index=False)  # the per-trial table, so that the report directory stands alone
    table.to_parquet(table_parquet, index=False)
    md = out / "results.md"
    md.write_text(markdown(table, columns, summary, failed, report, include_failed, base))
    tex = out / "results.tex"
    tex.write_text(to_latex(summary, columns, caption=table_caption(include_failed, table)))
    written = [md, tex]
    paired_tex = out / "comparison.tex"
    if report.comparison is not None and not report.comparison.empty and report.reference is not None:
        paired_tex.write_text(paired_comparison.to_latex(report.comparison, columns, report.reference))
        written.append(paired_tex)
    else:
        paired_tex.unlink(missing_ok=True)  # an earlier report's comparison would no longer match
    report.files = [*written, table_csv, table_parquet, *report.files]
    return report


# --- helpers -----------------------------------------------------------------------------------------


def _comparison(table: pd.DataFrame, columns: Sequence[str], reference: str | None,
                notes: list[str], source: Path) -> tuple[str | None, pd.DataFrame]:
    """The paired comparison against ``reference`` (or the default), with a note when there is none.

    Raises:
        ResultsError: ``reference`` was given but no trial ran that method.
    """
    methods = [str(m) for m in table["method"].dropna().unique()] if "method" in table.columns else []
    if reference is not None and reference not in methods:
        raise ResultsError(source, f"no trial of method {reference!r} to compare with (--reference); "
                                   f"methods here: {', '.join(methods) or 'none recorded'}")
    if reference is None:
        if len(methods) < 2 or "seed" not in table.columns:
            return None, pd.DataFrame()
        reference = "png" if "png" in methods else order_groups([(m,) for m in methods], ["method"])[0][0]
    comparison = paired_comparison.compare_paired(table, columns, reference)
    if comparison.empty:
        notes.append(f"paired comparison: no seed on which another method and {reference!r} both succeeded")
    return reference, comparison
