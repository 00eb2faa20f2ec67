"""Figures like the paper's Figs. 6-10 for one seed, plus distributions over seeds and a top view.

Every figure is sized for one column of a two-column paper (3.5 in wide, 8 pt text) and saved as
PNG and PDF. Per-run figures stack one panel row per run (method), sharing the time axis;
robot1 is blue and robot2 orange throughout, as in the Foxglove scene.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.ticker import LogLocator, MaxNLocator  # noqa: E402

from bench.report.figure_style import (  # noqa: E402
    COLUMN_WIDTH_IN,
    JOINT_COLOURS,
    ROBOT_COLOURS,
    ROBOTS,
    STOP_GREY,
    STYLE,
    group_colours,
    leading_robot,
    mm_text,
    panel_grid,
    robot_legend,
    row_panels,
    save_figure,
    set_panel_title,
    shade_stops,
    styled,
    top_legend,
    two_titles,
)
from bench.report.figure_style import METHOD_COLOURS as METHOD_COLOURS  # noqa: E402
from bench.report.path_figures import paths_figure  # noqa: E402
from bench.report.run_data import RunData  # noqa: E402

__all__ = [
    "COLUMN_WIDTH_IN",
    "joint_angle_figure",
    "load_length_box_figure",
    "load_length_figure",
    "paths_figure",
    "save_figure",
    "tracking_error_figure",
    "velocity_figure",
]


@styled
def load_length_figure(runs: Sequence[RunData], rod_length_m: float, colours: dict[str, str] | None = None,
                       stamp: str = "") -> Figure:
    """Fig. 6: the distance l(t) between the end effectors of each run against the rod's length.

    All panels share one y range (at least ±0.5 mm) so that the methods compare at a glance; each
    panel states its own max |l - l0|. Each run is drawn in its colour (`group_colours`).
    """
    colours = colours or group_colours([r.label for r in runs])
    fig, axes = panel_grid(len(runs), sharey=True, stamp=stamp)
    devs = [float(np.nanmax(np.abs(r.series["load_length_m"] - rod_length_m))) for r in runs]
    half = max(1.2 * max(devs, default=0.0), 5e-4)
    any_stop = False
    for ax, run, dev in zip(axes[:, 0], runs, devs, strict=True):
        s = run.series
        any_stop |= shade_stops(ax, s)
        ax.axhline(rod_length_m, color="k", ls="--", lw=0.8)
        ax.plot(s["time_s"], s["load_length_m"], color=colours.get(run.label, "0.3"))
        ax.set_ylim(rod_length_m - half, rod_length_m + half)
        ax.set_ylabel("$l$ [m]")
        two_titles(ax, run.label + ("" if run.success else " (failed)"), f"max $|l - l_0|$ = {mm_text(dev)}")
    handles = [Line2D([], [], color=colours.get(r.label, "0.3")) for r in runs]
    labels = [f"$l(t)$, {r.label}" for r in runs] if len(runs) <= 3 else ["$l(t)$ (panel title: which run)"]
    handles = handles[: len(labels)] if len(runs) <= 3 else [Line2D([], [], color="0.3")]
    handles.append(Line2D([], [], color="k", ls="--", lw=0.8))
    labels.append(f"rod length $l_0$ = {rod_length_m:.2f} m")
    if any_stop:
        handles.append(Patch(color=STOP_GREY))
        labels.append("sync stop")
    top_legend(fig, handles, labels, title=stamp)
    axes[-1, 0].set_xlabel("time [s]")
    return fig


@styled
def tracking_error_figure(runs: Sequence[RunData], stamp: str = "") -> Figure:
    """Fig. 7: end-effector tracking error of both robots [mm] for each run (robot1 drawn on top)."""
    fig, axes = panel_grid(len(runs), sharey=True, stamp=stamp)
    top = 0.0
    for ax, run in zip(axes[:, 0], runs, strict=True):
        s = run.series
        for robot, lw in (("robot2", 1.0), ("robot1", 0.8)):
            error_mm = 1e3 * s[f"{robot}_tracking_error_m"]
            top = max(top, float(np.nanmax(error_mm)) if len(error_mm) else 0.0)
            ax.plot(s["time_s"], error_mm, color=ROBOT_COLOURS[robot], lw=lw)
        ax.set_ylabel("error [mm]")
        leader = leading_robot(s)
        roles = "no roles (robot1, robot2)" if leader == "none" else f"leader {leader}"
        set_panel_title(ax, f"{run.label}: {roles}")
    top = top if top > 0 else 1.0
    axes[0, 0].set_ylim(-0.03 * top, 1.05 * top)  # a zero error (an exact leader) stays visible above the axis
    robot_legend(fig, title=stamp)
    axes[-1, 0].set_xlabel("time [s]")
    return fig


@styled
def velocity_figure(runs: Sequence[RunData], stamp: str = "") -> Figure:
    """Figs. 8 and 9: linear velocity v (left) and angular velocity ω (right) of both robots.

    Solid: commanded; dotted: measured (where the time series has it, ``robot1_v_mps``).
    """
    fig, axes = row_panels([r.label for r in runs], sharey="col", stamp=stamp)
    measured = False
    for row, run in enumerate(runs):
        s = run.series
        for robot in ROBOTS:
            colour = ROBOT_COLOURS[robot]
            axes[row, 0].plot(s["time_s"], s[f"{robot}_v_cmd_mps"], color=colour, lw=0.7)
            axes[row, 1].plot(s["time_s"], s[f"{robot}_omega_cmd_radps"], color=colour, lw=0.7)
            if f"{robot}_v_mps" in s.columns and s[f"{robot}_v_mps"].notna().any():
                measured = True
                axes[row, 0].plot(s["time_s"], s[f"{robot}_v_mps"], color=colour, lw=0.6, ls=":", alpha=0.9)
                axes[row, 1].plot(s["time_s"], s[f"{robot}_omega_radps"], color=colour, lw=0.6, ls=":", alpha=0.9)
        axes[row, 0].set_ylabel("$v$ [m/s]")
        axes[row, 1].set_ylabel(r"$\omega$ [rad/s]")
    handles = [Line2D([], [], color=ROBOT_COLOURS[r]) for r in ROBOTS]
    labels = [f"{r} commanded" for r in ROBOTS]
    if measured:
        handles += [Line2D([], [], color=ROBOT_COLOURS[r], ls=":") for r in ROBOTS]
        labels += [f"{r} measured" for r in ROBOTS]
    top_legend(fig, handles, labels, fixed_layout=True, below_stamp=stamp)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
        ax.xaxis.set_major_locator(MaxNLocator(nbins=4, steps=[1, 2, 2.5, 5, 10]))
    return fig


@styled
def joint_angle_figure(runs: Sequence[RunData], stamp: str = "") -> Figure:
    """Fig. 10: the four joint angles of robot1 (left column) and robot2 (right column)."""
    fig, axes = row_panels([r.label for r in runs], sharey="all", column_titles=ROBOTS, stamp=stamp)
    for row, run in enumerate(runs):
        s = run.series
        for col, robot in enumerate(ROBOTS):
            ax = axes[row, col]
            for j in range(4):
                name = f"{robot}_q{j + 1}_rad"
                if name in s.columns:
                    ax.plot(s["time_s"], s[name], color=JOINT_COLOURS[j], label=rf"$\beta_{j + 1}$")
        axes[row, 0].set_ylabel(r"$\beta$ [rad]")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    top_legend(fig, handles, labels, fixed_layout=True, below_stamp=stamp)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    return fig


@styled
def load_length_box_figure(groups: Sequence[tuple[str, np.ndarray, np.ndarray]],
                           colours: dict[str, str] | None = None) -> Figure:
    """Distribution over seeds of the max and RMS load-length error [mm] of each group.

    Args:
        groups: (label, max errors [m], RMS errors [m]) per group, one value per trial.
        colours: Colour per label (`group_colours`); by the groups' order when ``None``.
    """
    colours = colours or group_colours([g[0] for g in groups])
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 2, figsize=(COLUMN_WIDTH_IN, 0.9 + 0.28 * max(len(groups), 3)),
                                 layout="constrained", sharey=True)
    labels = [g[0] for g in groups]
    for ax, index, title in ((axes[0], 1, r"max $|\Delta l|$ [mm]"), (axes[1], 2, r"RMS $\Delta l$ [mm]")):
        data = [1e3 * np.asarray(g[index], dtype=float) for g in groups]
        boxed = [i for i, values in enumerate(data) if len(values) >= 2]  # a box of one trial says nothing
        if boxed:
            ax.boxplot([data[i] for i in boxed], positions=[i + 1 for i in boxed], orientation="horizontal",
                       widths=0.6, showfliers=False, medianprops={"color": "k"})
        rng = np.random.default_rng(0)
        for i, values in enumerate(data):
            jitter = rng.uniform(-0.12, 0.12, len(values))
            colour = colours.get(groups[i][0], "0.3")
            ax.plot(values, np.full(len(values), i + 1) + jitter, "o", ms=2.5, color=colour, alpha=0.7, zorder=3)
        ax.set_xlabel(title)
        values = np.concatenate([v for v in data if len(v)]) if any(len(v) for v in data) else np.ones(1)
        # log when the groups differ by orders of magnitude, or all sit at round-off (a linear axis
        # would need an offset like "1e-13" that collides with the label)
        if np.all(values > 0) and (values.max() / values.min() > 1e3 or values.max() < 1e-3):
            ax.set_xscale("log")  # the groups differ by orders of magnitude: show them all
            ax.set_xlim(values.min() / 2.0, values.max() * 2.0)
            ax.xaxis.set_major_locator(LogLocator(base=10.0, numticks=3))
        else:
            ax.set_xlim(0.0, 1.12 * values.max() if values.max() > 0 else 1.0)
    axes[0].set_yticks(range(1, len(labels) + 1), labels)
    axes[0].invert_yaxis()
    counts = [len(g[1]) for g in groups]
    n = f"{counts[0]} trials per group" if len(set(counts)) == 1 else "trials per group: " + ", ".join(map(str, counts))
    fig.suptitle(f"load-length error over seeds ({n})", fontsize=8)
    return fig
