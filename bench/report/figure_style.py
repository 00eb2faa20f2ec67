"""Shared style and layout of the report's figures: column size, colours, panels, legends, saving.

Every figure is sized for one column of a two-column paper (3.5 in wide, 8 pt text) and saved as
PNG and PDF; robot1 is blue and robot2 orange throughout, as in the Foxglove scene.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

COLUMN_WIDTH_IN = 3.5
STOP_GREY = "0.88"
ROBOTS = ("robot1", "robot2")
ROBOT_COLOURS = {"robot1": "#1f77b4", "robot2": "#ff7f0e"}
JOINT_COLOURS = ("#1b9e77", "#d95f02", "#7570b3", "#e7298a")
#: One colour per run or group, in report order (PNG, RRT-sampling, SLQ MPC, ...).
METHOD_COLOURS = ("#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf")


def group_colours(labels: Sequence[str]) -> dict[str, str]:
    """A colour per group label, by the labels' order: pass the same map to every figure of a report."""
    return {label: METHOD_COLOURS[i % len(METHOD_COLOURS)] for i, label in enumerate(labels)}
STYLE = {
    "font.size": 8,
    "axes.titlesize": 8,
    "axes.labelsize": 8,
    "legend.fontsize": 7,
    "xtick.labelsize": 7,
    "ytick.labelsize": 7,
    "lines.linewidth": 1.0,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.5,
    "legend.frameon": False,
    "savefig.dpi": 200,
    "pdf.fonttype": 42,
}


def save_figure(fig: Figure, out_dir: Path, name: str, formats: Sequence[str] = ("png", "pdf")) -> list[Path]:
    """Write ``fig`` as ``out_dir/name.<format>`` for each format and close it."""
    paths = []
    for fmt in formats:
        path = out_dir / f"{name}.{fmt}"
        fig.savefig(path, dpi=200)  # constrained layout: the file is exactly the figure's (column) size
        paths.append(path)
    plt.close(fig)
    return paths


def panel_grid(n_rows: int, n_cols: int = 1, *, row_height_in: float = 1.05, sharex: bool | str = "col",
               sharey: bool | str = False, stamp: str = "") -> tuple[Figure, np.ndarray]:
    """A figure of ``n_rows`` x ``n_cols`` panels one column wide, heights in [in], in the house style."""
    with plt.rc_context(STYLE):
        height = 0.35 + 0.13 * wrapped(stamp).count("\n") + 0.13 * bool(stamp) + row_height_in * n_rows
        fig, axes = plt.subplots(n_rows, n_cols, figsize=(COLUMN_WIDTH_IN, height), sharex=sharex, sharey=sharey,
                                 squeeze=False, layout="constrained")
    return fig, axes


def row_panels(titles: Sequence[str], *, sharey: str = "col", panel_height_in: float = 0.78,
                column_titles: Sequence[str] = (), stamp: str = "") -> tuple[Figure, np.ndarray]:
    """One row of two panels per run with the run's label above its row (a fixed layout, fast to draw).

    Margins are in inches so that the figure stays readable at column width whatever the number of
    rows; x is shared by all panels, y by each column (``"col"``) or by all (``"all"``).
    """
    n = len(titles)
    width = COLUMN_WIDTH_IN
    stamp = wrapped(stamp)
    stamp_h = 0.13 * (stamp.count("\n") + 1) if stamp else 0.0
    legend_h, title_h, gap_h, bottom_h = 0.28 + stamp_h + (0.16 if column_titles else 0.0), 0.2, 0.12, 0.42
    left_w, right_w = 0.48, 0.06
    middle_w = 0.16 if sharey == "all" else 0.5
    height = legend_h + n * (title_h + panel_height_in) + (n - 1) * gap_h + bottom_h
    panel_w = (width - left_w - right_w - middle_w) / 2
    with plt.rc_context(STYLE):
        fig = plt.figure(figsize=(width, height))
        axes = np.empty((n, 2), dtype=object)
        for row, title in enumerate(titles):
            top = height - legend_h - row * (title_h + panel_height_in + gap_h) - title_h
            y0 = (top - panel_height_in) / height
            for col in range(2):
                x0 = (left_w + col * (panel_w + middle_w)) / width
                share_x = axes[0, 0] if (row or col) else None
                share_y = None
                if sharey == "all" and (row or col):
                    share_y = axes[0, 0]
                elif sharey == "col" and row:
                    share_y = axes[0, col]
                ax = fig.add_axes((x0, y0, panel_w / width, panel_height_in / height), sharex=share_x,
                                  sharey=share_y)
                if row < n - 1:
                    ax.tick_params(labelbottom=False)
                if sharey == "all" and col:
                    ax.tick_params(labelleft=False)
                axes[row, col] = ax
            fig.text(0.01, (top + 0.04) / height, title, ha="left", va="bottom", fontsize=8)
        for col, name in enumerate(column_titles):
            centre = (left_w + col * (panel_w + middle_w) + panel_w / 2) / width
            fig.text(centre, (height - 0.3 - stamp_h) / height, name, ha="center", va="top", fontsize=8,
                     weight="bold")
        if stamp:
            fig.text(0.5, (height - 0.03) / height, stamp, ha="center", va="top", fontsize=7)
    return fig, axes


#: Characters of legend text that fit one row of the column width at the legend's font size.
_LEGEND_ROW_CHARS = 66
#: Characters' worth of width a legend entry takes besides its label (handle and spacing).
_LEGEND_ENTRY_CHARS = 6


def top_legend(fig: Figure, handles: list, labels: list[str], *, fixed_layout: bool = False,
                below_stamp: str = "", title: str = "") -> None:
    """A legend above the panels (inside the figure's top margin for fixed layouts).

    One row when the labels fit the column width, else as many columns as the widest label allows
    (at most half the entries; a wider legend would be cut at the edges).
    """
    text = sum(len(re.sub(r"\$[^$]*\$", "xx", label)) + _LEGEND_ENTRY_CHARS for label in labels)
    widest = max((len(re.sub(r"\$[^$]*\$", "xx", label)) + _LEGEND_ENTRY_CHARS for label in labels), default=1)
    ncol = len(labels) if text <= _LEGEND_ROW_CHARS else max(1, min(math.ceil(len(labels) / 2),
                                                                      _LEGEND_ROW_CHARS // widest))
    if fixed_layout:
        lines = wrapped(below_stamp).count("\n") + 1 if below_stamp else 0
        top = 1.0 - 0.13 * lines / fig.get_figheight()  # under `row_panels`' stamp lines
        fig.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, top), ncol=ncol)
    else:  # the stamp as the legend's title: a suptitle would collide with an "outside" legend
        fig.legend(handles, labels, loc="outside upper center", ncol=ncol, title=wrapped(title) or None,
                   title_fontsize=7)


def two_titles(ax: plt.Axes, left: str, right: str) -> None:
    """``left`` at the left and ``right`` at the right of the panel's top, on two lines if they would meet."""
    plain = re.sub(r"\$[^$]*\$", "xxxxxx", right)
    if len(left) + len(plain) > 46:
        ax.set_title(f"{left}\n{right}", loc="left", fontsize=8, pad=2)
    else:
        set_panel_title(ax, left)
        ax.set_title(right, loc="right", fontsize=7, pad=2)


def styled(func: Callable[..., Figure]) -> Callable[..., Figure]:
    """Build the figure under the report's rc style (fonts are fixed when artists are made)."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Figure:
        with plt.rc_context(STYLE):
            return func(*args, **kwargs)

    return wrapper


def set_panel_title(ax: plt.Axes, text: str) -> None:
    """A panel's title, left-aligned and small."""
    ax.set_title(text, loc="left", fontsize=8, pad=2)


def shade_stops(ax: plt.Axes, s: pd.DataFrame) -> bool:
    """Grey bands (one collection) where the sync policy held either robot; whether there were any."""
    cols = [f"{r}_stopped" for r in ROBOTS if f"{r}_stopped" in s.columns]
    if not cols:
        return False
    held = s[cols].fillna(False).astype(bool).any(axis=1).to_numpy()
    if not held.any():
        return False
    t = s["time_s"].to_numpy(dtype=float)
    ax.fill_between(t, 0.0, 1.0, where=held, step="post", color=STOP_GREY, lw=0, zorder=0,
                    transform=ax.get_xaxis_transform())
    return True


def leading_robot(s: pd.DataFrame) -> str:
    """The robot that led most of the run."""
    shares = {r: float(s[f"{r}_is_leader"].fillna(False).astype(bool).mean())
              for r in ROBOTS if f"{r}_is_leader" in s.columns}
    if not shares or max(shares.values()) == 0.0:
        return "none"
    return max(shares, key=shares.__getitem__)


def robot_legend(fig: Figure, *, title: str = "") -> None:
    """The legend of the two robots' colours above the panels."""
    top_legend(fig, [Line2D([], [], color=ROBOT_COLOURS[r]) for r in ROBOTS], list(ROBOTS), title=title)


def mm_text(value_m: float) -> str:
    """A length in [m] as text in millimetres, with a precision that suits its size."""
    mm = 1e3 * value_m
    if mm != 0 and abs(mm) < 1e-2:
        return f"{mm:.1e} mm"
    return f"{mm:.{0 if abs(mm) >= 100 else 1 if abs(mm) >= 10 else 2}f} mm"

def wrapped(text: str, width: int = 62) -> str:
    """``text`` broken after commas into lines of at most about ``width`` characters."""
    lines, line = [], ""
    for part in text.split(", "):
        candidate = f"{line}, {part}" if line else part
        if len(candidate) > width and line:
            lines.append(line + ",")
            line = part
        else:
            line = candidate
    return "\n".join([*lines, line])
