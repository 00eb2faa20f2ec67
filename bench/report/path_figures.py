"""The top-view figure: obstacles, desired trajectories and measured paths, with a zoom inset."""

from __future__ import annotations

import math
from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

from bench.report.figure_style import (  # noqa: E402
    COLUMN_WIDTH_IN,
    ROBOT_COLOURS,
    ROBOTS,
    STYLE,
    mm_text,
    set_panel_title,
    styled,
    wrapped,
)
from bench.report.run_data import RunData  # noqa: E402

__all__ = ["paths_figure"]


@styled
def paths_figure(runs: Sequence[RunData], world: dict | None, colours: dict[str, str] | None = None,
                 stamp: str = "") -> Figure:
    """Top view, one panel per run: obstacles, desired trajectories, both end effectors' measured paths.

    Each panel draws the path's exact geometry (thin grey, smooth), the waypoints (the base methods'
    targets), T_a as the run tracked it (``reference=polyline``: straight lines between waypoints),
    robot1's and robot2's measured end-effector paths, and where each base started and ended. An
    inset magnifies the neighbourhood of the run's largest end-effector tracking error. The world
    comes from each run's own config (`bench.report.run_data.world_from_config`); ``world`` is
    the fallback for runs without one. ``colours`` is unused (robots have their colours here).
    """
    del colours
    n = len(runs)
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(n, 2, figsize=(COLUMN_WIDTH_IN, 1.4 + 1.75 * n), squeeze=False,
                                 layout="constrained", gridspec_kw={"width_ratios": (2.1, 1.0)})
    offsets = []
    for ax, zoom, run in zip(axes[:, 0], axes[:, 1], runs, strict=True):
        w = run.world if run.world is not None else world
        _draw_world(ax, w)
        s = run.series
        for robot in ROBOTS:
            ax.plot(s[f"{robot}_ee_x_m"], s[f"{robot}_ee_y_m"], color=ROBOT_COLOURS[robot], lw=0.9, zorder=4)
            ax.plot(s[f"{robot}_x_true_m"].iloc[0], s[f"{robot}_y_true_m"].iloc[0], marker="^",
                    color=ROBOT_COLOURS[robot], mec="k", mew=0.4, ms=4, ls="none", zorder=6)
            ax.plot(s[f"{robot}_x_true_m"].iloc[-1], s[f"{robot}_y_true_m"].iloc[-1], marker="s",
                    color=ROBOT_COLOURS[robot], mec="k", mew=0.4, ms=3.5, ls="none", zorder=6)
            offsets.append(math.hypot(s[f"{robot}_x_true_m"].iloc[0] - s[f"{robot}_ee_x_m"].iloc[0],
                                      s[f"{robot}_y_true_m"].iloc[0] - s[f"{robot}_ee_y_m"].iloc[0]))
        set_panel_title(ax, f"{run.label}" + ("" if run.success else " (failed)"))
        _zoom(ax, zoom, run, w)
        ax.set_aspect("equal", adjustable="box")
        ax.set_ylabel("$y$ [m]")
    axes[-1, 0].set_xlabel("$x$ [m]")
    axes[-1, 1].set_xlabel("$x$ [m]")
    offset = float(np.median(offsets)) if offsets else float("nan")
    handles = [Line2D([], [], color="0.55", lw=0.6), Line2D([], [], color="k", ls=(0, (2, 1.5)), lw=0.7),
               Line2D([], [], color="k", marker=".", ls="none", ms=3),
               Line2D([], [], color=ROBOT_COLOURS["robot1"], lw=0.9),
               Line2D([], [], color=ROBOT_COLOURS["robot2"], lw=0.9),
               Line2D([], [], color="0.6", marker="^", mec="k", mew=0.4, ls="none", ms=4),
               Line2D([], [], color="0.6", marker="s", mec="k", mew=0.4, ls="none", ms=3.5)]
    labels = ["path geometry (exact)", "$T_a$, reference=polyline", "waypoints (base targets)",
              "robot1 end effector", "robot2 end effector", f"base start ({offset:.2f} m behind gripper)",
              "base end"]
    fig.legend(handles, labels, loc="outside lower center", ncol=2, fontsize=6)
    if stamp:
        fig.suptitle(wrapped(stamp), fontsize=7)
    return fig


def _draw_world(ax: plt.Axes, world: dict | None) -> None:
    """Obstacles, the exact desired curves, T_a as a polyline, the waypoints."""
    if world is None:
        return
    for obstacle in world.get("obstacles", []):
        polygon = np.asarray(obstacle["polygon"])
        ax.add_patch(Polygon(polygon, closed=True, fc="0.8", ec="0.3", lw=0.6, zorder=1))
        centre = polygon.mean(axis=0)
        ax.text(centre[0], centre[1], obstacle["name"], ha="center", va="center", fontsize=5.5, zorder=2, clip_on=True)
    curves = world.get("curves_m") or {}
    polyline = world.get("reference", "polyline") == "polyline" or not curves
    for robot in ROBOTS:
        w = np.asarray(world["waypoints_m"][robot])
        if robot in curves:
            c = np.asarray(curves[robot])
            ax.plot(c[:, 0], c[:, 1], color="0.55", lw=0.6, zorder=2)
        if polyline:
            ax.plot(w[:, 0], w[:, 1], color="k", ls=(0, (2, 1.5)), lw=0.7, zorder=3)
        ax.plot(w[:, 0], w[:, 1], color="k", marker=".", ls="none", ms=2.5, zorder=3)


def _zoom(ax: plt.Axes, inset: plt.Axes, run: RunData, world: dict | None) -> None:
    """``inset``: a window (6 cm at least) around the run's largest end-effector tracking error, marked on ``ax``."""
    s = run.series
    errors = [(float(np.nanmax(s[f"{r}_tracking_error_m"])), r) for r in ROBOTS
              if f"{r}_tracking_error_m" in s.columns and s[f"{r}_tracking_error_m"].notna().any()]
    if not errors:
        return
    error, robot = max(errors)
    k = int(np.nanargmax(s[f"{robot}_tracking_error_m"].to_numpy()))
    cx, cy = float(s[f"{robot}_ee_x_m"].iloc[k]), float(s[f"{robot}_ee_y_m"].iloc[k])
    half = max(0.03, 3.0 * error)
    _draw_world(inset, world)
    for r in ROBOTS:
        inset.plot(s[f"{r}_ee_x_m"], s[f"{r}_ee_y_m"], color=ROBOT_COLOURS[r], lw=0.9, zorder=4)
        inset.plot(s[f"{r}_ee_desired_x_m"], s[f"{r}_ee_desired_y_m"], color=ROBOT_COLOURS[r], lw=0.0,
                   marker="o", ms=0.8, alpha=0.5, zorder=3)
    inset.set_xlim(cx - half, cx + half)
    inset.set_ylim(cy - half, cy + half)
    inset.set_aspect("equal", adjustable="box")
    inset.tick_params(labelsize=5.5, length=1.5, pad=1)
    inset.set_title(f"largest error:\n{robot}, {mm_text(error)}", fontsize=6, pad=2)
    ax.add_patch(plt.Rectangle((cx - half, cy - half), 2 * half, 2 * half, fill=False, ec="r", lw=0.6, zorder=7))
