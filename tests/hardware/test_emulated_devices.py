"""The emulated devices on their own: corrupt input never acted on, CiA 402 drives (OpenCR: its own file)."""

import math
import time

import canopen
import pytest
from canopen.profiles.p402 import BaseNode402
from hypothesis import given, settings
from hypothesis import strategies as st

from hardware.cia402_dictionary import cia402_dictionary
from hardware.emulation.base_ground_truth import BaseGroundTruth
from hardware.emulation.cia402_drive import Cia402Drive
from hardware.emulation.command_log import CommandLog
from hardware.emulation.robot_emulators import dynamixel_robot_bus
from hardware.protocol import Packet, PacketParser


def _write(bus, device_id, address, data, now):
    return bus.handle(Packet(device_id, 0x03, bytes((address & 0xFF, address >> 8)) + bytes(data)), now)


@settings(max_examples=60, deadline=None)
@given(st.integers(min_value=0, max_value=15), st.integers(min_value=1, max_value=255), st.binary(max_size=40))
def test_a_corrupted_write_is_never_acted_on(position, flip, noise):
    log = CommandLog()
    bus = dynamixel_robot_bus(log, BaseGroundTruth(0.033, 0.287))
    frame = bytearray(Packet(12, 0x03, bytes((116, 0, 0x00, 0x0A, 0, 0))).encode())
    frame[position] ^= flip  # any one byte changed: header, ID, length, instruction, data or CRC
    parser = PacketParser()
    packets = parser.feed(noise + bytes(frame) + noise)
    while parser.pending:
        packets += parser.expire()
    for packet in packets:
        bus.handle(packet, 0.0)
    assert log.history(12, "goal_position") == []
    assert bus.devices[12].table.get("goal_position") == 2048


@pytest.fixture
def can_pair():
    channel = f"test-can-{time.monotonic_ns()}"
    drives_net = canopen.Network()
    drives_net.connect(interface="virtual", channel=channel, receive_own_messages=False)
    host_net = canopen.Network()
    host_net.connect(interface="virtual", channel=channel, receive_own_messages=False)
    log = CommandLog()
    drive = Cia402Drive(7, 4096, -1, log=log)
    drive.attach(drives_net)
    node = BaseNode402(7, cia402_dictionary(7))
    host_net.add_node(node)
    yield drive, node, host_net, log
    host_net.disconnect()
    drives_net.disconnect()


def test_cia402_drive_state_machine_and_profile_velocity(can_pair):
    drive, node, network, log = can_pair
    assert node.sdo[0x1000].raw == 0x00020192
    node.nmt.state = "PRE-OPERATIONAL"
    node.setup_402_state_machine(read_pdos=True)
    node.sdo[0x607E].raw = 0xC0  # reversed polarity (a mirrored right wheel)
    node.sdo[0x2100].raw = 0  # no command timeout for this test
    node.nmt.state = "OPERATIONAL"
    network.sync.start(0.01)
    try:
        node.op_mode = "PROFILED VELOCITY"
        assert node.op_mode == "PROFILED VELOCITY"
        node.state = "OPERATION ENABLED"
        assert drive.state == "OPERATION ENABLED"
    finally:
        network.sync.stop()
    received = drive.rpdo_received  # the state machine's own controlword frames
    node.rpdo[1]["Controlword"].raw = 0x0F
    node.rpdo[1]["Target velocity"].raw = 4096  # one turn per second
    node.rpdo[1].transmit()
    assert drive.wait_rpdo(received + 1, 1.0)
    travel = sum(drive.step(0.002, 0.002 * (k + 1)) for k in range(500))
    speed = 2 * math.pi  # one turn per second, reached at the wheel's 60 rad/s^2
    assert travel == pytest.approx(speed * 1.0 - 0.5 * speed * speed / 60.0, rel=1e-3)  # forward, shaft backwards
    assert drive.motor.velocity_radps < 0
    assert log.last(7, "target_velocity").value == 4096


def test_cia402_drive_command_timeout_and_overload(can_pair):
    drive, node, network, _ = can_pair
    node.nmt.state = "PRE-OPERATIONAL"
    node.setup_402_state_machine(read_pdos=True)
    node.sdo[0x2100].raw = 200  # 200 ms command timeout
    network.sync.start(0.01)
    try:
        node.op_mode = "PROFILED VELOCITY"
        node.state = "OPERATION ENABLED"
    finally:
        network.sync.stop()
    received = drive.rpdo_received
    node.rpdo[1]["Controlword"].raw = 0x0F
    node.rpdo[1]["Target velocity"].raw = 2048
    node.rpdo[1].transmit()
    assert drive.wait_rpdo(received + 1, 1.0)
    for k in range(100):  # 0.2 s with the command, then silence
        drive.step(0.002, 0.002 * (k + 1))
    assert drive.state == "OPERATION ENABLED"
    for k in range(100, 300):
        drive.step(0.002, 0.002 * (k + 1))
    assert drive.state == "QUICK STOP ACTIVE" and drive.timeouts == 1
    assert abs(drive.motor.velocity_radps) < 1e-9
    drive.raise_overload()
    assert node.sdo[0x6041].raw & 0x4F == 0x08  # FAULT
    assert node.sdo[0x603F].raw == 0x2310


def _step_response(profile_acceleration):
    """Time [s] an emulated XM430-W350 takes to 90 % of a 0.5 rad goal step, and its largest |acceleration|."""
    bus = dynamixel_robot_bus(CommandLog(), BaseGroundTruth(0.033, 0.287))
    servo = bus.devices[12]
    _write(bus, 12, 108, profile_acceleration.to_bytes(4, "little"), 0.0)
    _write(bus, 12, 64, b"\x01", 0.0)
    _write(bus, 12, 116, (2048 + 326).to_bytes(4, "little"), 0.0)  # 326 ticks = 0.5 rad
    t, v0, peak, reached = 0.0, 0.0, 0.0, None
    while t < 1.0:
        t += 0.002
        bus.advance_to(t)
        peak = max(peak, abs(servo.motor.velocity_radps - v0) / 0.002)
        v0 = servo.motor.velocity_radps
        if reached is None and servo.motor.position_rad >= 0.45:
            reached = t
    return reached, peak


def test_the_arm_follows_the_profile_written_and_steps_without_one():
    """XM430 Profile Acceleration (108): 0 = no profile, a goal step at full torque; else the ramp it sets."""
    step_s, step_peak = _step_response(0)
    ramp_s, ramp_peak = _step_response(100)  # ROBOTIS turtlebot3_manipulation: 100 x 214.577 rev/min^2
    assert ramp_peak == pytest.approx(100 * 214.577 * 2 * math.pi / 3600, rel=0.02)  # 37.5 rad/s^2
    assert step_peak > 5 * ramp_peak
    assert step_s < 0.15 < ramp_s
