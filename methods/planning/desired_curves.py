"""Both robots' desired end-effector curves T_a from the exact geometry of the load-centre path.

A scenario's segment path (lines and arcs) or a plan's Dubins curves give the load centre's pose
as a function of its arc length s. Each end of the rod is the rigid image of that pose
(`Formation.end_points`), so the two desired points at the same s are exactly the rod's length
apart, at every s and not only at the waypoints. The waypoints (0.25 m apart by default) stay the
base methods' targets; this module is the geometry between them (``reference=exact``), against the
paper's straight lines between waypoints (``reference=polyline``, `methods.planning.polyline`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple, Protocol

import numpy as np

from methods.planning.dubins_path import DubinsPath
from methods.planning.formation import Formation

#: The choices of the trial-wide ``reference`` key: how desired trajectories are drawn.
REFERENCES = ("polyline", "exact")

#: Step [m] along the load-centre path of the precomputed samples a projection starts from.
COARSE_STEP_M = 0.005
#: Samples per refinement round of a projection (each round narrows the step by this factor / 2).
REFINE_SAMPLES = 101
#: Refinement rounds: 5 mm -> 0.1 mm -> 2 µm steps.
REFINE_ROUNDS = 2


class CentrePath(Protocol):
    """A load-centre path parameterised by its arc length."""

    @property
    def length_m(self) -> float:
        """Arc length in [m]."""

    def sample(self, s: np.ndarray) -> np.ndarray:
        """(n, 4) rows (x [m], y [m], heading [rad], signed curvature [1/m]) at arc lengths ``s``."""


class DubinsChain:
    """Consecutive Dubins motions (a plan's `PlanResult.pieces`) as one path of the load centre.

    Args:
        pieces: The motions in order, each starting where the last ends.
    """

    def __init__(self, pieces: Sequence[DubinsPath]) -> None:
        if not pieces:
            raise ValueError("a Dubins chain needs at least one piece")
        self.pieces = tuple(pieces)
        self._starts = np.concatenate([[0.0], np.cumsum([p.length_m for p in self.pieces])])

    @property
    def length_m(self) -> float:
        """Total arc length in [m]."""
        return float(self._starts[-1])

    def sample(self, s: np.ndarray) -> np.ndarray:
        """Poses at arc lengths ``s`` in [m] (clamped to the path) as (n, 4) rows."""
        s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, self.length_m)
        which = np.clip(np.searchsorted(self._starts, s, side="right") - 1, 0, len(self.pieces) - 1)
        out = np.empty((s.size, 4))
        for k in np.unique(which):
            mask = which == k
            piece = self.pieces[k]
            out[mask] = piece.at(np.clip(s[mask] - self._starts[k], 0.0, piece.length_m))
        return out


class CurveProjection(NamedTuple):
    """The nearest point of a desired curve to a query point.

    Attributes:
        point: (3,) nearest point in [m].
        s: Load-centre arc length of that point in [m].
        distance: Distance from the query point (over the projected axes) in [m].
    """

    point: np.ndarray
    s: float
    distance: float


class DesiredCurves:
    """The exact desired end-effector curves of robot1 and robot2.

    Args:
        centre: The load-centre path (a `SegmentPath` or a `DubinsChain`).
        formation: How the rod is carried (which end each robot holds).
        height_m: Height z of both curves in [m].
        waypoint_s: (n_d,) load-centre arc lengths of the waypoints in [m], increasing.
    """

    def __init__(self, centre: CentrePath, formation: Formation, height_m: float, waypoint_s: np.ndarray) -> None:
        self.centre = centre
        self.formation = formation
        self.height_m = float(height_m)
        self.waypoint_s = np.asarray(waypoint_s, dtype=float)
        self._length_m = float(centre.length_m)  # a SegmentPath sums its pieces on each call
        self._offsets = [(float(bx), float(by)) for bx, by in formation.offset_body()]
        n = max(2, math.ceil(centre.length_m / COARSE_STEP_M) + 1)
        self._coarse_s = np.linspace(0.0, centre.length_m, n)
        self._coarse = self.points(self._coarse_s)

    @property
    def length_m(self) -> float:
        """Arc length of the load-centre path in [m]."""
        return self._length_m

    def points(self, s: np.ndarray) -> np.ndarray:
        """(2, n, 3) desired points of robot1 and robot2 at load-centre arc lengths ``s`` [m]."""
        s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, self.length_m)
        ends = self.formation.end_points(self.centre.sample(s))
        return np.concatenate([ends, np.full((2, s.size, 1), self.height_m)], axis=2)

    def robot_points(self, robot: int, s: np.ndarray) -> np.ndarray:
        """(n, 3) desired points of ``robot`` alone at load-centre arc lengths ``s`` [m] (``points()[robot]``).

        The same arithmetic as `Formation.end_points` for that end only: a projection's refining
        rounds need one robot's curve, not both.
        """
        s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, self._length_m)
        poses = self.centre.sample(s)
        c, sn = np.cos(poses[:, 2]), np.sin(poses[:, 2])
        bx, by = self._offsets[robot]
        out = np.empty((s.size, 3))
        out[:, 0] = poses[:, 0] + c * bx - sn * by
        out[:, 1] = poses[:, 1] + sn * bx + c * by
        out[:, 2] = self.height_m
        return out

    def tangents(self, robot: int, s: np.ndarray) -> np.ndarray:
        """(n, 2) unit direction of travel of ``robot``'s curve at load-centre arc lengths ``s``."""
        heading = self.formation.end_headings(self.centre.sample(np.atleast_1d(s)))[robot]
        return np.stack([np.cos(heading), np.sin(heading)], axis=1)

    def dense(self, robot: int, step_m: float = 0.01) -> np.ndarray:
        """(m, 3) points of ``robot``'s curve every ``step_m`` of load-centre arc length (for drawing)."""
        n = max(2, math.ceil(self.length_m / step_m) + 1)
        return self.points(np.linspace(0.0, self.length_m, n))[robot]

    def s_of_waypoint(self, index: int) -> float:
        """Load-centre arc length of waypoint ``index`` (clamped to the waypoints) in [m]."""
        return float(self.waypoint_s[min(max(index, 0), self.waypoint_s.size - 1)])

    def project(self, robot: int, query: np.ndarray, s_lo: float = 0.0, s_hi: float | None = None,
                axes: int = 2) -> CurveProjection:
        """Nearest point of ``robot``'s curve to ``query`` for s in [s_lo, s_hi], measured on ``axes``.

        The nearest of the precomputed samples (5 mm apart) is refined twice on finer samples
        around it, each time taking the nearest point of the chords between them. The point
        returned lies on the curve; it is within a few nanometres of the true foot along the
        curve, and its distance is exact to round-off (the error is of second order).

        Args:
            robot: 0 for robot1, 1 for robot2.
            query: Point in [m] (at least ``axes`` coordinates).
            s_lo: Smallest load-centre arc length searched [m].
            s_hi: Largest one [m] (default: the path's end).
            axes: Number of leading coordinates the distance uses (2: in the X-Y plane).
        """
        s_hi = self.length_m if s_hi is None else min(float(s_hi), self.length_m)
        s_lo = min(max(float(s_lo), 0.0), s_hi)
        q = np.asarray(query, dtype=float)[:axes]
        i0 = max(0, int(np.searchsorted(self._coarse_s, s_lo, side="right")) - 1)
        i1 = min(self._coarse_s.size, int(np.searchsorted(self._coarse_s, s_hi, side="left")) + 1)
        s = np.clip(self._coarse_s[i0:i1], s_lo, s_hi)
        pts = self._coarse[robot, i0:i1]
        best_s = _nearest_on_chords(s, pts[:, :axes], q)
        step = float(s[1] - s[0]) if s.size > 1 else 0.0
        for _ in range(REFINE_ROUNDS):
            if step <= 0.0:
                break
            s = _linspace(max(s_lo, best_s - step), min(s_hi, best_s + step))
            best_s = _nearest_on_chords(s, self.robot_points(robot, s)[:, :axes], q)
            step = float(s[1] - s[0])
        point = self.robot_points(robot, np.array([best_s]))[0]  # on the curve itself, not on a chord
        return CurveProjection(point, best_s, float(np.linalg.norm(point[:axes] - q)))


#: 0, 1, ..., REFINE_SAMPLES - 1, the ramp `_linspace` scales.
_RAMP = np.arange(REFINE_SAMPLES, dtype=float)
_RAMP.setflags(write=False)


def _linspace(lo: float, hi: float) -> np.ndarray:
    """``np.linspace(lo, hi, REFINE_SAMPLES)`` with the same arithmetic, without its argument handling."""
    div = REFINE_SAMPLES - 1
    step = (hi - lo) / div
    y = _RAMP * step if step != 0 else _RAMP / div * (hi - lo)
    y += lo
    y[-1] = hi
    return y


def _nearest_on_chords(s: np.ndarray, pts: np.ndarray, q: np.ndarray) -> float:
    """Arc length of the nearest point to ``q`` on the chords between consecutive samples ``pts``.

    ``pts`` holds only the coordinates the distance is measured on (as many as ``q``).
    """
    if s.size == 1:
        return float(s[0])
    a = pts[:-1]
    d = pts[1:] - a
    len_sq = np.einsum("ij,ij->i", d, d)
    along = np.einsum("ij,ij->i", q - a, d)
    if len_sq.all():  # no repeated sample: the division needs no guard
        t = along / len_sq
    else:
        t = np.divide(along, len_sq, out=np.zeros_like(along), where=len_sq > 0)
    t = np.minimum(np.maximum(t, 0.0), 1.0)
    gap = a + t[:, None] * d - q
    k = int(np.argmin(np.sqrt(np.add.reduce(gap * gap, axis=1))))  # np.linalg.norm's arithmetic
    return float(s[k] + t[k] * (s[k + 1] - s[k]))


class CurveView:
    """One robot's exact curve behind the interface of `Polyline.project` (segments between waypoints).

    Args:
        curves: Both robots' curves.
        robot: 0 for robot1, 1 for robot2.
    """

    def __init__(self, curves: DesiredCurves, robot: int) -> None:
        self.curves = curves
        self.robot = robot
        self.waypoints = curves.points(curves.waypoint_s)[robot]

    @property
    def n_segments(self) -> int:
        """Number of waypoint segments (waypoints minus one)."""
        return int(self.curves.waypoint_s.size - 1)

    def project(self, query: np.ndarray, first: int = 0, last: int | None = None, axes: int = 2):
        """Nearest point of the curve to ``query`` between waypoint ``first`` and waypoint ``last + 1``.

        Returns:
            A `methods.planning.polyline.Projection`: the point on the curve, the waypoint segment
            holding it, the fraction of that segment's arc length, and the distance.
        """
        from methods.planning.polyline import Projection

        last = self.n_segments - 1 if last is None else min(last, self.n_segments - 1)
        first = max(0, min(first, last))
        ws = self.curves.waypoint_s
        found = self.curves.project(self.robot, query, ws[first], ws[last + 1], axes)
        segment = int(np.clip(np.searchsorted(ws, found.s, side="right") - 1, first, last))
        span = ws[segment + 1] - ws[segment]
        fraction = float(np.clip((found.s - ws[segment]) / span, 0.0, 1.0)) if span > 0 else 0.0
        return Projection(found.point, segment, fraction, found.distance)

    def tangents(self) -> np.ndarray:
        """(n_d, 2) unit directions of travel of the curve at the waypoints."""
        return self.curves.tangents(self.robot, self.curves.waypoint_s)

    def points(self, s: np.ndarray) -> np.ndarray:
        """(n, 3) points of the curve at load-centre arc lengths ``s`` [m]."""
        return self.curves.points(s)[self.robot]


def desired_trajectories(planned, reference: str) -> list:
    """Each robot's T_a as the trial uses it: `CurveView` for ``reference="exact"``, else `Polyline`.

    Waypoint lists carry no geometry beyond their points, so for them both choices give the polyline.

    Args:
        planned: The trial's `PlannedTrajectories`.
        reference: One of `REFERENCES`.
    """
    from methods.planning.polyline import Polyline

    if reference == "exact" and planned.curves is not None:
        return [CurveView(planned.curves, a) for a in range(2)]
    return [Polyline(planned.waypoints[a]) for a in range(2)]
