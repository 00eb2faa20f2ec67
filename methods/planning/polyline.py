"""A piecewise-linear curve through waypoints: projection of a point and arc length (paper, Sec. III-B)."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from methods.errors import ConfigError

_FLOAT64 = np.dtype(np.float64)
#: A segment is skipped when its distance's lower bound exceeds the best by this much of the
#: coordinates' scale: some thousand times the round-off of either figure, so it cannot be nearer.
_BOUND_MARGIN = 1e-12
#: Below this scale of the coordinates [m] the margin's squares could leave the normal floats: no skipping.
_MIN_SCALE = 1e-100
#: Above this coordinate scale [m] squares overflow (inf, then NaN in the ordered search): no skipping.
_MAX_SCALE = 1e150


class Projection(NamedTuple):
    """The nearest point of a polyline to a query point.

    Attributes:
        point: (d,) nearest point on the polyline.
        segment: Index i of the segment [w_i, w_{i+1}] holding it.
        fraction: Position along that segment in [0, 1].
        distance: Distance from the query point (over the projected axes) in [m].
    """

    point: np.ndarray
    segment: int
    fraction: float
    distance: float


class Polyline:
    """The desired trajectory T_a approximated by line segments between its waypoints.

    Args:
        waypoints: (n, d) points, n >= 2, d = 2 or 3, in [m].
    """

    def __init__(self, waypoints: np.ndarray) -> None:
        w = np.asarray(waypoints, dtype=float)
        if w.ndim != 2 or w.shape[0] < 2:
            raise ConfigError("waypoints", f"must have shape (n >= 2, d), got {w.shape}")
        self.waypoints = w
        self._starts = w[:-1]
        self._deltas = np.diff(w, axis=0)
        self._lengths_sq = np.einsum("ij,ij->i", self._deltas, self._deltas)
        # plain floats for `project`: a handful of segments is searched each call, where NumPy's
        # per-call overhead outweighs its arithmetic
        self._start_rows = self._starts.tolist()
        self._delta_rows = self._deltas.tolist()
        self._rows_by_axes: dict[int, list[tuple[float, ...]]] = {}
        # 3-D searches start at the last 3-D answer and skip what cannot be nearer (`_nearest_3d`)
        self._mids_3d: list[tuple[float, float, float]] | None = None
        self._half_3d = 0.0
        self._extent = float(np.max(np.abs(w))) if w.size else 0.0
        self._hint_3d = 0

    @property
    def n_segments(self) -> int:
        """Number of segments (waypoints minus one)."""
        return int(self._deltas.shape[0])

    def project(self, query: np.ndarray, first: int = 0, last: int | None = None, axes: int = 2) -> Projection:
        """Nearest point to ``query`` over segments ``first``..``last`` (inclusive), measured on ``axes``.

        The perpendicular foot on each segment is clamped to the segment; the nearest one wins.
        With ``axes=2`` the distance is measured in the X-Y plane (the base's projection), and the
        returned point carries the polyline's full coordinates (height included).

        Args:
            query: Point in [m] (at least ``axes`` coordinates).
            first: First segment searched.
            last: Last segment searched (default: the last one).
            axes: Number of leading coordinates the distance uses.
        """
        n_seg = len(self._delta_rows)
        last = n_seg - 1 if last is None else min(last, n_seg - 1)
        first = max(0, min(first, last))
        if type(query) is np.ndarray and query.dtype is _FLOAT64 and query.ndim == 1:
            q = query.tolist()[:axes]  # the loop's points: the same floats as the conversion below
        else:
            q = np.asarray(query, dtype=float)[:axes].tolist()
        if last < 0 or len(q) != axes or axes not in (2, 3) or axes > len(self._delta_rows[0]):
            # a negative ``last`` slices from the end, a short query broadcasts: NumPy's rules decide
            return self._project_arrays(np.asarray(q), first, last, axes)
        rows = self._rows_by_axes.get(axes)
        if rows is None:
            # per segment: start and delta over the measured axes (x, y[, z]) and |delta|^2 there
            pairs = zip(self._start_rows, self._delta_rows, strict=True)
            rows = self._rows_by_axes[axes] = [(*a[:axes], *d[:axes], _dot(d, d, axes)) for a, d in pairs]
        # a scalar loop with the vectorised form's arithmetic (`_dot`, the foot clamped to its
        # segment, the first nearest kept): the same results to the bit, 2-3x faster at 3-10 segments.
        # A NaN distance can only be np.argmin's answer if it is the first NaN: it is kept and the
        # search ends; otherwise the first strictly nearer segment replaces the best.
        best, best_t, best_dist = first, 0.0, math.nan
        if axes == 2:
            qx, qy = q
            for i, (ax, ay, dx, dy, ll) in enumerate(rows[first : last + 1], first):
                t = 0.0
                if ll > 0.0:
                    t = ((qx - ax) * dx + (qy - ay) * dy) / ll
                    t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)  # np.clip's answer, NaN and -0.0 kept
                gx, gy = ax + t * dx - qx, ay + t * dy - qy
                dist = math.sqrt(gx * gx + gy * gy)
                if dist < best_dist:
                    best, best_t, best_dist = i, t, dist
                elif i == first or dist != dist:
                    best, best_t, best_dist = i, t, dist
                    if dist != dist:
                        break
        else:
            found = self._nearest_3d(rows, q, first, last)
            if found is not None:
                best, best_t, best_dist = found
                a, d = self._start_rows[best], self._delta_rows[best]
                point = np.array([a[0] + best_t * d[0], a[1] + best_t * d[1], a[2] + best_t * d[2]])
                return Projection(point, best, best_t, best_dist)
            qx, qy, qz = q
            for i, (ax, ay, az, dx, dy, dz, ll) in enumerate(rows[first : last + 1], first):
                t = 0.0
                if ll > 0.0:
                    t = (((qx - ax) * dx + (qz - az) * dz) + (qy - ay) * dy) / ll
                    t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
                gx, gy, gz = ax + t * dx - qx, ay + t * dy - qy, az + t * dz - qz
                dist = math.sqrt(gx * gx + gy * gy + gz * gz)
                if dist < best_dist:
                    best, best_t, best_dist = i, t, dist
                elif i == first or dist != dist:
                    best, best_t, best_dist = i, t, dist
                    if dist != dist:
                        break
        a, d = self._start_rows[best], self._delta_rows[best]
        if len(a) == 3:
            point = np.array([a[0] + best_t * d[0], a[1] + best_t * d[1], a[2] + best_t * d[2]])
        else:
            point = np.array([a[j] + best_t * d[j] for j in range(len(a))])
        return Projection(point, best, best_t, best_dist)

    def _nearest_3d(
        self, rows: list[tuple[float, ...]], q: list[float], first: int, last: int
    ) -> tuple[int, float, float] | None:
        """The ordered 3-D search's (segment, fraction, distance), found from the last answer outwards.

        The segment of the previous 3-D answer is computed first (a point moving along the curve
        is found there again); any other segment is skipped where a lower bound of its distance,
        |q - midpoint| minus the longest half segment, exceeds the best distance so far by more
        than round-off: it can neither be nearer nor tie. The others are computed with the
        ordered search's arithmetic; the nearest wins, the lower index on a tie. None where the
        ordered search must decide: a coordinate or a distance that is not finite, or coordinates
        below `_MIN_SCALE` or above `_MAX_SCALE` (the round-off argument needs normal, finite squares).
        """
        qx, qy, qz = q
        scale = abs(qx) + abs(qy) + abs(qz) + self._extent
        if not _MIN_SCALE <= scale < _MAX_SCALE:  # squares would overflow, or be so small they lose precision
            return None
        mids = self._mids_3d
        if mids is None:
            mids = self._mids_3d = [(a[0] + 0.5 * d[0], a[1] + 0.5 * d[1], a[2] + 0.5 * d[2])
                                    for a, d in zip(self._start_rows, self._delta_rows, strict=True)]
            self._half_3d = 0.5 * math.sqrt(max(r[6] for r in rows))
        slack = self._half_3d + _BOUND_MARGIN * scale
        best = start = min(max(self._hint_3d, first), last)
        best_t, best_dist = self._foot_3d(rows[start], qx, qy, qz)
        if best_dist != best_dist:
            return None
        reach = (best_dist + slack) ** 2
        for i in range(first, last + 1):
            mx, my, mz = mids[i]
            ex, ey, ez = qx - mx, qy - my, qz - mz
            if ex * ex + ey * ey + ez * ez > reach or i == start:
                continue
            t, dist = self._foot_3d(rows[i], qx, qy, qz)
            if dist < best_dist or (dist == best_dist and i < best):
                best, best_t, best_dist = i, t, dist
                reach = (best_dist + slack) ** 2
            elif dist != dist:
                return None
        self._hint_3d = best
        return best, best_t, best_dist

    @staticmethod
    def _foot_3d(row: tuple[float, ...], qx: float, qy: float, qz: float) -> tuple[float, float]:
        """Fraction and distance of the foot of (qx, qy, qz) on one segment's row, the ordered search's arithmetic."""
        ax, ay, az, dx, dy, dz, ll = row
        t = 0.0
        if ll > 0.0:
            t = (((qx - ax) * dx + (qz - az) * dz) + (qy - ay) * dy) / ll
            t = 0.0 if t < 0.0 else (1.0 if t > 1.0 else t)
        gx, gy, gz = ax + t * dx - qx, ay + t * dy - qy, az + t * dz - qz
        return t, math.sqrt(gx * gx + gy * gy + gz * gz)

    def _project_arrays(self, q: np.ndarray, first: int, last: int, axes: int) -> Projection:
        """`project` over arrays, for the inputs whose meaning NumPy's slicing and broadcasting decide."""
        starts = self._starts[first : last + 1]
        deltas = self._deltas[first : last + 1]
        d_axes = deltas[:, :axes]
        len_sq = np.einsum("ij,ij->i", d_axes, d_axes)
        along = np.einsum("ij,ij->i", q - starts[:, :axes], d_axes)
        t = np.clip(np.divide(along, len_sq, out=np.zeros_like(along), where=len_sq > 0), 0.0, 1.0)
        feet = starts + t[:, None] * deltas
        dist = np.linalg.norm(feet[:, :axes] - q, axis=1)
        best = int(np.argmin(dist))
        return Projection(feet[best].copy(), first + best, float(t[best]), float(dist[best]))

    def tangents(self) -> np.ndarray:
        """(n, d) unit tangents at the waypoints: forward differences, the last repeats (zero-length safe)."""
        d = np.vstack([self._deltas, self._deltas[-1:]])
        norms = np.linalg.norm(d, axis=1, keepdims=True)
        return np.divide(d, norms, out=np.zeros_like(d), where=norms > 0)


def _dot(u: list[float], v: list[float], n: int) -> float:
    """``np.einsum("ij,ij->i")``'s dot product of the first ``n`` (2 or 3) coordinates, in its order.

    NumPy (2.4, measured on 20 000 random rows) sums u0 v0 + u1 v1 for two columns and
    (u0 v0 + u2 v2) + u1 v1 for three; `np.linalg.norm` sums its squares in order.
    """
    if n == 2:
        return u[0] * v[0] + u[1] * v[1]
    return (u[0] * v[0] + u[2] * v[2]) + u[1] * v[1]
