"""HardwareBackend end to end against the emulators: every bus kind, odometry, lifecycle, close."""

import math
import os

import numpy as np
import pytest

from hardware.hardware_backend import HardwareBackend
from hardware.lifecycle import LifecycleState
from methods.backend_protocol import Backend
from methods.errors import BackendError, ConfigError
from methods.robot_state import Pose2D, RobotCommand

START_POSES = (Pose2D(1.0, -1.0, math.pi), Pose2D(1.65, -1.0, math.pi))
START_JOINTS = (np.array([0.0, -0.5, 0.6, -0.1]), np.array([0.05, -0.45, 0.55, -0.1]))

SIM = {"name": "hardware", "realtime": False}


def _backend(context, device, **hardware):
    return HardwareBackend.from_config(SIM, {"kind": "emulated", "device": device, **hardware}, context)


def _drive(backend, steps, v=0.15, omega=0.25):
    result = None
    for _ in range(steps):
        result = backend.step(
            [RobotCommand(v, omega, START_JOINTS[0] + 0.05), RobotCommand(v, -omega, START_JOINTS[1] - 0.05)]
        )
        if result.failure:
            return result
    return result


@pytest.mark.parametrize("device", ["opencr", "dynamixel", "canopen"])
def test_trial_runs_and_odometry_follows_the_true_motion(context, device):
    backend = _backend(context, device)
    assert isinstance(backend, Backend)
    with backend:
        first = backend.reset(START_POSES, START_JOINTS)
        assert first.failure is None and first.time_s == 0.0
        for state, pose, q in zip(first.robots, START_POSES, START_JOINTS, strict=True):
            assert (state.pose.x, state.pose.y, state.pose.theta) == (pose.x, pose.y, pose.theta)
            assert np.max(np.abs(state.joints - q)) < 0.02
            np.testing.assert_allclose(state.ee_position, context.arm.ee_world(state.pose, state.joints))
        result = _drive(backend, 50)
        assert result.failure is None
        assert result.time_s == pytest.approx(50 * 0.08)
        for state in result.robots:
            travelled = math.hypot(state.pose_true.x - 1.0, state.pose_true.y + 1.0)
            assert travelled > 0.3  # the robots did move
            assert math.hypot(state.pose.x - state.pose_true.x, state.pose.y - state.pose_true.y) < 2e-3
            assert state.v == pytest.approx(0.15, abs=0.01)
            np.testing.assert_allclose(state.ee_position, context.arm.ee_world(state.pose, state.joints))
        np.testing.assert_allclose(result.robots[0].joints, START_JOINTS[0] + 0.05, atol=0.01)
        assert {"bus_exchange_s", "loop_period_s", "comm_failures"} <= set(result.signals)
        metrics = backend.metrics()
    assert backend.lifecycle.state is LifecycleState.FINALIZED
    assert metrics["hardware"] == f"emulated/{device}"
    assert metrics["exit_reason"] is None and metrics["safe_stop"] is None
    assert metrics["bus_round_trip_p50_s"] > 0 and metrics["bus_round_trip_p99_s"] >= metrics["bus_round_trip_p50_s"]
    assert metrics["loop_period_jitter_p99_s"] is None  # not paced in real time


@pytest.mark.parametrize("arms", ["hold", "torque_off"])
def test_close_stops_the_bases_and_holds_the_arms_or_switches_torque_off(context, arms):
    """The trial's end is a soft stop: arms hold under a slow profile, unless soft_stop_arms=torque_off."""
    backend = _backend(context, "dynamixel", soft_stop_arms=arms)
    backend.reset(START_POSES, START_JOINTS)
    _drive(backend, 10)
    rig = backend.rig
    backend.close()
    backend.close()  # idempotent
    for robot in ("robot1", "robot2"):
        log = rig.logs[robot]
        assert log.last(1, "goal_velocity").value == 0
        assert log.last(2, "goal_velocity").value == 0
        for dxl_id in (11, 12, 13, 14):
            torque = log.last(dxl_id, "torque_enable").value
            if arms == "hold":
                assert torque == 1 and log.last(dxl_id, "profile_velocity").value == 20
                held = log.last(dxl_id, "goal_position").value
                assert held == rig.buses[robot].devices[dxl_id].table.get("goal_position")
            else:
                assert torque == 0
    metrics = backend.metrics()
    assert metrics["safe_stop_kind"] == ("soft" if arms == "hold" else "hard")
    left = "arm holding its last position, torque on" if arms == "hold" else "arm torque off"
    assert metrics["robots_left_in"].count(left) == 2
    assert "closed" in metrics["lifecycle_events"] and "activated" in metrics["lifecycle_events"]
    with pytest.raises(BackendError):
        backend.step([RobotCommand(0.0, 0.0, START_JOINTS[0])] * 2)


def test_nothing_is_written_before_the_first_good_read(context):
    backend = _backend(context, "opencr")
    with backend:
        backend.configure()  # opens, reads, configures: no goal yet
        for robot in ("robot1", "robot2"):
            log = backend.rig.logs[robot]
            assert log.history(200, "cmd_velocity_linear_x") == []
            assert log.history(200, "goal_position_joint_1") == []
        io = backend.ios[0]
        io.guard.waiting.add("opencr")  # pretend the first read had not happened
        from methods.errors import HardwareFault

        with pytest.raises(HardwareFault, match="first good read"):
            io.write(0.1, 0.0, START_JOINTS[0])
        assert backend.rig.logs["robot1"].history(200, "cmd_velocity_linear_x") == []


def test_limits_are_enforced_before_anything_is_sent(context, limits):
    backend = _backend(context, "opencr")
    with backend:
        backend.reset(START_POSES, START_JOINTS)
        wild = np.array([10.0, -10.0, 10.0, -10.0])
        for _ in range(30):
            backend.step([RobotCommand(5.0, 9.0, wild), RobotCommand(-5.0, -9.0, wild)])
        log = backend.rig.logs["robot1"]
        sent_v = [e.value / 100 for e in log.history(200, "cmd_velocity_linear_x")]
        sent_w = [e.value / 100 for e in log.history(200, "cmd_velocity_angular_z")]
        assert max(abs(v) for v in sent_v) <= limits.max_linear_mps + 0.005
        assert max(abs(w) for w in sent_w) <= limits.max_angular_radps + 0.005
        assert max(abs(b - a) for a, b in zip(sent_v, sent_v[1:], strict=False)) <= 1.0 * 0.08 + 0.01
        goals = [e.value for e in log.history(200, "goal_position_joint_2")]
        angles = [(g - 2048) * 2 * math.pi / 4096 for g in goals]
        assert min(angles) >= limits.joint_lower_rad[1] - 0.002
        steps = [abs(b - a) for a, b in zip(angles, angles[1:], strict=False)]
        assert max(steps) <= 4.0 * 0.08 + 0.002
        assert backend.metrics()["commands_clipped_steps"] == 30


def test_reset_moves_the_arms_slowly(context):
    backend = _backend(context, "dynamixel")
    with backend:
        backend.reset(START_POSES, START_JOINTS)
        goals = [e for e in backend.rig.logs["robot1"].history(12, "goal_position")]
    ticks = [e.value for e in goals]
    per_step = max(abs(b - a) for a, b in zip(ticks, ticks[1:], strict=False)) * 2 * math.pi / 4096
    assert per_step <= 0.5 * 0.08 + 0.002  # reset_joint_speed_radps x dt
    # from the rest pose (joint2 = -1.57) to the start joints (-0.5)
    assert abs((ticks[-1] - 2048) * 2 * math.pi / 4096 - START_JOINTS[0][1]) < 0.002


def test_bad_config_is_one_clear_error(context):
    with pytest.raises(ConfigError, match="device"):
        _backend(context, "usb")
    with pytest.raises(ConfigError, match="faults.drop_reply_rate"):
        _backend(context, "opencr", faults={"drop_reply_rate": 2.0})
    with pytest.raises(ConfigError, match="realtime"):
        HardwareBackend.from_config(
            {"name": "hardware", "realtime": False},
            {
                "kind": "opencr",
                "yes": True,
                "robots": {"robot1": {"port": "/dev/null"}, "robot2": {"port": "/dev/null"}},
            },
            context,
        )
    with pytest.raises(ConfigError, match="robots.robot1.port"):
        HardwareBackend.from_config(
            {"name": "hardware"}, {"kind": "dynamixel", "robots": {"robot1": {"port": "???"}}}, context
        )
    with pytest.raises(ConfigError, match="robots.robot2.prot"):
        _backend(context, "opencr", robots={"robot2": {"prot": "x"}})


def test_a_missing_port_fails_the_trial_with_a_reason(context):
    backend = HardwareBackend.from_config(
        {"name": "hardware"},
        {
            "kind": "opencr",
            "yes": True,
            "robots": {"robot1": {"port": "/dev/does-not-exist-1"}, "robot2": {"port": "/dev/nope-2"}},
        },
        context,
    )
    assert isinstance(backend, HardwareBackend)
    with backend:
        result = backend.reset(START_POSES, START_JOINTS)
    assert result.failure is not None and "does-not-exist-1" in result.failure


def test_explicit_lifecycle_configure_activate_deactivate(context):
    backend = _backend(context, "opencr")
    with backend:
        with pytest.raises(BackendError):
            backend.step([RobotCommand(0.0, 0.0, START_JOINTS[0])] * 2)
        backend.configure()
        assert backend.lifecycle.state is LifecycleState.INACTIVE
        backend.activate()
        report = backend.deactivate()
        assert report.ok and backend.lifecycle.state is LifecycleState.INACTIVE
        assert report.kind == "soft"  # arms held: the latch at 220 was written after the stop
        assert backend.rig.logs["robot1"].last(200, "goal_position_write_joints").value == 1
        assert backend.rig.logs["robot1"].last(200, "torque_joints").value == 1
        result = backend.reset(START_POSES, START_JOINTS)  # activates again
        assert result.failure is None and backend.lifecycle.state is LifecycleState.ACTIVE
        assert backend.rig.logs["robot1"].last(200, "torque_joints").value == 1
        assert _drive(backend, 5).failure is None
    assert [s.value for s in backend.lifecycle.history] == [
        "unconfigured",
        "inactive",
        "active",
        "inactive",
        "active",
        "finalized",
    ]


def test_ctrl_c_on_the_command_line_stops_safely_and_keeps_the_outputs(tmp_path):
    """SIGINT to `python -m bench` on the (paced) emulated robots: safe stop, outputs, one line, exit 130."""
    import json
    import signal
    import subprocess
    import sys
    import time

    run = tmp_path / "run"
    proc = subprocess.Popen(
        [sys.executable, "-m", "bench", "sim=hardware", "hardware=emulated", "sim.realtime=true", "log_mcap=true",
         f"hydra.run.dir={run}"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path,
        env={**os.environ, "LF_SQP_KERNEL": "python"},  # independent of the compiled kernel's build state
    )
    deadline = time.monotonic() + 60.0
    while not (run / "trial.mcap").exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.1)
    time.sleep(1.0)  # into the move to the start configuration (realtime: several seconds)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    lines = [ln for ln in err.splitlines() if ln.strip() and not ln.startswith("ik=proxsuite: SQP loop in Python")]
    assert len(lines) == 1 and lines[0].startswith("error: trial interrupted (Ctrl-C)"), err
    assert "Traceback" not in err
    metrics = json.loads((run / "metrics.json").read_text())
    assert metrics["failure"] == "interrupted (Ctrl-C)" and metrics["exit_reason"] == "interrupted (Ctrl-C)"
    assert metrics["safe_stop_confirmed"] == 1


@pytest.mark.slow  # timing-sensitive: a 35 ms scheduler stall on a loaded machine times out a reply too
def test_an_emulated_trial_does_not_depend_on_logging(tmp_path):
    """The same trial with and without the MCAP log: the same outcome, no spurious reply timeout.

    Before the backend froze the heap at reset, a full garbage collection of the CLI's heap in the
    middle of a trial paused the in-process emulators for 50-90 ms, past the reply timeout, at a
    step that depended on what else was allocated (the log), and the held state changed the trial.
    """
    import json
    import subprocess
    import sys

    out = {}
    for log in ("true", "false"):
        run = tmp_path / f"log_{log}"
        proc = subprocess.run(
            [sys.executable, "-m", "bench", "sim=hardware", "hardware=emulated", f"log_mcap={log}", "progress=false",
             "max_duration_s=14", f"hydra.run.dir={run}"],
            capture_output=True, text=True, timeout=180, cwd=tmp_path, env={**os.environ, "LF_SQP_KERNEL": "python"},
        )
        assert "Traceback" not in proc.stderr, proc.stderr
        out[log] = json.loads((run / "metrics.json").read_text())
    for m in out.values():
        assert m["comm_failures"] == 0, m
    assert out["true"]["load_length_error_max_m"] == out["false"]["load_length_error_max_m"]
    assert out["true"]["steps"] == out["false"]["steps"]
