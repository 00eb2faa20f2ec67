"""The real robots behind the backend protocol: Dynamixel Protocol 2.0 (dynamixel_sdk), OpenCR, CANopen.

`HardwareBackend` is the backend of ``sim=hardware``; `check_devices` serves
``hardware.check=true``. The emulators (``hardware=emulated``) live in `hardware.emulation`,
the safety layer in `hardware.safety`, the bus drivers in `hardware.drivers`.
"""

import importlib
from typing import Any

#: Exported name -> the module it lives in, imported on first access: the bus drivers (canopen,
#: python-can, dynamixel_sdk) cost about 0.15 s to import and only ``sim=hardware`` needs them.
_HOME = {
    "check_devices": "hardware.device_check",
    "format_reports": "hardware.device_check",
    "HardwareBackend": "hardware.hardware_backend",
    "HardwareConfig": "hardware.hardware_config",
    "TrialTiming": "hardware.trial_timing",
}

__all__ = [
    "HardwareBackend",
    "HardwareConfig",
    "TrialTiming",
    "check_devices",
    "format_reports",
]


def __getattr__(name: str) -> Any:
    """An exported name, its module imported on first access (PEP 562)."""
    if name not in _HOME:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_HOME[name]), name)
    globals()[name] = value
    return value
