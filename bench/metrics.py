"""A trial's metrics from its step records: load-length and tracking errors, stops, solver times."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from bench.step_record import StepRecord
from methods.conditions.rod_spring_force import rod_spring_force_n


def compute_metrics(
    records: Sequence[StepRecord],
    *,
    load_length_m: float,
    dt_s: float,
    failure: str | None,
    wall_time_s: float,
    leader_slot: int = 0,
    rod_stiffness_npm: float | None = None,
) -> dict[str, Any]:
    """Metrics of one trial; names carry units (DESIGN.md's contract).

    Args:
        records: The trial's step records (step 0 is the state after reset).
        load_length_m: The rod's length l0 in [m].
        dt_s: Control period in [s].
        failure: Why the trial failed, or None.
        wall_time_s: Wall time of the whole trial in [s].
        leader_slot: Robot (0 or 1) whose errors fill the leader's metrics at steps where no robot
            leads (SLQ MPC has no leader): the comparison puts the same robot in the same column.
        rod_stiffness_npm: The load path's axial stiffness k in [N/m]; given, the rod force model
            (`methods.conditions.rod_spring_force`) adds ``rod_spring_force_max_n`` (k max |Δl|,
            the true Δl) and ``rod_spring_force_rms_n``, and ``rod_spring_stiffness_npm`` itself.
    """
    metrics: dict[str, Any] = {
        "reached_goal": failure is None and len(records) > 1,
        "failure": failure,
        "steps": max(0, len(records) - 1),
        "duration_s": records[-1].time_s if records else 0.0,
        "wall_time_s": wall_time_s,
        "load_length_m": load_length_m,
    }
    if not records:
        return metrics | {k: float("nan") for k in _ERROR_KEYS}
    err = np.array([r.load_length_error_m for r in records])
    leader_err, follower_err = [], []
    per_robot = [[], []]
    for r in records:
        leader = next((a for a, robot in enumerate(r.robots) if robot.is_leader), leader_slot)
        for a, robot in enumerate(r.robots):
            e = robot.tracking_error_m
            per_robot[a].append(e)
            (leader_err if a == leader else follower_err).append(e)
    metrics |= {
        "load_length_error_max_m": float(np.max(np.abs(err))),
        "load_length_error_rms_m": _rms(err),
        "load_length_error_mean_m": float(np.mean(err)),
        "tracking_error_leader_rms_m": _rms(leader_err),
        "tracking_error_leader_max_m": _max(leader_err),
        "tracking_error_follower_rms_m": _rms(follower_err),
        "tracking_error_follower_max_m": _max(follower_err),
        "tracking_error_robot1_rms_m": _rms(per_robot[0]),
        "tracking_error_robot2_rms_m": _rms(per_robot[1]),
    }
    if rod_stiffness_npm is not None:
        force = rod_spring_force_n(err, rod_stiffness_npm)
        metrics |= {
            "rod_spring_force_max_n": float(np.max(np.abs(force))),
            "rod_spring_force_rms_n": _rms(force),
            "rod_spring_stiffness_npm": float(rod_stiffness_npm),
        }
    for a in range(2):
        # SLQ MPC's own error, the paper's eq. (18): against r(t), the along-track lag included
        ref = [r.robots[a].reference_error_m for r in records if r.robots[a].ee_reference is not None]
        if ref:
            metrics[f"reference_error_robot{a + 1}_rms_m"] = _rms(ref)
            metrics[f"reference_error_robot{a + 1}_max_m"] = _max(ref)
    stops = 0
    stopped_steps = 0
    for a in range(2):
        flags = np.array([r.robots[a].stopped for r in records[1:]], dtype=bool)
        stopped_steps += int(flags.sum())
        stops += int(np.count_nonzero(flags[1:] & ~flags[:-1]) + (1 if flags.size and flags[0] else 0))
    metrics["stop_events"] = stops
    metrics["stopped_time_s"] = stopped_steps * dt_s
    for role, attr in (("leader", "ik_time_leader_s"), ("follower", "ik_time_follower_s")):
        times = np.array([getattr(r, attr) for r in records[1:]], dtype=float)
        times = times[np.isfinite(times)]
        metrics[f"ik_{role}_time_median_s"] = float(np.median(times)) if times.size else float("nan")
        metrics[f"ik_{role}_time_p95_s"] = float(np.percentile(times, 95)) if times.size else float("nan")
        metrics[f"ik_{role}_time_max_s"] = float(np.max(times)) if times.size else float("nan")
    control = np.array([r.control_time_s for r in records[1:]], dtype=float)
    control = control[np.isfinite(control)]
    metrics["control_time_mean_s"] = float(np.mean(control)) if control.size else float("nan")
    metrics["control_time_max_s"] = float(np.max(control)) if control.size else float("nan")
    v = np.array([[r.robots[a].v_cmd for a in range(2)] for r in records[1:]]) if len(records) > 1 else np.zeros((0, 2))
    metrics["zero_speed_steps"] = int(np.count_nonzero(np.all(np.abs(v) < 1e-9, axis=1))) if v.size else 0
    return metrics


_ERROR_KEYS = (
    "load_length_error_max_m",
    "load_length_error_rms_m",
    "tracking_error_leader_rms_m",
    "tracking_error_follower_rms_m",
)


def _rms(values) -> float:
    arr = np.asarray(values, dtype=float)
    return float(np.sqrt(np.mean(arr**2))) if arr.size else float("nan")


def _max(values) -> float:
    arr = np.asarray(values, dtype=float)
    return float(np.max(arr)) if arr.size else float("nan")
