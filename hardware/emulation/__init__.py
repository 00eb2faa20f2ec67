"""Device emulators: Protocol 2.0 devices (XM430, OpenCR) on a pty and CiA 402 drives on a virtual CAN bus."""

import importlib
from typing import Any

#: Exported name -> the module it lives in, imported on first access: `Cia402Drive` brings canopen
#: and python-can (about 0.1 s), which only the CANopen emulation needs.
_HOME = {
    "BaseGroundTruth": "hardware.emulation.base_ground_truth",
    "Cia402Drive": "hardware.emulation.cia402_drive",
    "CommandLog": "hardware.emulation.command_log",
}

__all__ = ["BaseGroundTruth", "Cia402Drive", "CommandLog"]


def __getattr__(name: str) -> Any:
    """An exported name, its module imported on first access (PEP 562)."""
    if name not in _HOME:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_HOME[name]), name)
    globals()[name] = value
    return value
