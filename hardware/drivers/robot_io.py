"""What the backend needs from one robot's hardware, whatever the bus: the `RobotIO` protocol.

With the values it passes: a good reading (`RobotReading`), how a read or write went
(`IoOutcome`), one action of a safe stop (`StopAction`) and a device's check line (`DeviceReport`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np

from hardware.timing_stats import TimingStats
from methods.errors import HardwareFault

__all__ = ["DeviceReport", "IoOutcome", "RobotIO", "RobotReading", "StopAction"]


@dataclass(frozen=True)
class RobotReading:
    """One good reading of a robot's devices.

    Attributes:
        wheel_position_rad: (left, right) wheel angles, forward-positive, from power-up [rad].
        wheel_velocity_radps: (left, right) wheel speeds, forward-positive [rad/s].
        joints_rad: (4,) arm joint angles joint1..joint4 [rad].
        stamp_s: ``time.monotonic()`` when the reading completed [s].
    """

    wheel_position_rad: tuple[float, float]
    wheel_velocity_radps: tuple[float, float]
    joints_rad: np.ndarray
    stamp_s: float


@dataclass(frozen=True)
class IoOutcome:
    """How one read or write of a robot went.

    Attributes:
        ok: Whether every transaction succeeded.
        reading: The reading (reads that succeeded only).
        reason: Why it failed (one line), else ``""``.
        fault: A device fault that must stop the trial at once (a hardware error bit, a refused
            command), else None. Transient failures (timeouts, corrupt replies) have none.
        port_lost: Whether a serial port or CAN interface disappeared (also stops at once).
    """

    ok: bool
    reading: RobotReading | None = None
    reason: str = ""
    fault: HardwareFault | None = None
    port_lost: bool = False


@dataclass(frozen=True)
class StopAction:
    """One action of a safe stop and how it went.

    Attributes:
        device: Device name (``"robot1/dxl12"``).
        action: ``"zero velocity"``, ``"torque off"``, ``"quick stop"``.
        ok: Whether the device confirmed it.
        detail: Why not, else ``""``.
        wall_s: ``time.monotonic()`` when it was attempted [s].
    """

    device: str
    action: str
    ok: bool
    detail: str = ""
    wall_s: float = 0.0


@dataclass(frozen=True)
class DeviceReport:
    """What ``hardware.check=true`` prints for one device.

    Attributes:
        robot: Robot name.
        device: Device name (``"dxl12"``, ``"opencr"``, ``"can3"``).
        device_id: Bus ID (Dynamixel ID or CANopen node ID).
        model: Model name and number, or ``"no reply"``.
        firmware: Firmware version, or ``""``.
        state: Torque, operating mode, errors, voltage ... in words.
        ok: Whether it answered and reports no error.
    """

    robot: str
    device: str
    device_id: int
    model: str
    firmware: str
    state: str
    ok: bool


@runtime_checkable
class RobotIO(Protocol):
    """One robot's bus(es): wheels and arm.

    Lifecycle: `open` (ports, ping every device) -> `read_initial` (first good read of every
    device) -> `configure` (modes, limits) -> `enable` (goals = present state, torque on)
    -> `write` / `read` each period -> on a safe stop `send_stop_base` and `send_torque_off`
    (broadcast, no replies awaited, so every device has them within milliseconds) then
    `stop_base` and `torque_off` (each device confirmed) -> `release_base` -> `close`.
    """

    name: str
    round_trips: TimingStats

    def open(self) -> None:
        """Open the ports and ping every device; raise `HardwareFault` naming a missing one."""
        ...

    def read_initial(self) -> IoOutcome:
        """Read every device's full state once; nothing may be written before this succeeds."""
        ...

    def configure(self) -> None:
        """Put the devices in the modes the trial needs (torque off while EEPROM changes)."""
        ...

    def enable(self) -> None:
        """Hold the present state as the goal, then switch torque on."""
        ...

    def read(self) -> IoOutcome:
        """Read wheel positions and velocities and the joint angles."""
        ...

    def write(self, v_mps: float, omega_radps: float, joints_rad: np.ndarray) -> IoOutcome:
        """Send a base velocity [m/s, rad/s] and arm joint goals [rad] (already limited)."""
        ...

    def heartbeat(self) -> IoOutcome:
        """Tell the base controller the host is alive (OpenCR); no-op elsewhere."""
        ...

    def send_stop_base(self) -> StopAction:
        """Send zero wheel velocity to every wheel device at once, without waiting for replies."""
        ...

    def send_torque_off(self) -> StopAction:
        """Send torque off to every arm servo at once, without waiting for replies."""
        ...

    def stop_base(self) -> list[StopAction]:
        """Zero the wheel velocities on every wheel device and confirm each, trying each even if some fail."""
        ...

    def torque_off(self) -> list[StopAction]:
        """Switch torque off on every arm servo and confirm each, trying each even if some fail."""
        ...

    def hold_arms(self) -> list[StopAction]:
        """Soft stop of the arm: hold the last read position under a slow profile, torque kept on."""
        ...

    def set_goal_bounds(self, lower_rad: np.ndarray, upper_rad: np.ndarray) -> None:
        """Clamp later joint goals to [``lower_rad``, ``upper_rad``] [rad] (the joint limits by default)."""
        ...

    def release_base(self) -> list[StopAction]:
        """Unpower the wheels (at close, once they have been stopped)."""
        ...

    def report(self) -> list[DeviceReport]:
        """Ping and read every device for ``hardware.check``."""
        ...

    def close(self) -> None:
        """Release the ports (idempotent)."""
        ...
