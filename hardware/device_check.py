"""``hardware.check=true``: ping every configured device and report its model, firmware and state."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from hardware.drivers.robot_io import DeviceReport
from hardware.hardware_config import HardwareConfig
from hardware.robot_io_factory import build_emulated_rig, build_robot_ios
from methods.backend_protocol import RobotLimits
from methods.errors import HardwareFault

#: Geometry and limits used only to build the drivers for a check (nothing is commanded).
_CHECK_LIMITS = RobotLimits(
    max_linear_mps=0.26,
    max_angular_radps=1.82,
    max_linear_accel_mps2=1.0,
    max_angular_accel_radps2=4.0,
    wheel_radius_m=0.033,
    wheel_separation_m=0.287,
    joint_lower_rad=np.array([-0.9, -0.57, -0.3, -0.5]) * np.pi,
    joint_upper_rad=np.array([0.9, 0.5, 0.44, 0.65]) * np.pi,
    joint_velocity_radps=np.full(4, 4.0),
)


def check_devices(hardware_cfg: Mapping[str, Any], limits: RobotLimits | None = None) -> list[DeviceReport]:
    """Open every configured port, ping and read every device, write nothing; one report per device.

    With ``hardware=emulated`` the emulators are started for the check. A port that cannot be
    opened gives one report for the robot with the reason.

    Args:
        hardware_cfg: The ``hardware`` group.
        limits: The robots' limits (only used to build the drivers); the Waffle Pi's by default.

    Returns:
        Reports in robot order: ``robot``, ``device``, ``device_id``, ``model``, ``firmware``,
        ``state``, ``ok``.
    """
    config = HardwareConfig.from_config({**hardware_cfg, "check": True}, dt_s=0.08)  # no torque-on
    lim = limits or _CHECK_LIMITS
    rig = None
    if config.emulated:
        rig = build_emulated_rig(config, lim, realtime=True, seed=0, with_faults=False).start()
    ios, master = build_robot_ios(config, lim, rig)
    reports: list[DeviceReport] = []
    try:
        for io in ios:
            try:
                _open_for_check(io)
            except HardwareFault as exc:
                reports.append(DeviceReport(io.name, exc.device, -1, "unreachable", "", exc.reason, False))
                continue
            reports.extend(io.report())
    finally:
        for io in ios:
            io.close()
        if master is not None:
            master.disconnect()
        if rig is not None:
            rig.stop()
    return reports


def format_reports(reports: list[DeviceReport]) -> str:
    """The reports as an aligned text table, one device per line, for the CLI to print."""
    rows = [("robot", "device", "ID", "model", "firmware", "state", "")]
    for r in reports:
        rows.append(
            (
                r.robot,
                r.device,
                str(r.device_id) if r.device_id >= 0 else "-",
                r.model,
                r.firmware,
                r.state,
                "ok" if r.ok else "PROBLEM",
            )
        )
    widths = [max(len(row[k]) for row in rows) for k in range(6)]
    lines = []
    for row in rows:
        cells = [row[k].ljust(widths[k]) for k in range(6)] + [row[6]]
        lines.append("  ".join(cells).rstrip())
    return "\n".join(lines)


def _open_for_check(io: Any) -> None:
    """Open the ports of ``io`` without the model checks of a trial's start-up."""
    port = getattr(io, "port", None)
    if port is not None:
        port.open()
    wheels = getattr(io, "wheels", None)
    if wheels is not None:
        wheels.master.connect()
