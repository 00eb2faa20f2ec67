"""The per-step trial-log messages built as dicts: the reference `bench.mcap_step_encoder` is held to.

The sink writes these five messages (``/tf`` of the moving links, ``/scene/rod``, ``/commands``,
``/state``, ``/metrics/step``) from templates; ``json.dumps`` of the dicts built here, field by field
as the sink built them before its templates, must give the same bytes
(`tests/bench/test_mcap_step_encoder.py`, and `tests/benchmarks/test_bench_mcap_sink.py` times both ways).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from bench.arm_link_chain import ArmLinkChain
from bench.mcap_messages import (
    ROD_DIAMETER_M,
    ROD_GREEN_M,
    ROD_RED_M,
    WORLD_FRAME,
    cylinder,
    finite_or_none,
    rgba,
    scene_entity,
    vector,
    z_to,
)
from bench.step_record import ROBOTS, RobotStepRecord, StepRecord


def moving_transforms(record: StepRecord, stamp: dict[str, int], chain: ArmLinkChain) -> list[dict[str, Any]]:
    """The ``FrameTransform`` of each robot's base (world -> root link) and revolute joints at ``record``."""
    out = []
    for name, robot in zip(ROBOTS, record.robots, strict=True):
        pose = robot.pose_true
        half = 0.5 * float(pose.theta)
        out.append({
            "timestamp": stamp,
            "parent_frame_id": WORLD_FRAME,
            "child_frame_id": f"{name}/{chain.root}",
            "translation": {"x": float(pose.x), "y": float(pose.y), "z": 0.0},
            "rotation": {"x": 0.0, "y": 0.0, "z": math.sin(half), "w": math.cos(half)},
        })
        revolute = [j for j in chain.joints if j.axis is not None]
        for joint, angle in zip(revolute, robot.joints, strict=True):
            h = 0.5 * float(angle)
            sh = math.sin(h)
            axis = tuple(float(a) for a in joint.axis)
            out.append({
                "timestamp": stamp,
                "parent_frame_id": f"{name}/{joint.parent}",
                "child_frame_id": f"{name}/{joint.child}",
                "translation": vector(joint.origin),
                "rotation": {"x": axis[0] * sh, "y": axis[1] * sh, "z": axis[2] * sh, "w": math.cos(h)},
            })
    return out


def rod_entity(record: StepRecord, stamp: dict[str, int]) -> dict[str, Any]:
    """The rod between the two end effectors, coloured by its load-length error."""
    a, b = (np.asarray(r.ee, dtype=float) for r in record.robots)
    span = b - a
    length = float(np.linalg.norm(span))
    entity = scene_entity(stamp, WORLD_FRAME, "rod", frame_locked=False)
    if length < 1e-9 or not math.isfinite(length):
        return entity
    error = abs(float(record.load_length_error_m))
    red = min(max((error - ROD_GREEN_M) / (ROD_RED_M - ROD_GREEN_M), 0.0), 1.0) if math.isfinite(error) else 1.0
    entity["cylinders"] = [cylinder(tuple((a + b) / 2), z_to(span / length),
                                     (ROD_DIAMETER_M, ROD_DIAMETER_M, length),
                                     rgba(red, 1.0 - 0.7 * red, 0.1, 1.0))]
    return entity


def commands_message(record: StepRecord, stamp: dict[str, int]) -> dict[str, Any]:
    """Both robots' commands of one step (base velocities, joint targets)."""
    message: dict[str, Any] = {"timestamp": stamp, "step": int(record.step), "time_s": float(record.time_s)}
    for name, r in zip(ROBOTS, record.robots, strict=True):
        message[name] = {
            "v_mps": float(r.v_cmd),
            "omega_radps": float(r.omega_cmd),
            "joints_cmd_rad": [float(q) for q in r.joints_cmd],
        }
    return message


def _robot_state(r: RobotStepRecord) -> dict[str, Any]:
    return {
        "x_m": float(r.pose.x),
        "y_m": float(r.pose.y),
        "theta_rad": float(r.pose.theta),
        "x_true_m": float(r.pose_true.x),
        "y_true_m": float(r.pose_true.y),
        "theta_true_rad": float(r.pose_true.theta),
        "joints_rad": [float(q) for q in r.joints],
        "ee_m": vector(r.ee),
        "ee_desired_m": vector(r.ee_desired),
        "tracking_error_m": float(r.tracking_error_m),
        "target_index": int(r.target_index),
        "stopped": bool(r.stopped),
        "is_leader": bool(r.is_leader),
    }


def state_message(record: StepRecord, stamp: dict[str, int]) -> dict[str, Any]:
    """Both robots' measured state of one step."""
    message: dict[str, Any] = {"timestamp": stamp, "step": int(record.step), "time_s": float(record.time_s)}
    for name, r in zip(ROBOTS, record.robots, strict=True):
        message[name] = _robot_state(r)
    message["signals"] = {str(k): finite_or_none(v) for k, v in record.signals.items()}
    return message


def step_metrics_message(record: StepRecord, stamp: dict[str, int]) -> dict[str, Any]:
    """The step's figures: rod length and its error, tracking errors [m], IK and control times [s]."""
    r1, r2 = record.robots
    leader, follower = (r2, r1) if r2.is_leader and not r1.is_leader else (r1, r2)
    return {
        "timestamp": stamp,
        "step": int(record.step),
        "time_s": float(record.time_s),
        "load_length_m": float(record.load_length_m),
        "rod_length_m": float(record.load_length_m - record.load_length_error_m),
        "load_length_error_m": float(record.load_length_error_m),
        "tracking_error_robot1_m": r1.tracking_error_m,
        "tracking_error_robot2_m": r2.tracking_error_m,
        "tracking_error_leader_m": leader.tracking_error_m,
        "tracking_error_follower_m": follower.tracking_error_m,
        "ik_time_leader_s": finite_or_none(record.ik_time_leader_s),
        "ik_time_follower_s": finite_or_none(record.ik_time_follower_s),
        "control_time_s": finite_or_none(record.control_time_s),
    }
