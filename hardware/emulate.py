"""``python -m hardware.emulate opencr|dynamixel|canopen``: the two robots' emulators, for a lab's own tools.

Prints one line per robot naming its serial port (a pty, opened like ``/dev/ttyACM0``) and, for
``canopen``, the CAN interface and channel of its drives, then serves on the wall clock (the
OpenCR's 20 ms firmware loops included) until Ctrl-C. python-can's ``virtual`` bus reaches only
this process: give ``--can-interface socketcan --can-channel vcan0`` for other programs.
"""

from __future__ import annotations

import argparse
import math
import signal
import sys
import threading

from hardware.emulation.emulated_rig import EmulatedRig
from hardware.hardware_config import EMULATED_DEVICES, ROBOTS
from methods.robot_state import Pose2D

#: Where the emulated robots stand (the paper's start) and rest (the OMX "init pose") [m, rad].
_POSES = (Pose2D(1.0, -1.0, math.pi), Pose2D(1.65, -1.0, math.pi))
_REST_RAD = (0.0, -1.57, 1.37, 0.26)


def describe(rig: EmulatedRig, robot: str) -> str:
    """One line: the robot, what answers on its port, and the port (and CAN channel)."""
    port = rig.port_name(robot)
    ids = sorted(rig.buses[robot].devices)
    if rig.device == "opencr":
        return f"{robot}: OpenCR (ID {ids[0]}, Waffle_OpenManipulator firmware 5) on {port}"
    line = f"{robot}: XM430 IDs {', '.join(map(str, ids))} on {port}"
    if rig.device == "canopen":
        nodes = ", ".join(str(d.node_id) for d in rig.drives[robot])
        line += f"; CiA 402 drives (nodes {nodes}) on CAN {rig.can_interface}:{rig.can_channel}"
    return line


def main(argv: list[str] | None = None) -> int:
    """Start the emulators, print their ports, serve until Ctrl-C (exit 0) or SIGTERM."""
    parser = argparse.ArgumentParser(prog="python -m hardware.emulate", description=__doc__.splitlines()[0])
    parser.add_argument("device", choices=EMULATED_DEVICES)
    parser.add_argument("--can-interface", default="virtual", help="python-can interface of the drives (canopen)")
    parser.add_argument("--can-channel", default=None, help="CAN channel (canopen)")
    args = parser.parse_args(argv)
    rig = EmulatedRig(
        args.device, ROBOTS, 0.033, 0.287, {}, realtime=True, seed=0,
        can_interface=args.can_interface, can_channel=args.can_channel,
    )  # fmt: skip
    for robot, pose in zip(ROBOTS, _POSES, strict=True):
        rig.place(robot, pose, _REST_RAD)
    stop = threading.Event()
    # Ctrl-C and SIGTERM end the serving explicitly: a SIGINT that the parent ignored (nohup, a
    # background job, a test runner) would otherwise be ignored here too, as Python inherits it.
    for signum in (signal.SIGINT, signal.SIGTERM):
        signal.signal(signum, lambda *_: stop.set())
    try:
        rig.start()
        for robot in ROBOTS:
            print(describe(rig, robot), flush=True)
        print("serving; Ctrl-C to stop", file=sys.stderr, flush=True)
        while not stop.wait(0.2):
            pass
    except KeyboardInterrupt:
        pass
    finally:
        rig.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main())
