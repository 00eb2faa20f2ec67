import math

import numpy as np
import pytest

from bench.metrics import compute_metrics
from bench.step_record import RobotStepRecord, StepRecord
from methods.robot_state import Pose2D


def _robot(error, stopped=False, leader=False):
    ee = np.array([0.0, 0.0, 0.2])
    return RobotStepRecord(
        pose=Pose2D(0, 0, 0), pose_true=Pose2D(0, 0, 0), v_cmd=0.0 if stopped else 0.2, omega_cmd=0.0,
        joints=np.zeros(4), joints_cmd=np.zeros(4), ee=ee, ee_desired=ee + [error, 0.0, 0.0], target_index=1,
        stopped=stopped, is_leader=leader,
    )


def _record(k, errors, stopped=(False, False), leader=0, dl=0.0):
    robots = tuple(_robot(e, s, leader == a) for a, (e, s) in enumerate(zip(errors, stopped, strict=True)))
    return StepRecord(k, 0.08 * k, robots, 0.65 + dl, dl, 1e-4, 2e-4, 5e-4)


def test_errors_stops_and_roles():
    records = [
        _record(0, (0.0, 0.0)),
        _record(1, (0.001, 0.003), stopped=(True, False), dl=0.002),
        _record(2, (0.001, 0.004), stopped=(True, False), dl=-0.004),
        _record(3, (0.001, 0.002), stopped=(False, False)),
        _record(4, (0.002, 0.001), stopped=(True, False), leader=1),
    ]
    m = compute_metrics(records, load_length_m=0.65, dt_s=0.08, failure=None, wall_time_s=1.0)
    assert m["reached_goal"] and m["steps"] == 4 and m["duration_s"] == pytest.approx(0.32)
    assert m["load_length_error_max_m"] == pytest.approx(0.004)
    assert m["load_length_error_rms_m"] == pytest.approx(math.sqrt((0.002**2 + 0.004**2) / 5))
    assert m["stop_events"] == 2  # robot1 stopped twice: steps 1-2, then step 4
    assert m["stopped_time_s"] == pytest.approx(3 * 0.08)
    # step 4 has robot2 leading: its 0.001 m counts as the leader's error
    leader = [0.0, 0.001, 0.001, 0.001, 0.001]
    assert m["tracking_error_leader_rms_m"] == pytest.approx(float(np.sqrt(np.mean(np.square(leader)))))
    assert m["tracking_error_leader_max_m"] == pytest.approx(0.001)
    assert m["tracking_error_follower_max_m"] == pytest.approx(0.004)
    assert m["ik_leader_time_median_s"] == pytest.approx(1e-4)


def test_without_a_leader_the_leader_slot_fills_the_leader_column():
    records = [_record(k, (0.001, 0.003), leader=None) for k in range(3)]
    m = compute_metrics(records, load_length_m=0.65, dt_s=0.08, failure=None, wall_time_s=1.0, leader_slot=1)
    assert m["tracking_error_leader_rms_m"] == pytest.approx(0.003)
    assert m["tracking_error_follower_rms_m"] == pytest.approx(0.001)


def test_a_failed_trial_never_reached_its_goal():
    m = compute_metrics([_record(0, (0, 0))], load_length_m=0.65, dt_s=0.08, failure="time limit", wall_time_s=1)
    assert not m["reached_goal"] and m["failure"] == "time limit"


def test_the_reference_error_is_measured_against_r_t_only_where_there_is_one():
    import dataclasses

    records = []
    for k, lag in enumerate((0.0, 0.003, 0.004)):
        plain = _record(k, (0.0, 0.001), leader=None)
        # r(t) runs ahead of the end effector along the path by ``lag``: the along-track lag counts
        robots = tuple(dataclasses.replace(r, ee_reference=r.ee + [0.0, lag, 0.0]) for r in plain.robots)
        records.append(dataclasses.replace(plain, robots=robots))
    m = compute_metrics(records, load_length_m=0.65, dt_s=0.08, failure=None, wall_time_s=1.0)
    for robot in ("robot1", "robot2"):
        assert m[f"reference_error_{robot}_rms_m"] == pytest.approx(math.sqrt((0.003**2 + 0.004**2) / 3))
        assert m[f"reference_error_{robot}_max_m"] == pytest.approx(0.004)
    row = records[1].to_row()
    assert row["robot1_reference_error_m"] == pytest.approx(0.003) and row["robot2_ee_reference_y_m"] == 0.003
    # the cross-track tracking error is unchanged by the reference
    assert m["tracking_error_robot2_rms_m"] == pytest.approx(0.001)
    without = compute_metrics([_record(k, (0.0, 0.0)) for k in range(3)], load_length_m=0.65, dt_s=0.08,
                              failure=None, wall_time_s=1.0)
    assert not any(k.startswith("reference_error") for k in without)
    assert not any("reference" in c for c in _record(1, (0.0, 0.0)).to_row())


def test_every_run_records_its_provenance_and_leaves_no_empty_log(tmp_path):
    """metrics.json of a run (here one stopped by its time limit) names the code, the packages and the machine."""
    import json
    import subprocess
    import sys

    run = tmp_path / "run"
    proc = subprocess.run(
        [sys.executable, "-m", "bench", "sim=kinematic", "max_duration_s=0.4", "log_mcap=false", "progress=false",
         f"hydra.run.dir={run}"], capture_output=True, text=True, timeout=300, cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    metrics = json.loads((run / "metrics.json").read_text())
    assert len(metrics["git_commit"]) == 40 and isinstance(metrics["git_dirty"], bool)
    for key in ("version_pinocchio", "version_proxsuite", "version_pybullet", "version_ompl", "version_numpy"):
        assert metrics[key], key
    assert metrics["python_version"].count(".") == 2 and metrics["platform"]
    assert not list(run.rglob("*.log"))  # Hydra's job logging would leave an empty __main__.log


def test_rod_force_model_is_the_spring_on_the_true_length_error():
    records = [_record(0, (0.0, 0.0)), _record(1, (0.0, 0.0), dl=0.003), _record(2, (0.0, 0.0), dl=-0.005)]
    m = compute_metrics(records, load_length_m=0.65, dt_s=0.08, failure=None, wall_time_s=1.0, rod_stiffness_npm=200.0)
    assert m["rod_spring_force_max_n"] == pytest.approx(1.0)  # 200 N/m * 5 mm, compressed
    assert m["rod_spring_force_rms_n"] == pytest.approx(200.0 * math.sqrt((0.003**2 + 0.005**2) / 3))
    assert m["rod_spring_stiffness_npm"] == 200.0
    exact = compute_metrics(records[:1], load_length_m=0.65, dt_s=0.08, failure=None, wall_time_s=1.0,
                            rod_stiffness_npm=200.0)
    assert exact["rod_spring_force_max_n"] == 0.0
    bare = compute_metrics(records, load_length_m=0.65, dt_s=0.08, failure=None, wall_time_s=1.0)
    assert not any(k.startswith("rod_spring") for k in bare)
