"""One control step of a trial as the harness records it: the row of the per-step time series."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from methods.quick_init import quick_init
from methods.robot_state import Pose2D

ROBOTS = ("robot1", "robot2")


@quick_init
@dataclass(frozen=True)
class RobotStepRecord:
    """What one robot did in one control step (world frame, SI units).

    Attributes:
        pose: Base pose the controller used [m, m, rad].
        pose_true: Ground-truth base pose [m, m, rad].
        v_cmd: Commanded linear velocity [m/s].
        omega_cmd: Commanded angular velocity [rad/s].
        joints: (4,) measured joint angles [rad].
        joints_cmd: (4,) commanded joint targets [rad].
        ee: (3,) measured end-effector position [m].
        ee_desired: (3,) desired end-effector position (projection onto T_a) [m].
        target_index: Index p of the current target waypoint.
        stopped: Whether the sync policy held this robot this step.
        is_leader: Whether this robot was the leader this step.
        ee_reference: (3,) the time-parameterised reference r(t) the robot tracks at this step
            (SLQ MPC, paper eq. 18) [m], or ``None`` for methods without one.
        v_measured: Measured linear velocity of the base at this step [m/s] (NaN if not known).
        omega_measured: Measured angular velocity of the base at this step [rad/s] (NaN if not known).
    """

    pose: Pose2D
    pose_true: Pose2D
    v_cmd: float
    omega_cmd: float
    joints: np.ndarray
    joints_cmd: np.ndarray
    ee: np.ndarray
    ee_desired: np.ndarray
    target_index: int
    stopped: bool
    is_leader: bool
    ee_reference: np.ndarray | None = None
    v_measured: float = float("nan")
    omega_measured: float = float("nan")

    @property
    def tracking_error_m(self) -> float:
        """Distance between measured and desired end-effector positions [m]."""
        gap = self.ee - self.ee_desired
        return math.sqrt(float(gap.dot(gap)))  # np.linalg.norm's arithmetic on a vector, without its dispatch

    @property
    def reference_error_m(self) -> float:
        """Distance between the measured end effector and r(t) [m]; NaN without a reference."""
        if self.ee_reference is None:
            return float("nan")
        gap = self.ee - self.ee_reference
        return math.sqrt(float(gap.dot(gap)))


@quick_init
@dataclass(frozen=True)
class StepRecord:
    """Both robots' records of one control step plus the rod and solver figures.

    Attributes:
        step: Control step index k (0 is the state after reset).
        time_s: Trial time [s].
        robots: (robot1, robot2) records.
        load_length_m: Measured distance between the two end effectors [m].
        load_length_error_m: ``load_length_m`` minus the rod's length [m].
        ik_time_leader_s: Wall time of the leader's IK solve this step [s] (NaN if none).
        ik_time_follower_s: Wall time of the follower's IK solve this step [s] (NaN if none).
        control_time_s: Wall time of the whole control computation this step [s].
        signals: Backend-specific readings (rod forces, bus timing, ...).
    """

    step: int
    time_s: float
    robots: tuple[RobotStepRecord, RobotStepRecord]
    load_length_m: float
    load_length_error_m: float
    ik_time_leader_s: float = float("nan")
    ik_time_follower_s: float = float("nan")
    control_time_s: float = float("nan")
    signals: dict[str, float] = field(default_factory=dict)

    def to_row(self) -> dict[str, float | int | bool]:
        """Flatten into one row of the time series (column names carry units)."""
        row: dict[str, float | int | bool] = {
            "step": self.step,
            "time_s": self.time_s,
            "load_length_m": self.load_length_m,
            "load_length_error_m": self.load_length_error_m,
            "ik_time_leader_s": self.ik_time_leader_s,
            "ik_time_follower_s": self.ik_time_follower_s,
            "control_time_s": self.control_time_s,
        }
        for name, r in zip(ROBOTS, self.robots, strict=True):
            row |= {
                f"{name}_x_m": r.pose.x,
                f"{name}_y_m": r.pose.y,
                f"{name}_theta_rad": r.pose.theta,
                f"{name}_x_true_m": r.pose_true.x,
                f"{name}_y_true_m": r.pose_true.y,
                f"{name}_theta_true_rad": r.pose_true.theta,
                f"{name}_v_cmd_mps": r.v_cmd,
                f"{name}_omega_cmd_radps": r.omega_cmd,
                f"{name}_v_mps": r.v_measured,
                f"{name}_omega_radps": r.omega_measured,
                f"{name}_target_index": r.target_index,
                f"{name}_stopped": r.stopped,
                f"{name}_is_leader": r.is_leader,
                f"{name}_tracking_error_m": r.tracking_error_m,
            }
            for i in range(len(r.joints)):
                row[f"{name}_q{i + 1}_rad"] = float(r.joints[i])
                row[f"{name}_q{i + 1}_cmd_rad"] = float(r.joints_cmd[i])
            for axis, value, desired in zip("xyz", r.ee, r.ee_desired, strict=True):
                row[f"{name}_ee_{axis}_m"] = float(value)
                row[f"{name}_ee_desired_{axis}_m"] = float(desired)
            if r.ee_reference is not None:
                for axis, value in zip("xyz", r.ee_reference, strict=True):
                    row[f"{name}_ee_reference_{axis}_m"] = float(value)
                row[f"{name}_reference_error_m"] = r.reference_error_m
        for key, value in self.signals.items():
            row[key] = value
        return row
