"""One control step of a trial as the harness records it: the row of the per-step time series."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from methods.quick_init import quick_init
from methods.robot_state import Pose2D

ROBOTS = ("robot1", "robot2")


@quick_init
@dataclass(frozen=True, slots=True)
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
@dataclass(frozen=True, slots=True)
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
        values: list[float | int | bool] = [
            self.step, self.time_s, self.load_length_m, self.load_length_error_m, self.ik_time_leader_s,
            self.ik_time_follower_s, self.control_time_s,
        ]
        shape = []
        for r in self.robots:
            pose, true = r.pose, r.pose_true
            # tolist(): the same Python floats as float() of each element, without a call per element
            joints, joints_cmd = r.joints.tolist(), r.joints_cmd.tolist()
            (ex, ey, ez), (dx, dy, dz) = r.ee.tolist(), r.ee_desired.tolist()
            values += (
                pose.x, pose.y, pose.theta, true.x, true.y, true.theta,
                r.v_cmd, r.omega_cmd, r.v_measured, r.omega_measured, r.target_index, r.stopped, r.is_leader,
                r.tracking_error_m,
            )
            for pair in zip(joints, joints_cmd, strict=True):  # q1, q1_cmd, q2, ...
                values += pair
            values += (ex, dx, ey, dy, ez, dz)
            if r.ee_reference is not None:
                values += (*r.ee_reference.tolist(), r.reference_error_m)
            shape.append((len(joints), r.ee_reference is not None))
        row = dict(zip(_row_columns(*shape), values, strict=True))
        row.update(self.signals)
        return row


@functools.cache
def _row_columns(*robots: tuple[int, bool]) -> tuple[str, ...]:
    """`StepRecord.to_row`'s columns before the signals, for each robot's (joints, whether it has r(t))."""
    columns = [
        "step", "time_s", "load_length_m", "load_length_error_m", "ik_time_leader_s", "ik_time_follower_s",
        "control_time_s",
    ]
    for name, (n_joints, referenced) in zip(ROBOTS, robots, strict=True):
        columns += _robot_columns(name, n_joints)
        if referenced:
            columns += _reference_columns(name)
    return tuple(columns)


def _robot_columns(name: str, n_joints: int) -> tuple[str, ...]:
    """One robot's columns of `StepRecord.to_row` (before the reference's), in their order."""
    scalars = (
        "x_m", "y_m", "theta_rad", "x_true_m", "y_true_m", "theta_true_rad", "v_cmd_mps", "omega_cmd_radps",
        "v_mps", "omega_radps", "target_index", "stopped", "is_leader", "tracking_error_m",
    )
    joints = [f"q{i + 1}{kind}_rad" for i in range(n_joints) for kind in ("", "_cmd")]
    ee = [f"ee{kind}_{axis}_m" for axis in "xyz" for kind in ("", "_desired")]
    return tuple(f"{name}_{column}" for column in (*scalars, *joints, *ee))


def _reference_columns(name: str) -> tuple[str, ...]:
    """One robot's reference columns: r(t) per axis, then the distance to it."""
    return (*(f"{name}_ee_reference_{axis}_m" for axis in "xyz"), f"{name}_reference_error_m")
