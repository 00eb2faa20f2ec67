"""``python -m hardware.emulate``: one line per robot with its port, dynamixel_sdk answered, Ctrl-C ends it."""

import re
import signal
import subprocess
import sys

import pytest
from dynamixel_sdk import COMM_SUCCESS, PacketHandler

from hardware.drivers.dxl_port_handler import DxlPortHandler

EXPECT = {"opencr": (200, 0x5000), "dynamixel": (12, 1020), "canopen": (11, 1020)}


def _ignoring_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # what nohup or `cmd &` in a script leave to the child


@pytest.mark.parametrize("sigint_ignored", [False, True], ids=["sigint", "sigint_inherited_ignored"])
@pytest.mark.parametrize("device", ["opencr", "dynamixel", "canopen"])
def test_the_standalone_emulator_serves_dynamixel_sdk_until_ctrl_c(device, sigint_ignored):
    proc = subprocess.Popen(
        [sys.executable, "-m", "hardware.emulate", device], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=_ignoring_sigint if sigint_ignored else None,
    )
    try:
        lines = [proc.stdout.readline().strip() for _ in range(2)]
        assert [line.split(":")[0] for line in lines] == ["robot1", "robot2"], lines
        ports = [re.search(r" on (/dev/\S+?)(;|$)", line).group(1) for line in lines]
        if device == "canopen":
            assert all("CiA 402 drives" in line and "on CAN virtual:" in line for line in lines)
        dxl_id, model = EXPECT[device]
        for port_name in ports:
            port = DxlPortHandler(port_name)
            assert port.openPort() and port.setBaudRate(1_000_000)
            try:
                number, result, error = PacketHandler(2.0).ping(port, dxl_id)
                assert (number, result, error) == (model, COMM_SUCCESS, 0)
            finally:
                port.closePort()
        proc.send_signal(signal.SIGINT)
        assert proc.wait(timeout=20) == 0
        assert "Traceback" not in proc.stderr.read()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
