"""Safe first runs: joints outside their limits, a slowed trial, a dry run, the prompt before torque-on."""

import io

import numpy as np
import pytest

from hardware.dynamixel_units import joint_rad_to_tick
from hardware.first_run import confirm_torque_on, require_confirmation_possible
from hardware.hardware_backend import HardwareBackend
from methods.errors import ConfigError, HardwareFault
from methods.robot_state import RobotCommand

FAST = {"name": "hardware", "realtime": False}
REST_OUTSIDE = [0.0, -0.5, 1.5, -0.1]  # joint3 at 1.5 rad, its limit 0.44 pi = 1.382 rad


@pytest.mark.parametrize("device", ["opencr", "dynamixel"])
def test_a_joint_outside_its_limits_refuses_the_start_in_one_line(context, start_poses, start_joints, device):
    backend = HardwareBackend.from_config(
        FAST, {"kind": "emulated", "device": device, "initial_joints_rad": REST_OUTSIDE}, context
    )
    with backend:
        result = backend.reset(start_poses, start_joints)
    assert result.failure is not None and "\n" not in result.failure
    assert "robot1 joint3 at 1.500 rad is outside its limits [-0.942, 1.382] rad" in result.failure
    assert "hardware.recover_joints=true" in result.failure


@pytest.mark.parametrize(
    ("device", "servo", "item"), [("opencr", 200, "goal_position_joint_3"), ("dynamixel", 13, "goal_position")]
)
def test_recover_joints_moves_in_slowly_without_a_jump(context, start_poses, start_joints, device, servo, item):
    hardware = {"kind": "emulated", "device": device, "initial_joints_rad": REST_OUTSIDE, "recover_joints": True}
    backend = HardwareBackend.from_config(FAST, hardware, context)
    with backend:
        result = backend.reset(start_poses, start_joints)
        assert result.failure is None, result.failure
        goals = [e.value for e in backend.rig.logs["robot1"].history(servo, item)]
        assert abs(goals[0] - joint_rad_to_tick(1.5)) <= 2  # the first goal is where the joint rests
        step_ticks = 0.5 * 0.08 / (2 * np.pi / 4096)  # sim.reset_joint_speed_radps x dt
        assert max(abs(b - a) for a, b in zip(goals[:-1], goals[1:], strict=True)) <= step_ticks + 2
        assert result.robots[0].joints == pytest.approx(start_joints[0], abs=0.03)
        result = backend.step([RobotCommand(0.0, 0.0, start_joints[0] + 2.0), RobotCommand(0.0, 0.0, start_joints[1])])
        assert backend.rig.logs["robot1"].last(servo, item).value <= joint_rad_to_tick(0.44 * np.pi)  # limits back


def test_speed_scale_slows_the_robots_and_keeps_the_trial_the_same(context, start_poses, start_joints):
    ends = {}
    for scale in (1.0, 0.5):
        hardware = {"kind": "emulated", "device": "dynamixel", "speed_scale": scale}
        backend = HardwareBackend.from_config(FAST, hardware, context)
        with backend:
            backend.reset(start_poses, start_joints)
            t0 = backend.rig.clock.now()
            for _ in range(25):
                result = backend.step(
                    [RobotCommand(0.1, 0.2, start_joints[0]), RobotCommand(0.1, -0.2, start_joints[1])]
                )
            assert result.failure is None
            assert result.time_s == pytest.approx(25 * 0.08)  # the trial's time
            assert backend.rig.clock.now() - t0 == pytest.approx(25 * 0.08 / scale)  # the robots' time
            assert result.robots[0].v == pytest.approx(0.1, abs=0.01)  # read back in trial time
            ends[scale] = result.robots[0].pose
            assert backend.metrics()["speed_scale"] == scale
    assert ends[0.5].x == pytest.approx(ends[1.0].x, abs=0.004)
    assert ends[0.5].y == pytest.approx(ends[1.0].y, abs=0.004)


def test_speed_scale_beyond_the_heartbeat_is_refused(context):
    with pytest.raises(ConfigError) as info:
        HardwareBackend.from_config(FAST, {"kind": "emulated", "device": "opencr", "speed_scale": 0.5}, context)
    assert info.value.key == "hardware.speed_scale"
    with pytest.raises(ConfigError, match="speed_scale"):
        HardwareBackend.from_config(FAST, {"kind": "emulated", "speed_scale": 0.0}, context)


def test_dry_run_runs_the_robots_config_on_the_emulators(context, start_poses, start_joints):
    hardware = {"kind": "dynamixel", "dry_run": True, "robots": {"robot1": {"port": "/dev/ttyUSB7"}}}
    backend = HardwareBackend.from_config(FAST, hardware, context)
    with backend:
        assert backend.config.emulated and backend.config.device == "dynamixel"
        assert backend.reset(start_poses, start_joints).failure is None
        assert backend.step([RobotCommand(0.1, 0.0, start_joints[0])] * 2).failure is None
        assert backend.metrics()["hardware"] == "emulated/dynamixel (dry run)"


class _Tty(io.StringIO):
    def isatty(self):
        return True


def test_torque_on_needs_a_yes_or_a_terminal():
    with pytest.raises(ConfigError) as info:
        require_confirmation_possible(False, io.StringIO())
    assert info.value.key == "yes"
    require_confirmation_possible(True, io.StringIO())
    require_confirmation_possible(False, _Tty())
    assert confirm_torque_on("robot1, robot2", ask=lambda prompt: "y")
    assert not confirm_torque_on("robot1, robot2", ask=lambda prompt: "")
    assert not confirm_torque_on("robot1, robot2", ask=lambda prompt: "no")

    def closed(prompt):
        raise EOFError

    assert not confirm_torque_on("robot1, robot2", ask=closed)


@pytest.mark.parametrize(
    ("device", "item", "low"), [("opencr", "battery_voltage", 1040), ("dynamixel", "present_input_voltage", 104)]
)
def test_a_low_supply_refuses_the_start(context, device, item, low):
    """OpenCR's battery (42, x 0.01 V) and each XM430's Present Input Voltage (144, x 0.1 V) at start-up."""
    backend = HardwareBackend.from_config(FAST, {"kind": "emulated", "device": device}, context)
    with backend:
        backend.rig = backend._make_rig()
        bus = backend.rig.buses["robot2"]
        target = bus.devices[200] if device == "opencr" else bus.devices[13]
        target.table.set(item, low)
        backend.rig.start()
        with pytest.raises(HardwareFault, match=r"supply at 10\.40 V, below 11\.0 V"):
            backend.configure()


@pytest.mark.parametrize(("scale", "expect"), [(1.0, (100, 500, 20)), (0.5, (25, 250, 10))])
def test_the_joints_profile_follows_the_config_and_the_speed_scale(context, start_poses, start_joints, scale, expect):
    """Profile Acceleration scales by s^2, the velocities by s: the arm's motion slows as the trial does."""
    hardware = {"kind": "emulated", "device": "dynamixel", "speed_scale": scale}
    backend = HardwareBackend.from_config(FAST, hardware, context)
    with backend:
        assert backend.reset(start_poses, start_joints).failure is None
        servo = backend.rig.buses["robot1"].devices[12].table
        assert (servo.get("profile_acceleration"), servo.get("profile_velocity")) == expect[:2]
    assert backend.rig.logs["robot1"].last(12, "profile_velocity").value == expect[2]  # the final soft stop's hold
    custom = HardwareBackend.from_config(
        FAST, {"kind": "emulated", "device": "opencr", "joint_profile_acceleration": 0}, context
    )
    with custom:
        assert custom.reset(start_poses, start_joints).failure is None
        assert custom.rig.buses["robot1"].devices[200].joints[0].profile_acceleration == 0  # none: a step
