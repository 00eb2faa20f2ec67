"""A time-parameterised end-effector reference r(t) through desired waypoints (for the SLQ MPC)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from methods.errors import ConfigError, check_positive


class ReferenceTrajectory:
    """r(t) through waypoints reached at given times; held at the last one after.

    Between waypoints r(t) runs along the straight line (the paper's polyline), or, given a
    ``curve``, along the exact curve through them (`following`): the curve's parameter (the load
    centre's arc length) then moves linearly in time from waypoint to waypoint, so every robot whose
    curve shares that parameter is at the same load-centre pose at the same time.

    Args:
        waypoints: (n_d, 3) desired end-effector points in the world in [m], n_d >= 2.
        times_s: (n_d,) strictly increasing times in [s] at which the waypoints are reached,
            starting at 0.
        curve: Maps parameters s (k,) to points (k, 3) in [m]; ``None`` for straight lines.
        curve_s: (n_d,) increasing parameters of the waypoints on ``curve``.

    Raises:
        ConfigError: Wrong shapes, non-finite values, or times not starting at 0 and increasing.
    """

    def __init__(self, waypoints: np.ndarray, times_s: np.ndarray,
                 curve: Callable[[np.ndarray], np.ndarray] | None = None, curve_s: np.ndarray | None = None) -> None:
        w = np.array(waypoints, dtype=float)
        t = np.array(times_s, dtype=float).reshape(-1)
        if w.ndim != 2 or w.shape[0] < 2 or w.shape[1] != 3 or not np.all(np.isfinite(w)):
            raise ConfigError("waypoints", f"must be a finite (n_d >= 2, 3) array, got shape {w.shape}")
        if t.shape != (w.shape[0],) or not np.all(np.isfinite(t)):
            raise ConfigError("waypoint_times_s", f"must be finite with {w.shape[0]} entries, got {t.shape}")
        if t[0] != 0.0 or np.any(np.diff(t) <= 0.0):
            raise ConfigError("waypoint_times_s", "must start at 0 and increase strictly")
        self.waypoints = w
        self.times_s = t
        self.waypoints.setflags(write=False)
        self.times_s.setflags(write=False)
        # np.interp copies a strided column on every call: keep each coordinate contiguous
        self._columns = tuple(np.ascontiguousarray(w[:, i]) for i in range(3))
        if curve is not None:
            cs = np.array(curve_s, dtype=float).reshape(-1) if curve_s is not None else None
            if cs is None or cs.shape != t.shape or np.any(np.diff(cs) < 0.0):
                raise ConfigError("curve_s", f"must be {t.size} non-decreasing curve parameters")
            curve_s = cs
        self.curve = curve
        self.curve_s = curve_s

    def following(self, curve: Callable[[np.ndarray], np.ndarray], curve_s: np.ndarray) -> ReferenceTrajectory:
        """The same waypoints and times, along ``curve`` between them (parameters ``curve_s`` at the waypoints)."""
        return ReferenceTrajectory(self.waypoints, self.times_s, curve, curve_s)

    @classmethod
    def at_speed(cls, waypoints: np.ndarray, speed_mps: float) -> ReferenceTrajectory:
        """Parameterise by arc length: r(t) moves along the waypoints at ``speed_mps`` [m/s].

        Coincident consecutive waypoints get a tiny duration so the times stay increasing.
        """
        speed = check_positive("nominal_speed_mps", speed_mps)
        w = np.asarray(waypoints, dtype=float)
        if w.ndim != 2 or w.shape[0] < 2:
            raise ConfigError("waypoints", f"must have shape (n_d >= 2, 3), got {w.shape}")
        seg = np.linalg.norm(np.diff(w, axis=0), axis=1)
        return cls(w, np.concatenate([[0.0], np.cumsum(np.maximum(seg, 1e-9) / speed)]))

    @staticmethod
    def synchronised_times(waypoints: np.ndarray, speed_mps: float) -> np.ndarray:
        """Common waypoint times for several robots whose waypoints correspond one to one.

        Each segment lasts as long as the longest robot's segment takes at ``speed_mps``, so
        waypoint i of every robot is reached at the same time (the object's trajectory) and no
        robot's reference moves faster than ``speed_mps``.

        Args:
            waypoints: (robots, n_d, 3) desired end-effector points in [m].
            speed_mps: Largest reference speed in [m/s].

        Returns:
            (n_d,) times in [s] starting at 0.
        """
        speed = check_positive("nominal_speed_mps", speed_mps)
        w = np.asarray(waypoints, dtype=float)
        if w.ndim != 3 or w.shape[1] < 2:
            raise ConfigError("waypoints", f"must have shape (robots, n_d >= 2, 3), got {w.shape}")
        seg = np.linalg.norm(np.diff(w, axis=1), axis=2).max(axis=0)
        return np.concatenate([[0.0], np.cumsum(np.maximum(seg, 1e-9) / speed)])

    @property
    def duration_s(self) -> float:
        """Time at which the last waypoint is reached in [s]."""
        return float(self.times_s[-1])

    @property
    def end(self) -> np.ndarray:
        """(3,) last waypoint in [m]."""
        return self.waypoints[-1].copy()

    def sample(self, times_s: np.ndarray) -> np.ndarray:
        """Reference points (k, 3) in [m] at times (k,) in [s]; clamped to the first/last waypoint."""
        t = np.minimum(np.maximum(np.asarray(times_s, dtype=float), 0.0), self.times_s[-1])  # np.clip, faster
        if self.curve is not None:
            s = np.interp(np.ravel(t), self.times_s, self.curve_s)
            return np.asarray(self.curve(s), dtype=float).reshape(*np.shape(t), 3)
        out = np.empty(np.shape(t) + (3,))
        for i, column in enumerate(self._columns):
            out[..., i] = np.interp(t, self.times_s, column)
        return out
