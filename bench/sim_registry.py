"""The ``sim`` group's registry: the kinematic world, PyBullet, or the real (or emulated) robots.

Each choice's settings check their own keys; `SIMS.parse` adds ``sim.``, and the ``hardware``
group (read only with ``sim=hardware``) gets ``hardware.``. A choice also says what its backend
is before it is built (its settings' ``capabilities``), so no code tests a backend's name.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from bench.registry import Choice, Registry, under
from methods.backend_protocol import Backend, BackendContext
from sims.kinematic_backend import KinematicSettings
from sims.pybullet_config import PybulletConfig


def _kinematic(settings: KinematicSettings, context: BackendContext, hardware: Any = None) -> Backend:
    from sims.kinematic_backend import KinematicBackend

    return KinematicBackend(context, limit_acceleration=settings.limit_acceleration)


def _pybullet(settings: PybulletConfig, context: BackendContext, hardware: Any = None) -> Backend:
    from sims.pybullet_backend import PybulletBackend

    return PybulletBackend(settings, context)


def _hardware(settings: Any, context: BackendContext, hardware: Any = None) -> Backend:
    from hardware import HardwareBackend

    return HardwareBackend(settings, hardware, context)


def _check_pybullet(settings: PybulletConfig, *, dt_s: float, **_: Any) -> None:
    settings.check_period(dt_s)


def _timing_settings() -> type:
    from hardware import TrialTiming

    return TrialTiming


#: The ``sim`` group.
SIMS = Registry(
    "sim",
    {
        "kinematic": Choice(KinematicSettings, _kinematic),
        "pybullet": Choice(PybulletConfig, _pybullet, _check_pybullet),
        "hardware": Choice(_timing_settings(), _hardware),
    },
)


def parse_hardware(cfg: Mapping[str, Any] | None, dt_s: float) -> Any:
    """The ``hardware`` group's settings (`hardware.HardwareConfig`), keys under ``hardware.``."""
    from hardware import HardwareConfig

    return under("hardware", lambda: HardwareConfig.from_config(cfg or {}, dt_s))
