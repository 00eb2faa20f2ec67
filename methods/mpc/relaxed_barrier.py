"""Relaxed logarithmic barrier (Feller & Ebenbauer 2017) for soft inequality constraints h >= 0."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from methods.errors import check_positive


class BarrierTerms(NamedTuple):
    """Value and element-wise derivatives of a barrier evaluated on an array of margins.

    Attributes:
        value: Sum of the barrier over every margin.
        gradient: d value / d h, same shape as h.
        hessian: d^2 value / d h^2 (the Hessian is diagonal in h), same shape as h.
    """

    value: float
    gradient: np.ndarray
    hessian: np.ndarray


class RelaxedBarrier:
    """The relaxed log barrier B(h), C2-continuous, convex and defined for every h.

    B(h) = -mu ln h for h > delta; below delta the quadratic extension
    B(h) = mu (((h - 2 delta) / delta)^2 / 2 - 1/2 - ln delta) takes over, so a violated
    constraint costs a finite, growing penalty instead of infinity.

    Args:
        mu: Barrier weight mu > 0.
        delta: Relaxation margin delta > 0 (in the unit of h).

    Raises:
        ConfigError: ``mu`` or ``delta`` is not positive.
    """

    def __init__(self, mu: float, delta: float) -> None:
        self.mu = check_positive("barrier_mu", mu)
        self.delta = check_positive("barrier_delta", delta)
        self._log_delta = float(np.log(self.delta))

    def __call__(self, h: np.ndarray) -> BarrierTerms:
        """Evaluate the barrier on margins ``h`` (any shape)."""
        h = np.asarray(h, dtype=float)
        mu, delta = self.mu, self.delta
        inside = h > delta
        safe = np.where(inside, h, 1.0)
        ratio = (h - 2.0 * delta) / delta
        value = np.where(inside, -mu * np.log(safe), mu * (0.5 * (ratio * ratio - 1.0) - self._log_delta))
        gradient = np.where(inside, -mu / safe, mu * ratio / delta)
        hessian = np.where(inside, mu / (safe * safe), mu / (delta * delta))
        return BarrierTerms(float(np.sum(value)), gradient, hessian)

    def value(self, h: np.ndarray) -> float:
        """Sum of the barrier over the margins ``h``."""
        h = np.asarray(h, dtype=float)
        inside = h > self.delta
        ratio = (h - 2.0 * self.delta) / self.delta
        vals = np.where(
            inside,
            -self.mu * np.log(np.where(inside, h, 1.0)),
            self.mu * (0.5 * (ratio * ratio - 1.0) - self._log_delta),
        )
        return float(np.sum(vals))

    def box(self, z: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> BarrierTerms:
        """Barrier of lower <= z <= upper: B(z - lower) + B(upper - z), derivatives w.r.t. z."""
        lo = self(np.asarray(z) - lower)
        hi = self(upper - np.asarray(z))
        return BarrierTerms(lo.value + hi.value, lo.gradient - hi.gradient, lo.hessian + hi.hessian)

    def box_value(self, z: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> float:
        """Value only of `box`."""
        z = np.asarray(z)
        return self.value(z - lower) + self.value(upper - z)
