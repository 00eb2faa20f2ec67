"""Leader/follower role exchange (the paper's future work, Sec. V): which robot leads the IK.

In the paper robot1 always leads: its IK tracks T_L, and the follower's IK keeps the rod length
to the leader's end effector, so the follower absorbs the pair's errors. On a tight curve the role
matters; ``mode="auto"`` hands it over with hysteresis by one of two criteria:

- ``"inside"``: the robot on the inside of the curve ahead leads. For the pair's parallel paths
  the inside path is the one with the larger curvature of the same sign; the curvature of each
  path is its turning angle over the next ``lookahead_targets`` segments (from the one being
  driven) divided by the path length between the midpoints of the first and the last of them.
  The tight inner path is then tracked by the leader's unconstrained IK, and the outer robot,
  whose gentler path leaves its arm more room, takes up the rod-length constraint.
- ``"outside"``: the opposite hypothesis, for experiments: the robot on the outside leads.
- ``"tracking_error"``: the trial loop supplies, per robot, a predicted cost of letting that
  robot lead, and the lower one leads. The most direct predictor is the follower's IK residual
  under each assignment (solve leader and follower IK both ways for the coming period); a cheaper
  one is each robot's own predicted tracking error (its leader-IK residual to its desired point).

Which robot should lead is not obvious. While both arms get where they are asked (the leader to
its desired point, the follower to its point's projection onto the sphere of radius l around the
leader's end effector), the follower's miss is exactly | |d_1 - d_2| - l | for desired points d_a,
whichever robot leads (tests/methods/ik/test_leader_follower_ik.py): the role decides which robot
carries the miss, not its size. The size changes only where an arm cannot get there: a leader
short of its point passes on the component of its miss along the rod, and a follower held by a
joint limit or its rate box misses by more. The criteria are therefore options to be compared on
the scenarios, not a settled answer.

Hysteresis: on a straight stretch (curvature below ``curvature_threshold_per_m``) or where the two
paths turn opposite ways (the inflection of an S), the leader is kept; a switch needs the other
robot's score to beat the leader's by the relative margin ``hysteresis``; after a switch the role
is held for ``min_dwell_steps`` decisions.

No joint jump at a switch: this class only names the leader. The trial loop keeps warm-starting
each robot's IK from that robot's previous joint angles and keeps the joint-rate limit
|q_k+1 - q_k| <= qdot_max dt in both the leader and the follower IK, whatever the role; the
robot that changes role then moves its arm at most qdot_max dt in the period of the switch, as in
any other period, and converges to its new role's solution over the following periods.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from methods.errors import ConfigError, check_choice, check_non_negative

#: Accepted values of ``mode``.
MODES = ("robot1", "robot2", "auto")
#: Accepted values of ``criterion``.
CRITERIA = ("inside", "outside", "tracking_error")


@dataclass(frozen=True)
class LeaderDecision:
    """Who leads for the next control period.

    Attributes:
        leader: Index of the leader robot (0 = robot1, 1 = robot2).
        switched: Whether the role changed at this decision.
        curvature_per_m: Signed curvature of each robot's path ahead in [1/m] (left turn > 0).
    """

    leader: int
    switched: bool
    curvature_per_m: tuple[float, float]

    @property
    def follower(self) -> int:
        """Index of the follower robot."""
        return 1 - self.leader


class LeaderSelection:
    """Chooses the leader per control period: fixed, or automatic with hysteresis.

    Args:
        mode: ``"robot1"``, ``"robot2"`` (fixed) or ``"auto"``.
        targets_xy: (2, n_d, >= 2) the two paths (base targets or end-effector waypoints; only x, y
            are used) in [m]; when given, `reset` is called with them.
        criterion: ``"inside"``, ``"outside"`` or ``"tracking_error"`` (only used by ``"auto"``).
        lookahead_targets: Number (>= 2) of path segments ahead over which the curvature is taken.
        curvature_threshold_per_m: Below this |curvature| [1/m] a stretch counts as straight.
        hysteresis: Relative margin >= 0 the other robot's score must beat the leader's by.
        min_dwell_steps: Decisions to keep the role after a switch.
        error_margin_m: Absolute margin in [m] added to the hysteresis of ``"tracking_error"``.

    Raises:
        ConfigError: An unknown mode or criterion, or a parameter out of range.
    """

    def __init__(
        self,
        mode: str = "robot1",
        targets_xy: np.ndarray | None = None,
        *,
        criterion: str = "inside",
        lookahead_targets: int = 5,
        curvature_threshold_per_m: float = 0.2,
        hysteresis: float = 0.1,
        min_dwell_steps: int = 25,
        error_margin_m: float = 0.005,
    ) -> None:
        self.mode = check_choice("leader", mode, MODES)
        self.criterion = check_choice("leader_criterion", criterion, CRITERIA)
        self.lookahead_targets = _count("lookahead_targets", lookahead_targets, minimum=2)
        self.curvature_threshold_per_m = check_non_negative("curvature_threshold_per_m", curvature_threshold_per_m)
        self.hysteresis = check_non_negative("hysteresis", hysteresis)
        self.min_dwell_steps = _count("min_dwell_steps", min_dwell_steps, minimum=0)
        self.error_margin_m = check_non_negative("error_margin_m", error_margin_m)
        self._turn_cum: np.ndarray | None = None
        self._len_cum: np.ndarray | None = None
        self._leader = 1 if mode == "robot2" else 0
        self._since_switch = 0
        self.switches = 0
        if targets_xy is not None:
            self.reset(targets_xy)

    @property
    def initial_leader(self) -> int:
        """The leader at the start of a trial (robot1 unless ``mode="robot2"``)."""
        return 1 if self.mode == "robot2" else 0

    def reset(self, targets_xy: np.ndarray) -> LeaderDecision:
        """Start over with the two target sequences (2, n_d, 2) in [m] (the paths' projections)."""
        targets = np.asarray(targets_xy, dtype=float)
        if targets.ndim != 3 or targets.shape[0] != 2 or targets.shape[2] < 2 or targets.shape[1] < 2:
            raise ConfigError("targets_xy", f"must have shape (2, n_d >= 2, 2), got {targets.shape}")
        seg = np.diff(targets[:, :, :2], axis=1)
        length = np.linalg.norm(seg, axis=2)
        heading = np.arctan2(seg[:, :, 1], seg[:, :, 0])
        turn = np.zeros_like(heading)
        turn[:, 1:] = np.angle(np.exp(1j * np.diff(heading, axis=1)))  # wrapped heading change at vertex i
        turn[length < 1e-12] = 0.0
        # Cumulative sums: segment i spans waypoints i -> i + 1; turn[i] is the turn entering segment i.
        self._turn_cum = np.concatenate([np.zeros((2, 1)), np.cumsum(turn, axis=1)], axis=1)
        self._len_cum = np.concatenate([np.zeros((2, 1)), np.cumsum(length, axis=1)], axis=1)
        self._leader = self.initial_leader
        self._since_switch = self.min_dwell_steps
        self.switches = 0
        return LeaderDecision(self._leader, False, (0.0, 0.0))

    def leader_index(self, targets: tuple[int, int], predicted_error_m: tuple[float, float] | None = None) -> int:
        """`update` for callers that only need the leader's index (0 = robot1, 1 = robot2).

        A fixed leader (``mode`` robot1 or robot2) is returned without the curvature `update`
        reports beside it: the loop asks every period and only auto mode reads it.
        """
        if self.mode != "auto":
            if self._turn_cum is None:
                raise ConfigError("leader", "leader_index() called before reset()")
            return self._leader
        return self.update(targets, predicted_error_m).leader

    def curvature(self, targets: tuple[int, int]) -> tuple[float, float]:
        """Signed curvature [1/m] of each path over the segments ahead of target indices ``targets``."""
        if self._turn_cum is None or self._len_cum is None:
            raise ConfigError("leader", "curvature() called before reset()")
        n_seg = self._turn_cum.shape[1] - 1
        out = []
        for a in range(2):
            first = min(max(int(targets[a]) - 1, 0), n_seg - 1)  # the segment being driven
            last = min(first + self.lookahead_targets, n_seg)
            turning = self._turn_cum[a, last] - self._turn_cum[a, first + 1]
            # Between the midpoints of the first and the last segment lie exactly the vertices counted.
            seg_first = self._len_cum[a, first + 1] - self._len_cum[a, first]
            seg_last = self._len_cum[a, last] - self._len_cum[a, last - 1]
            length = self._len_cum[a, last] - self._len_cum[a, first] - 0.5 * (seg_first + seg_last)
            out.append(float(turning / length) if length > 0.0 else 0.0)
        return out[0], out[1]

    def update(self, targets: tuple[int, int], predicted_error_m: tuple[float, float] | None = None) -> LeaderDecision:
        """Decide the leader for the next period.

        Args:
            targets: Each robot's current target index (from the sync policy's decision).
            predicted_error_m: Per robot, the predicted cost in [m] of letting it lead (see the
                module docstring); required by the ``"tracking_error"`` criterion, ignored otherwise.
        """
        kappa = self.curvature(targets)
        if self.mode != "auto":
            return LeaderDecision(self._leader, False, kappa)
        self._since_switch += 1
        candidate = self._candidate(kappa, predicted_error_m)
        switched = False
        if candidate is not None and candidate != self._leader and self._since_switch > self.min_dwell_steps:
            self._leader = candidate
            self._since_switch = 0
            self.switches += 1
            switched = True
        return LeaderDecision(self._leader, switched, kappa)

    def _candidate(self, kappa: tuple[float, float], errors: tuple[float, float] | None) -> int | None:
        lead, other = self._leader, 1 - self._leader
        if self.criterion in ("inside", "outside"):
            if kappa[0] * kappa[1] <= 0.0:
                return None  # straight on one side, or the paths turn opposite ways: keep
            mag = (abs(kappa[0]), abs(kappa[1]))
            if max(mag) < self.curvature_threshold_per_m:
                return None
            if self.criterion == "outside":
                return other if mag[lead] > (1.0 + self.hysteresis) * mag[other] else lead
            return other if mag[other] > (1.0 + self.hysteresis) * mag[lead] else lead
        if errors is None:
            raise ConfigError("predicted_error_m", "is required by the tracking_error criterion")
        err = (check_non_negative("predicted_error_m", errors[0]), check_non_negative("predicted_error_m", errors[1]))
        return other if err[lead] > (1.0 + self.hysteresis) * err[other] + self.error_margin_m else lead


def _count(key: str, value: int, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ConfigError(key, f"must be an integer >= {minimum}, got {value!r}")
    return int(value)
