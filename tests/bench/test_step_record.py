"""`StepRecord.to_row`: every column in its documented order, each value the record's own."""

import math

import numpy as np
import pytest

from bench.step_record import RobotStepRecord, StepRecord
from methods.robot_state import Pose2D


def _robot(shift: float, reference: np.ndarray | None) -> RobotStepRecord:
    return RobotStepRecord(
        Pose2D(0.1 + shift, 0.2, 0.3), Pose2D(0.11 + shift, 0.21, 0.31), 0.05, -0.1,
        np.array([0.1, 0.2, 0.3, 0.4]) + shift, np.array([0.5, 0.6, 0.7, 0.8]) + shift,
        np.array([1.0, 2.0, 3.0]) + shift, np.array([1.001, 2.002, 3.003]) + shift, 7, shift > 0, shift == 0,
        reference, 0.04, -0.09,
    )


def _expected(name: str, r: RobotStepRecord) -> list[tuple[str, object]]:
    """One robot's columns written out by hand, in the README's order."""
    cols = [
        ("x_m", r.pose.x), ("y_m", r.pose.y), ("theta_rad", r.pose.theta), ("x_true_m", r.pose_true.x),
        ("y_true_m", r.pose_true.y), ("theta_true_rad", r.pose_true.theta), ("v_cmd_mps", r.v_cmd),
        ("omega_cmd_radps", r.omega_cmd), ("v_mps", r.v_measured), ("omega_radps", r.omega_measured),
        ("target_index", r.target_index), ("stopped", r.stopped), ("is_leader", r.is_leader),
        ("tracking_error_m", float(np.linalg.norm(r.ee - r.ee_desired))),
    ]
    for i in range(4):
        cols += [(f"q{i + 1}_rad", float(r.joints[i])), (f"q{i + 1}_cmd_rad", float(r.joints_cmd[i]))]
    for j, axis in enumerate("xyz"):
        cols += [(f"ee_{axis}_m", float(r.ee[j])), (f"ee_desired_{axis}_m", float(r.ee_desired[j]))]
    if r.ee_reference is not None:
        cols += [(f"ee_reference_{axis}_m", float(r.ee_reference[j])) for j, axis in enumerate("xyz")]
        cols.append(("reference_error_m", float(np.linalg.norm(r.ee - r.ee_reference))))
    return [(f"{name}_{key}", value) for key, value in cols]


@pytest.mark.parametrize("references", [(False, False), (True, False), (False, True), (True, True)])
def test_row_has_every_column_in_order(references):
    robots = tuple(
        _robot(shift, np.array([1.0, 2.1, 3.0]) + shift if has else None)
        for shift, has in zip((0.0, 0.5), references, strict=True)
    )
    record = StepRecord(3, 0.24, robots, 0.651, 0.001, 1e-5, 2e-5, 3e-4, {"rod_axial_force_n": 0.2})
    expected = [
        ("step", 3), ("time_s", 0.24), ("load_length_m", 0.651), ("load_length_error_m", 0.001),
        ("ik_time_leader_s", 1e-5), ("ik_time_follower_s", 2e-5), ("control_time_s", 3e-4),
        *_expected("robot1", robots[0]), *_expected("robot2", robots[1]), ("rod_axial_force_n", 0.2),
    ]
    row = record.to_row()
    assert list(row) == [key for key, _ in expected]
    for key, value in expected:
        assert row[key] == value or (isinstance(value, float) and math.isclose(row[key], value, abs_tol=1e-15)), key
        assert type(row[key]) is type(value), key
