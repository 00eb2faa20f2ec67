"""OMPL motion validator that makes every motion of the load centre a forward Dubins curve.

It checks each motion's whole formation footprint (with the compiled `DubinsMotionChecker` when
the extension is built; otherwise a few single poses first, then all poses in one vectorised
call), and while OMPL's PRM roadmap grows it keeps the directed roadmap itself, so the shortest
path can be found by Dijkstra over motions that are valid in the direction used. OMPL's planners
(``ompl_prm``, ``prmstar``, ``rrtconnect``, ``bitstar``, ``fmt``) and the path smoothing use it.
"""

from __future__ import annotations

import math

import numpy as np
from ompl import base as ob
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from methods.planning.dubins_motion_checker import DubinsMotionChecker, path_check_step
from methods.planning.dubins_path import shortest_dubins
from methods.planning.formation_footprint import FormationFootprint

Pose = tuple[float, float, float]

# Fractions of a motion checked one by one before the whole motion (bisection order).
_PROBES = (0.5, 0.25, 0.75, 0.125, 0.375, 0.625, 0.875)


def ompl_yaw(theta: float) -> float:
    """Heading in OMPL's SO(2) range [-pi, pi) (it refuses +pi as out of bounds)."""
    wrapped = math.remainder(theta, 2.0 * math.pi)
    return -math.pi if wrapped >= math.pi else wrapped


class DubinsMotionValidator(ob.MotionValidator):
    """Checks forward Dubins motions of the load centre against the formation footprint.

    With ``either_way`` set (while a PRM roadmap grows) a motion counts as valid if it is valid
    in at least one direction, and the validator keeps the directed roadmap itself: each
    valid direction as a checked edge, and the other direction of a motion found valid the
    first way as an unchecked edge (weighted by its length, checked when a query needs it).
    Otherwise only the motion from the first state to the second counts.

    Args:
        si: OMPL space information.
        footprint: The formation's validity check.
        radius_m: Smallest turn radius of the load centre in [m].
        step_m: Largest travel of any footprint point between two checked poses in [m].
    """

    def __init__(self, si: ob.SpaceInformation, footprint: FormationFootprint, radius_m: float, step_m: float):
        super().__init__(si)
        self.footprint = footprint
        self.radius_m = radius_m
        self.path_step_m = path_check_step(footprint, radius_m, step_m)
        self.either_way = True
        self.step_m = step_m
        self._checker: DubinsMotionChecker | None = None
        self.lengths: dict[tuple[float, ...], float] = {}
        # The directed roadmap: vertex poses and edges (from, to, length, checked).
        self.index: dict[Pose, int] = {}
        self.poses: list[Pose] = []
        self.edge_from: list[int] = []
        self.edge_to: list[int] = []
        self.edge_length: list[float] = []
        self.edge_checked: list[bool] = []

    def checkMotion(self, s1: ob.State, s2: ob.State) -> bool:  # noqa: N802 - OMPL's name
        """Whether the motion from ``s1`` to ``s2`` (or, with ``either_way``, back) is valid.

        With ``either_way`` the way back is only checked when the way there fails.
        """
        a = (s1.getX(), s1.getY(), s1.getYaw())
        b = (s2.getX(), s2.getY(), s2.getYaw())
        there = self.forward_length(a, b)
        if not self.either_way:
            return math.isfinite(there)
        if math.isfinite(there):
            self._add_edge(a, b, there, True)
            self._add_edge(b, a, shortest_dubins(b, a, self.radius_m).length_m, False)
            return True
        back = self.forward_length(b, a)
        if math.isfinite(back):
            self._add_edge(b, a, back, True)
            return True
        return False

    def forward_length(self, a: Pose, b: Pose) -> float:
        """Length in [m] of the Dubins motion from a to b, or ``inf`` if it is not valid."""
        key = a + b
        known = self.lengths.get(key)
        if known is not None:
            return known
        checker = self._compiled_checker()
        if checker is not None:
            length = float(checker.lengths(np.array([a]), np.array([b]))[0])
            self.lengths[key] = length
            return length
        path = shortest_dubins(a, b, self.radius_m)
        total = path.length_m
        valid = True
        # A few poses one at a time first (middle, quarters, eighths): most invalid motions fail
        # at many poses, so these find them before the whole motion is sampled.
        for frac in _PROBES[: min(len(_PROBES), int(total / self.path_step_m))]:
            if not self.footprint.robots_clear(*path.pose_at(frac * total)):
                valid = False
                break
        if valid:
            valid = self.footprint.valid(path.sample_by_piece(self.path_step_m))
        length = total if valid else math.inf
        self.lengths[key] = length
        return length

    def _compiled_checker(self) -> DubinsMotionChecker | None:
        """The compiled check of `footprint` (microseconds a motion), or ``None`` without the extension."""
        if self._checker is None or self._checker.footprint is not self.footprint:
            self._checker = DubinsMotionChecker(self.footprint, self.radius_m, self.step_m)
        return self._checker if self._checker.kernel is not None else None

    def vertex(self, pose: Pose) -> int:
        """Index of ``pose`` in the directed roadmap (added if new)."""
        i = self.index.get(pose)
        if i is None:
            i = self.index[pose] = len(self.poses)
            self.poses.append(pose)
        return i

    def _add_edge(self, a: Pose, b: Pose, length: float, checked: bool) -> None:
        self.edge_from.append(self.vertex(a))
        self.edge_to.append(self.vertex(b))
        self.edge_length.append(max(length, 1e-12))
        self.edge_checked.append(checked)

    def shortest_path(self, start: Pose, goal: Pose) -> list[Pose] | None:
        """Shortest valid path on the directed roadmap (Dijkstra), checking unchecked edges it uses.

        Each round runs Dijkstra with unchecked edges at their length; an unchecked edge on the
        result is checked, dropped if invalid, and the search repeats until the path is all valid.
        """
        if start not in self.index or goal not in self.index:
            return None
        s, g = self.index[start], self.index[goal]
        n = len(self.poses)
        src = np.array(self.edge_from)
        dst = np.array(self.edge_to)
        weight = np.array(self.edge_length)
        while True:
            alive = np.isfinite(weight)
            graph = csr_matrix((weight[alive], (src[alive], dst[alive])), shape=(n, n))
            dist, pred = dijkstra(graph, directed=True, indices=s, return_predecessors=True)
            if not math.isfinite(dist[g]):
                return None
            chain = [g]
            while chain[-1] != s:
                chain.append(int(pred[chain[-1]]))
            chain.reverse()
            blocked = False
            for i, j in zip(chain[:-1], chain[1:], strict=True):
                for e in np.flatnonzero((src == i) & (dst == j)):
                    if self.edge_checked[e]:
                        continue
                    length = self.forward_length(self.poses[i], self.poses[j])
                    self.edge_checked[e] = True
                    self.edge_length[e] = length
                    weight[e] = length
                    blocked |= not math.isfinite(length)
            if not blocked:
                return [self.poses[i] for i in chain]
