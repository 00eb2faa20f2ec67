"""The paper-style results table: per method (and other swept choice), mean ± std over seeds.

`summarise` turns the sweep's table (one row per trial) into one row per group; `to_markdown`
and `to_latex` (booktabs) render it. Statistics are over the successful trials of each group by
default (a failed trial's errors and duration describe a run that did not reach the goal); the
success rate counts every trial, and `failures` lists the failed ones with their reasons.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from bench.results_table import CHOICE_GROUPS, SWEPT_KEYS, override_columns

__all__ = [
    "METRICS",
    "TableMetric",
    "failures",
    "group_columns",
    "group_keys",
    "is_missing",
    "method_label",
    "order_groups",
    "pooled_groups",
    "rows_of",
    "success_mask",
    "summarise",
    "tex_escape",
    "tex_powers",
    "to_latex",
    "to_markdown",
]


@dataclass(frozen=True)
class TableMetric:
    """One metric column of the table.

    Attributes:
        column: Name in the results table (SI units).
        label: Column header (plain text).
        latex: Column header in LaTeX.
        scale: Factor from the stored SI value to the displayed unit.
    """

    column: str
    label: str
    latex: str
    scale: float = 1.0


METRICS: tuple[TableMetric, ...] = (
    TableMetric("load_length_error_max_m", "max abs Δl [mm]", r"$\max|\Delta l|$ [mm]", 1e3),
    TableMetric("load_length_error_rms_m", "RMS Δl [mm]", r"RMS $\Delta l$ [mm]", 1e3),
    TableMetric("tracking_error_leader_rms_m", "leader RMS e [mm]", r"leader RMS $e$ [mm]", 1e3),
    TableMetric("tracking_error_follower_rms_m", "follower RMS e [mm]", r"follower RMS $e$ [mm]", 1e3),
    TableMetric("rod_spring_force_max_n", "rod force max [N]", r"rod force max [N]"),
    TableMetric("duration_s", "time to goal [s]", r"time to goal [s]"),
    TableMetric("stop_events", "stops", r"stops"),
    TableMetric("control_time_mean_s", "control time [ms]", r"control [ms]", 1e3),
)

_METHOD_LABELS = {"png": "PNG", "rrt": "RRT sampling", "mpc": "SLQ MPC"}
_METHOD_ORDER = ("png", "rrt", "mpc")


def method_label(method: object) -> str:
    """Display name of a method choice (the paper's names for png, rrt, mpc)."""
    return _METHOD_LABELS.get(str(method), str(method))


def group_columns(table: pd.DataFrame, *, pool: bool = False) -> list[str]:
    """``method`` and every other choice group, trial-wide key or swept key that takes more than one value.

    Args:
        table: Results, one row per trial.
        pool: Leave out the keys the overrides swept (``method.q_weight``): pool their values.
    """
    columns = []
    swept = [] if pool else override_columns(table)
    for group in dict.fromkeys((*CHOICE_GROUPS, *SWEPT_KEYS, *swept)):
        if group not in table.columns:
            continue
        if group == "method" or table[group].dropna().nunique() > 1:
            columns.append(group)
    return columns


def pooled_groups(table: pd.DataFrame, columns: Sequence[str]) -> list[tuple[tuple, list[str]]]:
    """Groups whose trials differ in more than the seed: (group key, their distinct config digests).

    Trials without a ``config_digest`` (older tables) are not judged.
    """
    if "config_digest" not in table.columns:
        return []
    out = []
    for key in group_keys(table, columns):
        rows = rows_of(table, dict(zip(columns, key, strict=True)))
        digests = sorted({str(d) for d in rows["config_digest"].dropna()})
        if len(digests) > 1:
            out.append((key, digests))
    return out


def order_groups(keys: Sequence[tuple], columns: Sequence[str]) -> list[tuple]:
    """Sort group keys: methods in the paper's order (png, rrt, mpc, then others), then the rest."""

    def key(k: tuple) -> tuple:
        out = []
        for column, value in zip(columns, k, strict=True):
            if column == "method" and str(value) in _METHOD_ORDER:
                out.append((0, _METHOD_ORDER.index(str(value)), ""))
            else:
                out.append((1, 0, str(value)))
        return tuple(out)

    return sorted(keys, key=key)


def group_keys(table: pd.DataFrame, columns: Sequence[str]) -> list[tuple]:
    """The groups of ``table`` by ``columns``, in `order_groups` order; NaN (a choice not recorded) is one group."""
    if not columns:
        return [()]
    found = [k if isinstance(k, tuple) else (k,) for k, _ in table.groupby(list(columns), dropna=False, sort=False)]
    return order_groups(found, columns)


def rows_of(table: pd.DataFrame, choice: dict[str, object]) -> pd.DataFrame:
    """The rows of ``table`` whose columns take the values of ``choice`` (NaN or None matches a missing value)."""
    mask = pd.Series(True, index=table.index)
    for column, value in choice.items():
        mask &= table[column].isna() if is_missing(value) else table[column] == value
    return table[mask]


def is_missing(value: object) -> bool:
    """Whether a table cell holds no value (None or NaN)."""
    return value is None or (isinstance(value, float) and math.isnan(value))


def success_mask(table: pd.DataFrame) -> pd.Series:
    """True for each trial that reached its goal without a failure."""
    ok = pd.Series(True, index=table.index)
    if "failure" in table.columns:
        ok &= table["failure"].isna()
    if "reached_goal" in table.columns:
        ok &= table["reached_goal"].fillna(False).astype(bool)
    return ok


def summarise(table: pd.DataFrame, columns: Sequence[str], *, include_failed: bool = False) -> pd.DataFrame:
    """One row per group: trial and success counts, mean and std of each metric.

    Args:
        table: Results, one row per trial.
        columns: Group columns (see `group_columns`).
        include_failed: Average over every trial instead of the successful ones.

    Returns:
        Columns: the group columns, ``trials``, ``successes``, and for each metric of `METRICS`
        present ``<column>_mean``, ``<column>_std`` (NaN with fewer than two values) and
        ``<column>_n``, in displayed units.
    """
    table = table.copy()
    table["_ok"] = success_mask(table)
    keys = list(columns)
    if not keys:
        table["_all"] = "all"
        keys = ["_all"]
    rows = []
    for key in group_keys(table, keys):
        g = rows_of(table, dict(zip(keys, key, strict=True)))
        row: dict[str, object] = dict(zip(keys, key, strict=True))
        row["trials"] = len(g)
        row["successes"] = int(g["_ok"].sum())
        sample = g if include_failed else g[g["_ok"]]
        for m in METRICS:
            if m.column not in table.columns:
                continue
            values = pd.to_numeric(sample[m.column], errors="coerce").dropna().to_numpy(dtype=float) * m.scale
            row[f"{m.column}_mean"] = float(np.mean(values)) if len(values) else math.nan
            row[f"{m.column}_std"] = float(np.std(values, ddof=1)) if len(values) > 1 else math.nan
            row[f"{m.column}_n"] = len(values)
        rows.append(row)
    return pd.DataFrame(rows)


def failures(table: pd.DataFrame, columns: Sequence[str]) -> pd.DataFrame:
    """The failed trials: group columns, seed, reason and run directory."""
    failed = table[~success_mask(table)]
    keep = [c for c in (*columns, "seed", "failure", "run_subdir", "run_dir") if c in failed.columns]
    out = failed[keep].copy()
    if "failure" in out.columns:
        out["failure"] = out["failure"].fillna("did not reach the goal")
    else:
        out["failure"] = "did not reach the goal"
    return out.reset_index(drop=True)


def _decimals(mean: float, std: float) -> int:
    """Two significant digits of the std and at most four of the mean (three without std), 0-4 decimals."""
    if std == 0 and math.isfinite(mean) and float(mean).is_integer():
        return 0
    candidates = []
    if math.isfinite(std) and std > 0:
        candidates.append(1 - math.floor(math.log10(std)))
    if math.isfinite(mean) and mean != 0:  # four significant digits beside a std, three alone
        candidates.append((3 if candidates else 2) - math.floor(math.log10(abs(mean))))
    if not candidates:
        return 1
    return int(min(max(min(candidates), 0), 4))


def _cell(row: pd.Series, metric: TableMetric, pm: str) -> str:
    mean = row.get(f"{metric.column}_mean", math.nan)
    std = row.get(f"{metric.column}_std", math.nan)
    if mean is None or not math.isfinite(float(mean)):
        return "–"
    mean, std = float(mean), float(std) if std is not None else math.nan
    if math.isfinite(std) and std <= 1e-9 * abs(mean):  # identical trials (a deterministic method): say so
        d = 0 if mean.is_integer() else _decimals(mean, math.nan)
        text = f"{mean:.1e}" if mean != 0 and abs(mean) < 1e-3 else f"{mean:.{d}f}"
        return f"{text}{pm}0"
    if mean != 0 and abs(mean) < 1e-3:  # too small for fixed decimals: keep two significant digits
        return f"{mean:.1e}" if not math.isfinite(std) else f"{mean:.1e}{pm}{std:.1e}"
    if not math.isfinite(std) and mean.is_integer():
        return f"{mean:.0f}"
    d = _decimals(mean, std)
    if not math.isfinite(std):
        return f"{mean:.{d}f}"
    return f"{mean:.{d}f}{pm}{std:.{d}f}"


def _group_label(row: pd.Series, columns: Sequence[str]) -> list[str]:
    out = []
    for c in columns:
        value = row[c]
        out.append(method_label(value) if c == "method" else str(value))
    return out


def _present(summary: pd.DataFrame) -> list[TableMetric]:
    return [m for m in METRICS if f"{m.column}_mean" in summary.columns]


def to_markdown(summary: pd.DataFrame, columns: Sequence[str]) -> str:
    """The summary as a GitHub Markdown table (values as mean ± std)."""
    metrics = _present(summary)
    headers = [*columns, "success", *(m.label for m in metrics)]
    lines = ["| " + " | ".join(headers) + " |",
             "|" + "|".join([":--"] * len(columns) + ["--:"] * (1 + len(metrics))) + "|"]
    for _, row in summary.iterrows():
        cells = [*_group_label(row, columns), f"{row['successes']}/{row['trials']}"]
        cells += [_cell(row, m, " ± ") for m in metrics]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def tex_escape(text: str) -> str:
    """``text`` with LaTeX's special characters escaped."""
    for char, repl in (("\\", r"\textbackslash{}"), ("&", r"\&"), ("%", r"\%"), ("_", r"\_"), ("#", r"\#"),
                       ("$", r"\$"), ("{", r"\{"), ("}", r"\}")):
        text = text.replace(char, repl)
    return text


def tex_powers(text: str) -> str:
    r"""``3.3e-13`` as ``3.3\times10^{-13}``: an ``e`` in math mode would typeset as a variable."""
    return re.sub(r"(\d(?:\.\d+)?)e([+-]?)0*(\d+)", lambda m: f"{m[1]}\\times10^{{{m[2].lstrip('+')}{m[3]}}}", text)


def to_latex(summary: pd.DataFrame, columns: Sequence[str], *, caption: str, label: str = "tab:results") -> str:
    r"""The summary as a LaTeX ``table`` with a booktabs ``tabular`` (needs ``\usepackage{booktabs}``)."""
    metrics = _present(summary)
    spec = "l" * len(columns) + "r" * (1 + len(metrics))
    headers = [tex_escape(c) for c in columns] + ["success"] + [m.latex for m in metrics]
    lines = [
        r"\begin{table*}[t]",
        r"  \centering",
        f"  \\caption{{{tex_escape(caption)}}}",
        f"  \\label{{{label}}}",
        f"  \\begin{{tabular}}{{{spec}}}",
        r"    \toprule",
        "    " + " & ".join(headers) + r" \\",
        r"    \midrule",
    ]
    for _, row in summary.iterrows():
        cells = [tex_escape(v) for v in _group_label(row, columns)]
        cells.append(f"{row['successes']}/{row['trials']}")
        for m in metrics:
            text = tex_powers(_cell(row, m, r" \pm "))
            cells.append(f"${text}$" if text != "–" else "--")
        lines.append("    " + " & ".join(cells) + r" \\")
    lines += [r"    \bottomrule", r"  \end{tabular}", r"\end{table*}"]
    return "\n".join(lines) + "\n"
