"""Config groups and hardware.check: every yaml parses, bad keys are named, devices are reported."""

from pathlib import Path

import pytest
import yaml

import hardware
import hardware.drivers
import hardware.emulation
import hardware.protocol
import hardware.safety
from hardware.device_check import check_devices, format_reports
from hardware.hardware_config import HardwareConfig
from hardware.trial_timing import TrialTiming
from methods.errors import ConfigError

CONF = Path(__file__).resolve().parents[2] / "conf"
LAB = {
    "robot1": {"port": "/dev/lab1", "arm_port": "/dev/arm1"},
    "robot2": {"port": "/dev/lab2", "arm_port": "/dev/arm2"},
}


@pytest.mark.parametrize(
    "package", [hardware, hardware.drivers, hardware.emulation, hardware.protocol, hardware.safety]
)
def test_every_exported_name_resolves(package):
    for name in package.__all__:
        assert getattr(package, name) is not None


@pytest.mark.parametrize("kind", ["emulated", "opencr", "dynamixel", "canopen"])
def test_every_hardware_yaml_parses_once_the_ports_are_set(kind):
    cfg = yaml.safe_load((CONF / "hardware" / f"{kind}.yaml").read_text())
    if kind != "emulated":
        with pytest.raises(ConfigError, match="port"):
            HardwareConfig.from_config(cfg, 0.08)
        for name in ("robot1", "robot2"):
            cfg["robots"][name].update(LAB[name])
        with pytest.raises(ConfigError, match="yes"):  # pytest's stdin is no terminal: no torque-on prompt
            HardwareConfig.from_config(cfg, 0.08)
        cfg["yes"] = True
    config = HardwareConfig.from_config(cfg, 0.08)
    assert config.kind == kind and len(config.robots) == 2
    assert not config.check
    assert all(not plan.any for plan in config.faults.values())


def test_sim_yaml_parses():
    timing = TrialTiming.from_config(yaml.safe_load((CONF / "sim" / "hardware.yaml").read_text()))
    assert timing.realtime is None and timing.comm_failure_budget == 5


def test_fault_section_by_time_and_step():
    config = HardwareConfig.from_config(
        {
            "kind": "emulated",
            "faults": {
                "drop_reply_rate": 0.1,
                "robots": ["robot2"],
                "overload": {"robot": "robot1", "device_id": 12, "at_step": 25},
                "port_gone": {"robot": "robot2", "at_s": 3.0},
            },
        },
        dt_s=0.08,
    )
    assert config.faults["robot1"].drop_reply_rate == 0.0 and config.faults["robot2"].drop_reply_rate == 0.1
    assert config.faults["robot1"].overload_device_id == 12
    assert config.faults["robot1"].overload_at_s == pytest.approx(2.0)
    assert config.faults["robot2"].port_gone_at_s == 3.0


@pytest.mark.parametrize(
    ("cfg", "key"),
    [
        ({"kind": "ethercat"}, "kind"),
        ({"kind": "emulated", "latency": 3}, "latency"),
        ({"kind": "emulated", "bus_watchdog_ms": 30}, "bus_watchdog_ms"),
        (
            {"kind": "emulated", "faults": {"overload": {"robot": "robot3", "device_id": 1, "at_s": 1}}},
            "faults.overload.robot",
        ),
        ({"kind": "emulated", "faults": {"port_gone": {"robot": "robot1"}}}, "faults.port_gone"),
        ({"kind": "emulated", "faults": {"drop_reply_rate": 0.7, "corrupt_crc_rate": 0.7}}, "faults"),
        (
            {"kind": "emulated", "device": "dynamixel", "robots": {"robot1": {"wheel_ids": [1]}}},
            "robots.robot1.wheel_ids",
        ),
        ({"kind": "emulated", "device": "dynamixel", "robots": {"robot1": {"arm_ids": [1, 2, 3, 4]}}}, "robots.robot1"),
        ({"kind": "opencr", "robots": {"robot1": {"port": "/dev/a", "baud_rate": 9600}}}, "robots.robot1.baud_rate"),
        ({"kind": "opencr", "faults": {"drop_reply_rate": 0.1}}, "faults"),
    ],
)
def test_bad_hardware_config_names_its_key(cfg, key):
    with pytest.raises(ConfigError) as info:
        HardwareConfig.from_config(cfg, 0.08)
    assert info.value.key == key


def test_bad_sim_config_names_its_key():
    with pytest.raises(ConfigError) as info:
        TrialTiming.from_config({"name": "hardware", "realtime": "sometimes"})
    assert info.value.key == "realtime"  # the harness adds the group's prefix (bench/sim_registry.py)
    with pytest.raises(ConfigError) as info:
        TrialTiming.from_config({"name": "hardware", "comm_failure_budget": -2})
    assert info.value.key == "comm_failure_budget"


@pytest.mark.parametrize("device", ["opencr", "dynamixel", "canopen"])
def test_check_devices_reports_every_emulated_device(device):
    reports = check_devices({"kind": "emulated", "device": device})
    expected = {"opencr": 2, "dynamixel": 14, "canopen": 14}[device]
    assert len(reports) == expected and all(r.ok for r in reports)
    text = format_reports(reports)
    assert len(text.splitlines()) == expected + 1
    if device == "dynamixel":
        models = {r.device_id: r.model for r in reports if r.robot == "robot1"}
        assert models[1] == "XM430-W210 (1030)" and models[12] == "XM430-W350 (1020)"
        assert all(r.firmware == "46" and "torque off" in r.state for r in reports)


@pytest.mark.parametrize(
    ("device", "robot1", "ids"),
    [
        ("dynamixel", {"wheel_ids": [3, 4], "arm_ids": [21, 22, 23, 24], "extra_ids": [25]}, {3, 4, *range(21, 26)}),
        ("opencr", {"device_id": 5}, {5}),
    ],
)
def test_the_emulated_check_answers_at_the_configured_ids(device, robot1, ids):
    reports = check_devices({"kind": "emulated", "device": device, "robots": {"robot1": robot1, "robot2": {}}})
    assert all(r.ok for r in reports), format_reports(reports)
    assert ids <= {r.device_id for r in reports if r.robot == "robot1"}


def test_check_devices_reports_an_unreachable_port():
    reports = check_devices(
        {"kind": "opencr", "robots": {"robot1": {"port": "/dev/no-such-1"}, "robot2": {"port": "/dev/no-such-2"}}}
    )
    assert [r.ok for r in reports] == [False, False]
    assert "/dev/no-such-1" in reports[0].state


def test_a_canopen_trial_without_its_can_bus_names_the_bus(tmp_path):
    """No CAN interface: the start-up failure says so (not an arm ping), and the safe stop says why the
    drives could not be stopped instead of a KeyError."""
    import os
    import subprocess
    import sys

    ptys = [os.openpty() for _ in range(2)]  # arm ports with nothing behind them
    try:
        proc = subprocess.run(
            [sys.executable, "-m", "bench", "sim=hardware", "hardware=canopen", "hardware.can_channel=lf-no-such-can",
             "hardware.yes=true",
             *(f"hardware.robots.robot{i + 1}.arm_port={os.ttyname(ptys[i][1])}" for i in range(2)),
             "log_mcap=false", "progress=false", f"hydra.run.dir={tmp_path}/run"],
            capture_output=True, text=True, timeout=120, cwd=tmp_path, env={**os.environ, "LF_SQP_KERNEL": "python"},
        )
    finally:
        for master, slave in ptys:
            os.close(master)
            os.close(slave)
    assert proc.returncode == 1, proc.stderr
    assert "cannot open CAN interface socketcan" in proc.stderr and "KeyError" not in proc.stderr
    assert "CAN interface not open" in proc.stderr
