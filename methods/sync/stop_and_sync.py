"""Stop-and-Sync (paper, Algorithm 1): a robot that reaches its target waits until the other reaches its own."""

from __future__ import annotations

import math

import numpy as np

from methods.errors import HarnessError, check_positive
from methods.sync.sync_policy import SyncDecision, check_targets


class StopAndSync:
    """Both robots share one target index p; it advances only when both bases are within rho_d.

    A robot within rho_d of its target while the other is not is stopped (v = omega = 0) until the
    other arrives; then both move on together toward p + 1. A stopped robot counts as arrived even
    if it drifts out of rho_d while it waits (a real base coasts, odometry wanders): otherwise both
    could end up stopped with neither inside, and p would never advance. Robots start at waypoint 0, so the
    first target is waypoint 1. The policy is done once the last waypoint has been reached by both.
    """

    def __init__(self) -> None:
        self._targets: np.ndarray | None = None
        self._radius = 0.0
        self._p = 1
        self._stopped = [False, False]

    def reset(self, targets_xy: np.ndarray, reach_radius_m: float) -> SyncDecision:
        """Start at target 1 of ``targets_xy`` (2, n_d, 2) [m] with radius rho_d [m]."""
        self._targets = check_targets(targets_xy)
        self._target_rows = np.swapaxes(self._targets[:, :, :2], 0, 1).tolist()  # [p][robot] -> [x, y]
        self._radius = check_positive("reach_radius_m", reach_radius_m)
        self._p = 1
        self._stopped = [False, False]
        return self._decision(advanced=False)

    def update(self, base_xy: np.ndarray) -> SyncDecision:
        """Apply one iteration of Algorithm 1 to the bases' positions (2, 2) [m] after the last period."""
        if self._targets is None:
            raise HarnessError("StopAndSync.update() called before reset()")
        if self._p >= len(self._target_rows):
            return self._decision(advanced=False)
        # np.linalg.norm(targets - base_xy, axis=1)'s arithmetic on floats, robot by robot
        (x0, y0), (x1, y1) = np.asarray(base_xy, dtype=float).tolist()
        (t0x, t0y), (t1x, t1y) = self._target_rows[self._p]
        d0x, d0y, d1x, d1y = t0x - x0, t0y - y0, t1x - x1, t1y - y1
        inside = (
            math.sqrt(d0x * d0x + d0y * d0y) <= self._radius or self._stopped[0],
            math.sqrt(d1x * d1x + d1y * d1y) <= self._radius or self._stopped[1],
        )
        advanced = False
        if inside[0] and inside[1]:
            self._p += 1
            self._stopped = [False, False]
            advanced = True
        elif inside[0]:
            self._stopped[0] = True
        elif inside[1]:
            self._stopped[1] = True
        return self._decision(advanced=advanced)

    def _decision(self, *, advanced: bool) -> SyncDecision:
        n_d = len(self._target_rows) if self._targets is not None else 0
        done = self._p >= n_d
        p = min(self._p, n_d - 1)
        stopped = (True, True) if done else (self._stopped[0], self._stopped[1])
        return SyncDecision((p, p), stopped, (1.0, 1.0), done, advanced)  # targets, stopped, speed_scale, ...
