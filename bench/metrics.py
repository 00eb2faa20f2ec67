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
    # one pass: each robot's tracking error, and the leader's and the follower's in step order
    leader_err, follower_err = [], []
    per_robot: list[list[float]] = [[], []]
    for r in records:
        r1, r2 = r.robots
        e1, e2 = r1.tracking_error_m, r2.tracking_error_m
        per_robot[0].append(e1)
        per_robot[1].append(e2)
        leader = 0 if r1.is_leader else (1 if r2.is_leader else leader_slot)  # the first that leads
        (leader_err if leader == 0 else follower_err).append(e1)
        (leader_err if leader == 1 else follower_err).append(e2)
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
    after_reset = records[1:]
    stopped = ([r.robots[0].stopped for r in after_reset], [r.robots[1].stopped for r in after_reset])
    stops = 0
    stopped_steps = 0
    for a in range(2):
        flags = np.array(stopped[a], dtype=bool)
        stopped_steps += int(flags.sum())
        stops += int(np.count_nonzero(flags[1:] & ~flags[:-1]) + (1 if flags.size and flags[0] else 0))
    metrics["stop_events"] = stops
    metrics["stopped_time_s"] = stopped_steps * dt_s
    for role, values in (
        ("leader", [r.ik_time_leader_s for r in after_reset]),
        ("follower", [r.ik_time_follower_s for r in after_reset]),
    ):
        times = np.array(values, dtype=float)
        times = times[np.isfinite(times)]
        metrics[f"ik_{role}_time_median_s"] = float(np.median(times)) if times.size else float("nan")
        metrics[f"ik_{role}_time_p95_s"] = float(np.percentile(times, 95)) if times.size else float("nan")
        metrics[f"ik_{role}_time_max_s"] = float(np.max(times)) if times.size else float("nan")
    control = np.array([r.control_time_s for r in after_reset], dtype=float)
    control = control[np.isfinite(control)]
    metrics["control_time_mean_s"] = float(np.mean(control)) if control.size else float("nan")
    metrics["control_time_max_s"] = float(np.max(control)) if control.size else float("nan")
    # a step at zero speed: both robots' commanded |v| below 1e-9 m/s
    metrics["zero_speed_steps"] = sum(
        1 for r in after_reset if abs(r.robots[0].v_cmd) < 1e-9 and abs(r.robots[1].v_cmd) < 1e-9
    )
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
