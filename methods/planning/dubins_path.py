"""Shortest forward path of bounded curvature between two planar poses (Dubins 1957).

The load centre of the formation moves like a car: forward, heading along the path, turning
no tighter than a radius. Between two poses the shortest such path is one of six words of
circular arcs (L, R) and a straight piece (S); this module computes them in closed form
(the standard normalised formulas, e.g. LaValle, *Planning Algorithms*, 15.3.1) and samples them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

TWO_PI = 2.0 * math.pi

#: The six Dubins words; L turns left, R right, S goes straight.
WORDS = ("LSL", "RSR", "LSR", "RSL", "RLR", "LRL")

_TURN = {"L": 1, "S": 0, "R": -1}


def _mod2pi(a: float) -> float:
    r = math.fmod(a, TWO_PI)
    return r + TWO_PI if r < 0.0 else r


@dataclass(frozen=True)
class DubinsPath:
    """One Dubins path: three pieces of a word from a start pose, at a turn radius.

    Attributes:
        start: (x [m], y [m], heading [rad]) at the start.
        radius_m: Turn radius of the arcs in [m].
        word: One of `WORDS`.
        pieces: Lengths of the three pieces in units of the radius (angle in [rad] for arcs).
    """

    start: tuple[float, float, float]
    radius_m: float
    word: str
    pieces: tuple[float, float, float]

    @property
    def length_m(self) -> float:
        """Length of the path in [m]."""
        return self.radius_m * sum(self.pieces)

    def sample(self, step_m: float) -> np.ndarray:
        """Poses along the path at equal steps no longer than ``step_m``, both ends included.

        Returns:
            (n, 4) rows (x [m], y [m], heading [rad], signed curvature [1/m]).
        """
        n_steps = max(1, math.ceil(self.length_m / step_m - 1e-12))
        return self.at(np.linspace(0.0, self.length_m, n_steps + 1))

    def sample_by_piece(self, step_m: float) -> np.ndarray:
        """Poses along the path, each piece at equal steps no longer than ``step_m``, junctions included.

        Between two consecutive poses the path is then one arc or one straight, so every point
        fixed to the moving pose travels along a single circle or line (what the footprint's
        clearance between checks relies on); a step across a junction could bend it.

        Returns:
            (n, 4) rows like `sample`, the start and the end included, no pose repeated.
        """
        r = self.radius_m
        arc_lengths = [0.0]
        begin = 0.0
        for piece in self.pieces:
            length = piece * r
            if length > 0.0:
                n_steps = max(1, math.ceil(length / step_m - 1e-12))
                arc_lengths.extend((begin + length * np.arange(1, n_steps + 1) / n_steps).tolist())
            begin += length
        return self.at(np.minimum(np.array(arc_lengths), self.length_m))

    def at(self, s: np.ndarray) -> np.ndarray:
        """Poses at arc lengths ``s`` in [m] (each in [0, length_m]) as (n, 4) rows like `sample`."""
        r = self.radius_m
        u = np.asarray(s, dtype=float) / r
        # Start pose (unit-radius units) of each piece, its turn, and where it begins along the path.
        x, y, h = self.start[0] / r, self.start[1] / r, self.start[2]
        starts = []
        begin = 0.0
        for letter, length in zip(self.word, self.pieces, strict=True):
            turn = _TURN[letter]
            starts.append((x, y, h, turn, begin))
            if turn == 0:
                x, y = x + length * math.cos(h), y + length * math.sin(h)
            else:
                hh = h + turn * length
                x, y, h = x + turn * (math.sin(hh) - math.sin(h)), y - turn * (math.cos(hh) - math.cos(h)), hh
            begin += length
        table = np.array(starts)
        k = np.searchsorted(table[1:, 4], u, side="right")
        x0, y0, h0, turn, b0 = (table[k, i] for i in range(5))
        v = u - b0
        straight = turn == 0.0
        heading = h0 + turn * v
        safe = np.where(straight, 1.0, turn)
        out = np.empty((u.size, 4))
        out[:, 0] = np.where(straight, x0 + v * np.cos(h0), x0 + safe * (np.sin(heading) - np.sin(h0))) * r
        out[:, 1] = np.where(straight, y0 + v * np.sin(h0), y0 - safe * (np.cos(heading) - np.cos(h0))) * r
        out[:, 2] = heading
        out[:, 3] = turn / r
        return out

    def pose_at(self, s: float) -> tuple[float, float, float]:
        """(x [m], y [m], heading [rad]) at arc length ``s`` in [m], in plain floats (no arrays)."""
        r = self.radius_m
        u = min(max(s / r, 0.0), sum(self.pieces))
        x, y, h = self.start[0] / r, self.start[1] / r, self.start[2]
        for letter, length in zip(self.word, self.pieces, strict=True):
            v = min(u, length)
            turn = _TURN[letter]
            if turn == 0:
                x, y = x + v * math.cos(h), y + v * math.sin(h)
            else:
                hh = h + turn * v
                x, y, h = x + turn * (math.sin(hh) - math.sin(h)), y - turn * (math.cos(hh) - math.cos(h)), hh
            u -= v
            if u <= 0.0:
                break
        return (x * r, y * r, h)

    def end(self) -> tuple[float, float, float]:
        """(x [m], y [m], heading [rad]) where the path ends."""
        e = self.at(np.array([self.length_m]))[0]
        return (float(e[0]), float(e[1]), float(e[2]))


def _all_words(alpha: float, beta: float, d: float) -> list[tuple[str, float, float, float]]:
    """The feasible words with their three normalised piece lengths (standard closed forms)."""
    sa, sb, ca, cb = math.sin(alpha), math.sin(beta), math.cos(alpha), math.cos(beta)
    cab = math.cos(alpha - beta)
    dd = d * d
    out = []
    p2 = 2.0 + dd - 2.0 * cab + 2.0 * d * (sa - sb)  # LSL
    if p2 >= 0.0:
        tmp = math.atan2(cb - ca, d + sa - sb)
        out.append(("LSL", _mod2pi(-alpha + tmp), math.sqrt(p2), _mod2pi(beta - tmp)))
    p2 = 2.0 + dd - 2.0 * cab + 2.0 * d * (sb - sa)  # RSR
    if p2 >= 0.0:
        tmp = math.atan2(ca - cb, d - sa + sb)
        out.append(("RSR", _mod2pi(alpha - tmp), math.sqrt(p2), _mod2pi(-beta + tmp)))
    p2 = -2.0 + dd + 2.0 * cab + 2.0 * d * (sa + sb)  # LSR
    if p2 >= 0.0:
        p = math.sqrt(p2)
        tmp = math.atan2(-ca - cb, d + sa + sb) - math.atan2(-2.0, p)
        out.append(("LSR", _mod2pi(-alpha + tmp), p, _mod2pi(-beta + tmp)))
    p2 = dd - 2.0 + 2.0 * cab - 2.0 * d * (sa + sb)  # RSL
    if p2 >= 0.0:
        p = math.sqrt(p2)
        tmp = math.atan2(ca + cb, d - sa - sb) - math.atan2(2.0, p)
        out.append(("RSL", _mod2pi(alpha - tmp), p, _mod2pi(beta - tmp)))
    tmp = (6.0 - dd + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0  # RLR
    if abs(tmp) <= 1.0:
        p = _mod2pi(TWO_PI - math.acos(tmp))
        t = _mod2pi(alpha - math.atan2(ca - cb, d - sa + sb) + p / 2.0)
        out.append(("RLR", t, p, _mod2pi(alpha - beta - t + p)))
    tmp = (6.0 - dd + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0  # LRL
    if abs(tmp) <= 1.0:
        p = _mod2pi(TWO_PI - math.acos(tmp))
        t = _mod2pi(-alpha - math.atan2(ca - cb, d + sa - sb) + p / 2.0)
        out.append(("LRL", t, p, _mod2pi(_mod2pi(beta) - alpha - t + p)))
    return out


def shortest_dubins(start: tuple[float, float, float], goal: tuple[float, float, float], radius_m: float) -> DubinsPath:
    """The shortest forward path from ``start`` to ``goal`` turning no tighter than ``radius_m``.

    Args:
        start: (x [m], y [m], heading [rad]).
        goal: (x [m], y [m], heading [rad]).
        radius_m: Smallest turn radius in [m], > 0.

    Returns:
        The shortest of the feasible words (LSL and RSR always exist, so there is one).
    """
    dx, dy = goal[0] - start[0], goal[1] - start[1]
    d = math.hypot(dx, dy) / radius_m
    theta = _mod2pi(math.atan2(dy, dx)) if d > 1e-12 else 0.0
    alpha = _mod2pi(start[2] - theta)
    beta = _mod2pi(goal[2] - theta)
    words = _all_words(alpha, beta, d)  # LSL and RSR exist for every pair of poses
    word, t, p, q = min(words, key=lambda w: w[1] + w[2] + w[3])
    return DubinsPath((float(start[0]), float(start[1]), float(start[2])), float(radius_m), word, (t, p, q))
