"""The settings of the primary config's own keys and of the ``robot`` group, each checking itself."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from methods.backend_protocol import DriveLimits, RobotLimits
from methods.errors import ConfigError, check_choice, check_in_range, check_non_negative, check_positive
from methods.planning.desired_curves import REFERENCES

LEADER_CHOICES = ("robot1", "robot2", "auto")
LEADER_CRITERIA = ("inside", "outside", "tracking_error")
#: The robot group's scalar limits (the base's, `DriveLimits`), each > 0 and passed to `RobotLimits` as it is.
_SCALAR_LIMITS = tuple(f.name for f in dataclasses.fields(DriveLimits))


@dataclass(frozen=True)
class TrialSettings:
    """Trial-wide keys of the primary config (values in ``conf/config.yaml``).

    Attributes:
        seed: Random seed of the trial (an integer >= 0).
        dt_s: Control period in [s].
        gamma: Reachability tolerance in (0, 1].
        leader: ``robot1``, ``robot2`` or ``auto``.
        leader_criterion: How ``auto`` picks the leader: ``inside`` (of the curve ahead),
            ``outside``, or ``tracking_error`` (Algorithm 2 solved both ways each period).
        max_duration_s: Time limit of the trial in [s].
        reach_margin_m: Margin inside the arm's reachable disc in [m].
        abort_load_length_error_m: Load-length error that ends the trial in [m], or None.
        reference: How desired trajectories are drawn between waypoints, for every method:
            ``polyline`` (the paper's straight lines) or ``exact`` (the path's own geometry).
        log_mcap: Write ``trial.mcap`` in the run directory.
        progress: Print a progress line while a trial runs.
    """

    seed: int
    dt_s: float
    gamma: float
    leader: str
    leader_criterion: str
    max_duration_s: float
    reach_margin_m: float
    abort_load_length_error_m: float | None
    reference: str
    log_mcap: bool
    progress: bool

    def __post_init__(self) -> None:
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ConfigError("seed", f"must be an integer >= 0, got {self.seed!r}")
        check_positive("dt_s", self.dt_s)
        check_in_range("gamma", self.gamma, 0.0, 1.0, low_open=True)
        check_choice("leader", self.leader, LEADER_CHOICES)
        check_choice("leader_criterion", self.leader_criterion, LEADER_CRITERIA)
        check_positive("max_duration_s", self.max_duration_s)
        check_non_negative("reach_margin_m", self.reach_margin_m)
        if self.abort_load_length_error_m is not None:
            check_positive("abort_load_length_error_m", self.abort_load_length_error_m)
        check_choice("reference", self.reference, REFERENCES)

    @property
    def leader_slot(self) -> int:
        """The index of the robot that leads first (robot2: 1; robot1 and auto start with robot1)."""
        return 1 if self.leader == "robot2" else 0


@dataclass(frozen=True)
class RobotSettings(DriveLimits):
    """``robot``: one TurtleBot3 Waffle Pi + OpenMANIPULATOR-X (values in ``conf/robot/waffle_pi_omx.yaml``).

    The base's keys are `DriveLimits`'; the arm's joint limits are in units of pi.

    Attributes:
        joint_lower_pi: (4,) lower joint limits in units of pi [rad].
        joint_upper_pi: (4,) upper joint limits in units of pi [rad].
        joint_velocity_radps: (4,) joint-rate limits in [rad/s].
    """

    joint_lower_pi: Sequence[float]
    joint_upper_pi: Sequence[float]
    joint_velocity_radps: Sequence[float]

    def __post_init__(self) -> None:
        for key in _SCALAR_LIMITS:
            check_positive(key, getattr(self, key))
        lower = _vector4("joint_lower_pi", self.joint_lower_pi)
        upper = _vector4("joint_upper_pi", self.joint_upper_pi)
        if np.any(lower >= upper):
            raise ConfigError("joint_lower_pi", "each lower joint limit must be below its upper limit")
        rate = _vector4("joint_velocity_radps", self.joint_velocity_radps)
        if np.any(rate <= 0):
            raise ConfigError("joint_velocity_radps", f"must all be > 0, got {rate.tolist()}")

    def limits(self) -> RobotLimits:
        """The `RobotLimits` every backend and controller enforces (joint limits in [rad])."""
        return RobotLimits(
            **{key: float(getattr(self, key)) for key in _SCALAR_LIMITS},
            joint_lower_rad=np.asarray(self.joint_lower_pi, dtype=float) * math.pi,
            joint_upper_rad=np.asarray(self.joint_upper_pi, dtype=float) * math.pi,
            joint_velocity_radps=np.asarray(self.joint_velocity_radps, dtype=float),
        )


def _vector4(key: str, value: object) -> np.ndarray:
    try:
        arr = np.asarray(list(value), dtype=float)  # type: ignore[call-overload]
    except (TypeError, ValueError) as exc:
        raise ConfigError(key, f"must be a list of 4 numbers, got {value!r}") from exc
    if arr.shape != (4,) or not np.all(np.isfinite(arr)):
        raise ConfigError(key, f"must be a list of 4 finite numbers, got {list(value)!r}")  # type: ignore[call-overload]
    return arr
