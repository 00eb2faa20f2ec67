"""A load-centre path written as a start pose and a chain of straight lines and circular arcs."""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from methods.errors import ScenarioError


@dataclass(frozen=True)
class PathSegment:
    """One piece of a `SegmentPath`.

    Attributes:
        kind: ``"line"`` or ``"arc"``.
        length_m: Arc length of the piece along the load-centre path in [m], > 0.
        radius_m: Turn radius in [m] for an arc, ``inf`` for a line.
        turn: +1 for a left (counter-clockwise) turn, -1 for a right turn, 0 for a line.
    """

    kind: str
    length_m: float
    radius_m: float = math.inf
    turn: int = 0

    @property
    def curvature(self) -> float:
        """Signed curvature in [1/m] (positive turning left)."""
        return 0.0 if self.kind == "line" else self.turn / self.radius_m

    @staticmethod
    def from_mapping(data: object, key: str) -> PathSegment:
        """Parse ``{line: L}`` or ``{arc: {radius: R, angle_deg: A}}``; errors name ``key``.

        Args:
            data: The yaml item.
            key: Dotted scenario key of the item (``"path.segments[1]"``).

        Raises:
            ScenarioError: When the item is neither form, a length or radius is not > 0,
                or an arc's angle is zero.
        """
        if not isinstance(data, Mapping):
            raise ScenarioError(key, "must be a mapping {line: length} or {arc: {radius, angle_deg}}")
        present = [k for k in ("line", "arc") if data.get(k) is not None]
        extra = sorted(set(data) - {"line", "arc"})
        if extra:
            raise ScenarioError(f"{key}.{extra[0]}", "unknown key; a segment has exactly one of line, arc")
        if len(present) != 1:
            raise ScenarioError(key, "must have exactly one of line, arc")
        if present[0] == "line":
            length = _number(data["line"], f"{key}.line")
            if length <= 0:
                raise ScenarioError(f"{key}.line", f"length must be > 0 [m], got {length!r}")
            return PathSegment("line", length)
        arc = data["arc"]
        if not isinstance(arc, Mapping):
            raise ScenarioError(f"{key}.arc", "must be a mapping {radius: R, angle_deg: A}")
        unknown = sorted(set(arc) - {"radius", "angle_deg"})
        if unknown:
            raise ScenarioError(f"{key}.arc.{unknown[0]}", "unknown key; an arc has radius and angle_deg")
        for name in ("radius", "angle_deg"):
            if arc.get(name) is None:
                raise ScenarioError(f"{key}.arc.{name}", "is missing")
        radius = _number(arc["radius"], f"{key}.arc.radius")
        if radius <= 0:
            raise ScenarioError(f"{key}.arc.radius", f"must be > 0 [m], got {radius!r}")
        angle_deg = _number(arc["angle_deg"], f"{key}.arc.angle_deg")
        if angle_deg == 0:
            raise ScenarioError(f"{key}.arc.angle_deg", "an arc of zero angle is not a segment")
        return PathSegment("arc", radius * math.radians(abs(angle_deg)), radius, 1 if angle_deg > 0 else -1)


@dataclass(frozen=True)
class SegmentPath:
    """A planar path of the load centre: a start pose, then lines and arcs joined tangentially.

    Attributes:
        start: (x [m], y [m], heading [rad]) of the load centre at the start.
        segments: The pieces in order.
    """

    start: tuple[float, float, float]
    segments: tuple[PathSegment, ...]

    @property
    def length_m(self) -> float:
        """Total arc length of the load-centre path in [m]."""
        return float(sum(seg.length_m for seg in self.segments))

    @property
    def min_radius_m(self) -> float:
        """Smallest turn radius of any arc in [m] (``inf`` for lines only)."""
        return min((seg.radius_m for seg in self.segments), default=math.inf)

    def sample(self, s: np.ndarray) -> np.ndarray:
        """Poses of the load centre at arc lengths ``s``.

        Args:
            s: (n,) arc lengths in [m] along the path, each in [0, length_m].

        Returns:
            (n, 4) rows (x [m], y [m], heading [rad], signed curvature [1/m]); at a joint
            between two pieces the later piece's curvature is reported.
        """
        s = np.asarray(s, dtype=float).reshape(-1)
        ends = self._piece_ends
        if not (s <= ends[-1]).all():  # NaN fails too
            raise ValueError("arc lengths beyond the path's end")
        if s.size == 0:
            return np.empty((0, 4))
        # each sample belongs to the first piece whose end lies beyond it (the last piece keeps its end)
        piece = np.searchsorted(ends[:-1], s, side="right")
        first, final = int(piece.min()), int(piece.max())
        if first == final:  # the usual case: every sample on one piece
            s0, x, y, h = self._piece_starts[first]
            return _along(self.segments[first], x, y, h, s - s0)
        out = np.empty((s.size, 4))
        for i in range(first, final + 1):
            mask = piece == i
            if mask.any():
                s0, x, y, h = self._piece_starts[i]
                out[mask] = _along(self.segments[i], x, y, h, s[mask] - s0)
        return out

    @functools.cached_property
    def _piece_ends(self) -> np.ndarray:
        """(pieces,) arc length [m] where each piece ends (computed once)."""
        ends = np.array([s0 + seg.length_m for seg, (s0, *_) in zip(self.segments, self._piece_starts, strict=True)])
        ends.setflags(write=False)
        return ends

    @functools.cached_property
    def _piece_starts(self) -> tuple[tuple[float, float, float, float], ...]:
        """(arc length [m], x [m], y [m], heading [rad]) where each piece starts (computed once)."""
        starts = []
        x, y, h = self.start
        s0 = 0.0
        for seg in self.segments:
            starts.append((s0, x, y, h))
            x, y, h, _ = _along(seg, x, y, h, np.array([seg.length_m]))[0]
            s0 += seg.length_m
        return tuple(starts)

    def sample_evenly(self, spacing_m: float) -> np.ndarray:
        """Sample the path from its start to its end at equal steps no longer than ``spacing_m``.

        Args:
            spacing_m: Largest step along the load-centre path in [m].

        Returns:
            (n_d, 4) poses as in `sample`, the first at the start, the last at the end.
        """
        return self.sample(self.even_arc_lengths(spacing_m))

    def even_arc_lengths(self, spacing_m: float) -> np.ndarray:
        """Arc lengths [m] from the start to the end at equal steps no longer than ``spacing_m`` [m]."""
        n_steps = max(1, math.ceil(self.length_m / spacing_m - 1e-9))
        return np.linspace(0.0, self.length_m, n_steps + 1)

    @staticmethod
    def from_mapping(data: object, key: str = "path") -> SegmentPath:
        """Parse ``{start: [x, y, heading_deg], segments: [...]}``; errors name ``key``.

        Raises:
            ScenarioError: On a malformed start pose or segment.
        """
        if not isinstance(data, Mapping):
            raise ScenarioError(key, "must be a mapping {start: [x, y, heading_deg], segments: [...]}")
        unknown = sorted(set(data) - {"start", "segments"})
        if unknown:
            raise ScenarioError(f"{key}.{unknown[0]}", "unknown key; a path has start and segments")
        start = pose_from_yaml(data.get("start"), f"{key}.start")
        segments = data.get("segments")
        if not isinstance(segments, Sequence) or isinstance(segments, str | bytes) or not segments:
            raise ScenarioError(f"{key}.segments", "must be a non-empty list of {line} / {arc} items")
        parsed = tuple(PathSegment.from_mapping(item, f"{key}.segments[{i}]") for i, item in enumerate(segments))
        return SegmentPath(start, parsed)


def pose_from_yaml(data: object, key: str) -> tuple[float, float, float]:
    """Parse ``[x [m], y [m], heading [deg]]`` into (x, y, heading [rad]).

    Raises:
        ScenarioError: Unless ``data`` is a list of three finite numbers.
    """
    if not isinstance(data, Sequence) or isinstance(data, str | bytes) or len(data) != 3:
        raise ScenarioError(key, "must be [x_m, y_m, heading_deg]")
    x, y, h = (_number(v, f"{key}[{i}]") for i, v in enumerate(data))
    return (x, y, math.radians(h))


def _number(value: object, key: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ScenarioError(key, f"must be a finite number, got {value!r}")
    return float(value)


def _along(seg: PathSegment, x: float, y: float, h: float, s: np.ndarray) -> np.ndarray:
    out = np.empty((s.size, 4))
    if seg.kind == "line":
        out[:, 0] = x + s * math.cos(h)
        out[:, 1] = y + s * math.sin(h)
        out[:, 2] = h
        out[:, 3] = 0.0
        return out
    sigma, r = seg.turn, seg.radius_m
    cx, cy = x - sigma * r * math.sin(h), y + sigma * r * math.cos(h)
    heading = h + sigma * s / r
    out[:, 0] = cx + sigma * r * np.sin(heading)
    out[:, 1] = cy - sigma * r * np.cos(heading)
    out[:, 2] = heading
    out[:, 3] = sigma / r
    return out
