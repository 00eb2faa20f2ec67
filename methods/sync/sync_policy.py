"""What a synchronisation policy offers: per step, each robot's target waypoint, stop flag and speed scale."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

from methods.errors import ConfigError
from methods.quick_init import quick_init


@quick_init
@dataclass(frozen=True, slots=True)
class SyncDecision:
    """The policy's word for the next control period.

    Attributes:
        targets: Index p of each robot's current target waypoint (robot1, robot2).
        stopped: Whether each robot must stand still this period.
        speed_scale: Factor in [0, 1] on each robot's nominal linear speed.
        done: Whether both robots have passed their last waypoint.
        advanced: Whether the targets moved on at this decision (for logging target switches).
    """

    targets: tuple[int, int]
    stopped: tuple[bool, bool]
    speed_scale: tuple[float, float] = (1.0, 1.0)
    done: bool = False
    advanced: bool = False


class SyncPolicy(Protocol):
    """Keeps the two bases in step along their target sequences P_1, P_2 (same length n_d)."""

    def reset(self, targets_xy: np.ndarray, reach_radius_m: float) -> SyncDecision:
        """Start over with targets (2, n_d, 2) in [m] and the reachability radius rho_d in [m]."""
        ...

    def update(self, base_xy: np.ndarray) -> SyncDecision:
        """Decide from both bases' positions (2, 2) [m] after the last period."""
        ...


def check_targets(targets_xy: np.ndarray) -> np.ndarray:
    """Return the two robots' targets as a float array (2, n_d >= 2, 2) [m], or raise `ConfigError`."""
    targets = np.asarray(targets_xy, dtype=float)
    if targets.ndim != 3 or targets.shape[0] != 2 or targets.shape[2] != 2 or targets.shape[1] < 2:
        raise ConfigError("targets_xy", f"must have shape (2, n_d >= 2, 2), got {targets.shape}")
    if not np.all(np.isfinite(targets)):
        raise ConfigError("targets_xy", "must be finite")
    return targets
