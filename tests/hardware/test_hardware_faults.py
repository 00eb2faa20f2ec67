"""Each injected fault's outcome: the trial completes or stops safely, with its reason, in one period."""

import time

import numpy as np
import pytest

from hardware.hardware_backend import HardwareBackend
from hardware.lifecycle import LifecycleState
from methods.robot_state import RobotCommand

FAST = {"name": "hardware", "realtime": False}


def _run(context, start_poses, start_joints, device, faults, steps=80, sim=None, **hardware):
    backend = HardwareBackend.from_config(
        sim or FAST, {"kind": "emulated", "device": device, "faults": faults, **hardware}, context
    )
    result = backend.reset(start_poses, start_joints)
    backend.worst_fresh_odometry_error_m = 0.0
    k = 0
    while result.failure is None and k < steps:
        result = backend.step(
            [RobotCommand(0.15, 0.2, start_joints[0] + 0.1), RobotCommand(0.15, -0.2, start_joints[1] - 0.1)]
        )
        k += 1
        for name, state in zip(("robot1", "robot2"), result.robots, strict=True):
            if result.failure is None and not result.signals[f"state_held_{name}"]:
                error = np.hypot(state.pose.x - state.pose_true.x, state.pose.y - state.pose_true.y)
                backend.worst_fresh_odometry_error_m = max(backend.worst_fresh_odometry_error_m, error)
    return backend, result, k


def _last(log, device_id, item):
    entry = log.last(device_id, item)
    assert entry is not None, f"device {device_id} never received {item}"
    return entry


def assert_safe_stopped(backend, robot, dt_s, arms="torque_off"):
    """The robot's emulator last received zero velocity and, for its arm, torque off (a hard stop) or a
    hold (a soft stop: slow profile, goal = the last position, torque on), within one period of the detection."""
    if arms == "hold":
        return _assert_held(backend, robot, dt_s)
    log = backend.rig.logs[robot]
    device = backend.config.device
    if device == "opencr":
        entries = [_last(log, 200, "cmd_velocity_linear_x"), _last(log, 200, "cmd_velocity_angular_z")]
        assert all(e.value == 0 for e in entries)
        torque = [_last(log, 200, "torque_joints")]
    elif device == "dynamixel":
        entries = [_last(log, dxl_id, "goal_velocity") for dxl_id in (1, 2)]
        assert all(e.value == 0 for e in entries)
        torque = [_last(log, dxl_id, "torque_enable") for dxl_id in (11, 12, 13, 14, 15)]
    else:
        left, right = backend.rig.drives[robot]
        entries = [_last(log, left.node_id, "target_velocity"), _last(log, right.node_id, "target_velocity")]
        assert all(e.value == 0 for e in entries)
        torque = [_last(log, dxl_id, "torque_enable") for dxl_id in (11, 12, 13, 14, 15)]
    assert all(e.value == 0 for e in torque)
    detected = backend.detected_wall_s
    for entry in entries + torque:
        assert entry.wall_s >= detected - 1e-3 and entry.wall_s - detected <= dt_s


def _assert_held(backend, robot, dt_s):
    log, detected = backend.rig.logs[robot], backend.detected_wall_s
    if backend.config.device == "opencr":
        entries = [_last(log, 200, "cmd_velocity_linear_x"), _last(log, 200, "cmd_velocity_angular_z")]
        assert all(e.value == 0 for e in entries)
        held = [_last(log, 200, "profile_velocity_write_joints"), _last(log, 200, "goal_position_write_joints")]
        assert _last(log, 200, "profile_velocity_joint_1").value == 20
        assert _last(log, 200, "torque_joints").value == 1
    else:
        entries = (
            [_last(log, dxl_id, "goal_velocity") for dxl_id in (1, 2)] if backend.config.device == "dynamixel" else []
        )
        assert all(e.value == 0 for e in entries)
        held = [_last(log, dxl_id, "goal_position") for dxl_id in (11, 12, 13, 14)]
        assert all(_last(log, dxl_id, "profile_velocity").value == 20 for dxl_id in (11, 12, 13, 14))
        assert all(_last(log, dxl_id, "torque_enable").value == 1 for dxl_id in (11, 12, 13, 14))
    for entry in entries + held:
        assert entry.wall_s >= detected - 1e-3 and entry.wall_s - detected <= dt_s
    assert backend.safe_stop_report.kind == "soft"


@pytest.mark.parametrize("device", ["opencr", "dynamixel"])
def test_ten_percent_dropped_replies_complete_or_stop_safely(context, start_poses, start_joints, device):
    backend, result, steps = _run(context, start_poses, start_joints, device, {"drop_reply_rate": 0.1})
    metrics = backend.metrics()
    assert metrics["emulator_replies_dropped"] > 0
    assert metrics["comm_failures"] > 0
    if result.failure is None:
        assert steps == 80
    # Held readings are caught up by the cumulative encoders at the next fresh one.
    assert backend.worst_fresh_odometry_error_m < 2e-3
    if result.failure is not None:
        assert "consecutive communication failures" in result.failure
        assert metrics["exit_reason"] in result.failure
        for robot in ("robot1", "robot2"):
            assert_safe_stopped(backend, robot, context.dt_s, arms="hold")  # the budget: a soft stop
    backend.close()


def test_corrupted_crc_is_never_taken_for_data(context, start_poses, start_joints, limits):
    backend, result, _ = _run(context, start_poses, start_joints, "opencr", {"corrupt_crc_rate": 0.05})
    assert backend.metrics()["emulator_replies_corrupted"] > 0
    for state in result.robots:
        assert np.all(state.joints >= limits.joint_lower_rad - 0.01) and np.all(state.joints <= limits.joint_upper_rad)
    assert backend.worst_fresh_odometry_error_m < 2e-3
    backend.close()


def test_delayed_replies_beyond_the_timeout_are_survived(context, start_poses, start_joints):
    faults = {"delay_reply_rate": 0.03, "delay_reply_s": 0.045}
    backend, result, _ = _run(context, start_poses, start_joints, "dynamixel", faults, latency_timer_ms=16)
    metrics = backend.metrics()
    assert metrics["emulator_replies_delayed"] > 0 and metrics["comm_failures"] > 0
    assert result.failure is None or "communication failures" in result.failure
    assert backend.worst_fresh_odometry_error_m < 2e-3
    backend.close()


OVERLOADS = [
    ("dynamixel", 12, "robot1/dxl12: hardware error: overload"),
    # behind OpenCR no alert bit and no error code reach the host (turtlebot3.cpp): the servo's
    # shutdown clears its Torque Enable and update_joint_status mirrors it in the readback at 199
    ("opencr", 12, "robot1/opencr: joint (199) torque readback fell to 0"),
    ("canopen", 1, "robot1/can1: drive fault: continuous over-current (overload)"),
]


@pytest.mark.parametrize(("device", "device_id", "words"), OVERLOADS)
def test_overload_bit_stops_the_trial_with_the_servo_and_its_error(
    context, start_poses, start_joints, device, device_id, words
):
    faults = {"overload": {"robot": "robot1", "device_id": device_id, "at_step": 20}}
    backend, result, steps = _run(context, start_poses, start_joints, device, faults)
    assert result.failure is not None and words in result.failure
    assert 20 <= steps <= 22
    assert backend.lifecycle.state is LifecycleState.ERROR
    assert backend.metrics()["exit_reason"].startswith(words)
    for robot in ("robot1", "robot2"):
        assert_safe_stopped(backend, robot, context.dt_s)
    backend.close()
    assert backend.lifecycle.state is LifecycleState.FINALIZED


@pytest.mark.parametrize("device", ["dynamixel", "opencr"])
def test_port_gone_stops_the_other_robot_and_the_lost_one_stops_itself(context, start_poses, start_joints, device):
    faults = {"port_gone": {"robot": "robot2", "at_step": 30}}
    backend, result, steps = _run(context, start_poses, start_joints, device, faults)
    assert result.failure is not None and "port lost" in result.failure and "robot2" in result.failure
    assert steps == 30
    assert_safe_stopped(backend, "robot1", context.dt_s)
    report = backend.safe_stop_report
    assert not report.ok and any(a.device.startswith("robot2") and not a.ok for a in report.actions)
    left = report.robot_states(("robot1", "robot2"))  # what the end report says each robot was left in
    assert left["robot1"] == "base stopped (zero velocity confirmed); arm torque off"
    assert left["robot2"].startswith("base NOT confirmed stopped") and "stale-command stop" in left["robot2"]
    assert "keeps its last goal" in left["robot2"]
    assert backend.metrics()["robots_left_in"].startswith("robot1: base stopped")
    # The second line: the unplugged robot's own stale-command stop (Bus Watchdog / OpenCR heartbeat).
    rig = backend.rig
    rig.clock.advance(1.0)
    bus = rig.buses["robot2"]
    bus.advance_to(rig.clock.now())
    if device == "dynamixel":
        assert all(bus.devices[i].watchdog_trips == 1 for i in (1, 2))
        assert all(abs(bus.devices[i].motor.velocity_radps) < 1e-9 for i in (1, 2))
    else:
        opencr = bus.devices[200]
        assert opencr.heartbeat_timeouts == 1
        assert all(abs(m.motor.velocity_radps) < 1e-9 for m in opencr.wheels)
    backend.close()


@pytest.mark.parametrize("device", ["dynamixel", "opencr"])
def test_frozen_encoder_stops_the_trial(context, start_poses, start_joints, device):
    """A frozen wheel encoder, on a direct bus or behind OpenCR (its present values stop changing): a hard stop."""
    faults = {"frozen_encoder": {"robot": "robot1", "device_id": 1, "at_step": 15}}
    backend, result, steps = _run(context, start_poses, start_joints, device, faults)
    assert result.failure is not None and "encoder of robot1 left wheel frozen" in result.failure
    assert steps <= 15 + 6
    for robot in ("robot1", "robot2"):
        assert_safe_stopped(backend, robot, context.dt_s)
    backend.close()


def test_ctrl_c_mid_transfer_ends_in_the_same_safe_stop(context, start_poses, start_joints):
    backend, result, _ = _run(context, start_poses, start_joints, "opencr", {}, steps=10)
    assert result.failure is None
    port = backend.ios[0].port
    real_read = port.packets.readTxRx

    def interrupted(handler, *args):
        port.packets.txPacket(handler, [0] * 14)  # leaves the SDK's busy flag set, as a real Ctrl-C would
        raise KeyboardInterrupt

    port.packets.readTxRx = interrupted
    with pytest.raises(KeyboardInterrupt):
        backend.step([RobotCommand(0.1, 0.0, start_joints[0])] * 2)
    port.packets.readTxRx = real_read
    assert backend.exit_reason == "interrupted (Ctrl-C)"
    assert backend.safe_stop_report.ok  # the port was not left busy: every device confirmed
    for robot in ("robot1", "robot2"):
        assert_safe_stopped(backend, robot, context.dt_s, arms="hold")
    backend.close()


def test_an_exception_in_the_harness_ends_in_a_stop_on_close(context, start_poses, start_joints):
    backend = HardwareBackend.from_config(FAST, {"kind": "emulated", "device": "dynamixel"}, context)
    with pytest.raises(RuntimeError), backend:
        backend.reset(start_poses, start_joints)
        for _ in range(5):
            backend.step([RobotCommand(0.1, 0.0, start_joints[0])] * 2)
        raise RuntimeError("bug in a controller")
    assert backend.exit_reason == "RuntimeError: bug in a controller"
    assert backend.lifecycle.state is LifecycleState.FINALIZED
    for robot in ("robot1", "robot2"):
        assert_safe_stopped(backend, robot, context.dt_s, arms="hold")


def test_missed_deadline_and_command_timeout_in_real_time(context, start_poses, start_joints):
    sim = {
        "name": "hardware",
        "realtime": True,
        "reset_joint_speed_radps": 4.0,
        "command_timeout_s": 0.3,
        "max_overrun_s": 0.25,
    }
    hardware = {"kind": "emulated", "device": "opencr", "initial_joints_rad": [0.0, -0.5, 0.6, -0.1]}
    backend = HardwareBackend.from_config(sim, hardware, context)
    with backend:
        assert backend.reset(start_poses, start_joints).failure is None
        for _ in range(5):
            assert backend.step([RobotCommand(0.1, 0.0, start_joints[0])] * 2).failure is None
        time.sleep(0.45)  # the harness hangs: the watchdog brakes the bases, the next period is late
        result = backend.step([RobotCommand(0.1, 0.0, start_joints[0])] * 2)
        metrics = backend.metrics()
    assert metrics["command_timeouts"] == 1
    assert any("command timeout" in text for _, text in backend.events)
    assert result.failure is not None and "missed control deadline" in result.failure
    assert metrics["loop_period_jitter_p99_s"] is not None


def _interrupt_once(io, phase):
    """Make ``io.phase`` raise KeyboardInterrupt on its next call (a Ctrl-C during the safe stop)."""
    real = getattr(io, phase)

    def interrupted(*args, **kwargs):
        setattr(io, phase, real)
        raise KeyboardInterrupt

    setattr(io, phase, interrupted)


def test_the_heap_is_frozen_for_the_trial_and_thawed_at_close(context, start_poses, start_joints):
    import gc

    backend, result, _ = _run(context, start_poses, start_joints, "opencr", {}, steps=3)
    assert result.failure is None
    assert gc.get_freeze_count() > 0  # collected and frozen before the first period
    backend.close()
    assert gc.get_freeze_count() == 0


@pytest.mark.parametrize("device", ["opencr", "dynamixel", "canopen"])
def test_the_heap_is_frozen_before_torque_on_and_the_first_counted_exchange(
    monkeypatch, context, start_poses, start_joints, device
):
    """Freeze, then activate, then the first exchange the failure budget counts (the arm move of the reset).

    With the freeze after the arm move, a full collection of the CLI's heap could fall in that move
    and hold the in-process emulators' threads for 50-100 ms: one SYNC cycle (20 ms) or status
    packet timed out before the first control period, only with the MCAP log off.
    """
    import gc

    from hardware.hardware_backend import HardwareBackend
    from hardware.safety.failure_budget import FailureBudget

    order = []
    real_freeze, real_activate, real_record = gc.freeze, HardwareBackend.activate, FailureBudget.record

    def freeze():
        order.append("freeze")
        real_freeze()

    def activate(self):
        order.append("activate")
        real_activate(self)

    def record(self, ok, reason=""):
        order.append("counted exchange")
        return real_record(self, ok, reason)

    monkeypatch.setattr(gc, "freeze", freeze)
    monkeypatch.setattr(HardwareBackend, "activate", activate)
    monkeypatch.setattr(FailureBudget, "record", record)
    backend = HardwareBackend.from_config(FAST, {"kind": "emulated", "device": device, "faults": {}}, context)
    with backend:
        assert backend.reset(start_poses, start_joints).failure is None
    assert order.count("freeze") == 1
    assert order.index("freeze") < order.index("activate") < order.index("counted exchange")


def test_a_second_ctrl_c_during_the_exit_safe_stop_still_stops_and_closes(context, start_poses, start_joints):
    import gc

    backend, result, _ = _run(context, start_poses, start_joints, "opencr", {}, steps=5)
    assert result.failure is None
    _interrupt_once(backend.ios[1], "hold_arms")  # the second Ctrl-C, half-way through the stop
    with pytest.raises(KeyboardInterrupt), backend:
        raise KeyboardInterrupt  # the first, between two steps
    assert backend.exit_reason == "interrupted (Ctrl-C)"
    report = backend.safe_stop_report
    assert report is not None and len(report.actions) >= 4  # every device was still tried, and it was kept
    assert backend.lifecycle.state is LifecycleState.FINALIZED  # close() ran: ports, emulators
    assert gc.get_freeze_count() == 0
    assert_safe_stopped(backend, "robot1", context.dt_s, arms="hold")


def test_a_ctrl_c_during_a_faults_safe_stop_keeps_the_fault_as_the_reason(context, start_poses, start_joints):
    faults = {"overload": {"robot": "robot1", "device_id": 12, "at_step": 5}}
    backend = HardwareBackend.from_config(FAST, {"kind": "emulated", "device": "dynamixel", "faults": faults}, context)
    with pytest.raises(KeyboardInterrupt), backend:
        result = backend.reset(start_poses, start_joints)
        assert result.failure is None
        _interrupt_once(backend.ios[1], "stop_base")
        for _ in range(20):
            backend.step([RobotCommand(0.1, 0.0, start_joints[0]), RobotCommand(0.1, 0.0, start_joints[1])])
    assert "overload" in backend.exit_reason
    assert backend.safe_stop_report is not None and "overload" in backend.safe_stop_report.reason
    assert backend.lifecycle.state is LifecycleState.FINALIZED


def test_canopen_start_up_at_half_the_replies_dropped_stops_the_drives_by_sdo(context, start_poses, start_joints):
    """Before `configure` the RPDO mapping is unknown: the zero-velocity stop goes by SDO (no KeyError)."""
    backend = HardwareBackend.from_config(
        FAST, {"kind": "emulated", "device": "canopen", "faults": {"drop_reply_rate": 0.5}}, context
    )
    with backend:
        result = backend.reset(start_poses, start_joints)
    assert result.failure is not None and result.failure.startswith("start-up:")
    assert "KeyError" not in result.failure and "Controlword" not in result.failure
    report = backend.safe_stop_report
    assert all(a.ok for a in report.actions if a.action == "zero velocity")
    assert "base stopped (zero velocity confirmed)" in backend.metrics()["robots_left_in"]
