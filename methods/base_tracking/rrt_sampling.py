"""RRT-sampling base tracking, the paper's first baseline (Sec. IV-B, eqs. 14-16).

Each control period the robot draws a fixed number of random (v, omega) pairs within its
limits, drives each for one period along the exact circular arc, and keeps the pair whose end
position lies closest to the reachability circle of the current target: J = |d - rho_d|.

The paper's prose says instead that the sample ending nearest to the target is kept (J = d);
both are offered (``objective``). Eq. 14 has a known weakness that shows on the harness's
scenarios: a base just outside the circle and not facing the target finds its best sample in
barely moving (v ~ 0 keeps d ~ rho_d), so it can hover at the circle for many periods before a
sample happens to land inside; J = d has no such fixed point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from methods.base_tracking.base_controller import BaseVelocity
from methods.errors import ConfigError, check_choice, check_positive
from methods.robot_state import Pose2D
from methods.unicycle import integrate_unicycle_batch

#: Accepted values of ``objective``.
OBJECTIVES = ("reach_circle", "nearest")


@dataclass(frozen=True)
class RrtSettings:
    """``method=rrt`` (values in ``conf/method/rrt.yaml``).

    Attributes:
        samples: Number of random (v, omega) pairs per period (>= 1; the paper takes 500).
        v_min_mps: Lower end of the sampled linear velocity in [m/s].
        v_max_mps: Upper end of the sampled linear velocity in [m/s].
        omega_max_radps: Upper end (and, without ``omega_min_radps``, minus the lower end) of the
            sampled angular velocity in [rad/s].
        objective: ``reach_circle`` (J = |d - rho_d|, eq. 14) or ``nearest`` (J = d).
        omega_min_radps: Lower end of the sampled angular velocity in [rad/s]; None: -omega_max_radps.
    """

    samples: int
    v_min_mps: float
    v_max_mps: float
    omega_max_radps: float
    objective: str
    omega_min_radps: float | None = None

    def __post_init__(self) -> None:
        if isinstance(self.samples, bool) or not isinstance(self.samples, (int, np.integer)) or self.samples < 1:
            raise ConfigError("samples", f"must be an integer >= 1, got {self.samples!r}")
        v_max = check_positive("v_max_mps", self.v_max_mps)
        if _finite("v_min_mps", self.v_min_mps) > v_max:
            raise ConfigError("v_min_mps", f"must be <= v_max_mps = {v_max}, got {self.v_min_mps!r}")
        w_max = check_positive("omega_max_radps", self.omega_max_radps)
        if self.omega_min_radps is not None and _finite("omega_min_radps", self.omega_min_radps) > w_max:
            raise ConfigError("omega_min_radps", f"must be <= omega_max_radps = {w_max}, got {self.omega_min_radps!r}")
        check_choice("objective", self.objective, OBJECTIVES)


class RrtSampling:
    """Random-velocity search for one robot toward a stationary target point.

    The random generator is ``numpy.random.default_rng`` seeded from ``(seed, stream)``; ``reset``
    restarts it, so a trial with the same seed draws the same samples. Give the two robots of a
    trial the same ``seed`` and different ``stream`` (0 for robot1, 1 for robot2) so their samples
    are independent.

    Args:
        reach_radius_m: Reachability radius rho_d in [m]; the cost is |d - rho_d|.
        samples: Number of random (v, omega) pairs per period (the paper takes 500).
        v_min_mps: Lower end of the sampled linear velocity in [m/s].
        v_max_mps: Upper end of the sampled linear velocity in [m/s].
        omega_max_radps: Half-width of the sampled angular velocity range in [rad/s].
        dt_s: Control period over which each sample is applied in [s].
        seed: The trial's random seed.
        stream: Independent stream index under the seed (the robot's index).
        omega_min_radps: Lower end of the sampled angular velocity in [rad/s]; -omega_max_radps
            when ``None``.
        objective: ``"reach_circle"``: J = |d - rho_d| (eq. 14); ``"nearest"``: J = d, the sample
            ending nearest to the target (the paper's prose describes this one).

    Raises:
        ConfigError: A count below 1, a non-positive radius, period or speed bound, or an empty range.
    """

    #: A chosen (v, omega) is an arc: speed scaling must keep its curvature.
    turn_rate_scales_with_speed = True

    def __init__(
        self,
        reach_radius_m: float,
        samples: int = 500,
        v_min_mps: float = 0.0,
        v_max_mps: float = 0.26,
        omega_max_radps: float = 1.82,
        dt_s: float = 0.08,
        seed: int = 0,
        stream: int = 0,
        omega_min_radps: float | None = None,
        objective: str = "reach_circle",
    ) -> None:
        self.reach_radius_m = check_positive("reach_radius_m", reach_radius_m)
        RrtSettings(samples, v_min_mps, v_max_mps, omega_max_radps, objective, omega_min_radps)
        self.samples = int(samples)
        self.v_max_mps = float(v_max_mps)
        self.v_min_mps = float(v_min_mps)
        self.omega_max_radps = float(omega_max_radps)
        self.omega_min_radps = -self.omega_max_radps if omega_min_radps is None else float(omega_min_radps)
        self.dt_s = check_positive("dt_s", dt_s)
        for key, value in (("seed", seed), ("stream", stream)):
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
                raise ConfigError(key, f"must be an integer >= 0, got {value!r}")
        self.objective = objective
        self.seed = int(seed)
        self.stream = int(stream)
        self._rng = self._new_generator()
        self.last_cost_m: float = float("nan")

    def _new_generator(self) -> np.random.Generator:
        return np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(self.stream,)))

    def reset(self, pose: Pose2D) -> None:
        """Restart the random generator from the seed (the pose is not needed)."""
        self._rng = self._new_generator()
        self.last_cost_m = float("nan")

    def command(self, pose: Pose2D, target_xy: np.ndarray, target_index: int) -> BaseVelocity:
        """Return the sampled (v, omega) minimising |d - rho_d| toward ``target_xy`` [m].

        Args:
            pose: Current base pose.
            target_xy: (2,) current target point in [m].
            target_index: Index of the target waypoint (not used: every period is a fresh search).

        Returns:
            The best sample; its cost J in [m] is kept in ``last_cost_m``.
        """
        v = self._rng.uniform(self.v_min_mps, self.v_max_mps, self.samples)
        omega = self._rng.uniform(self.omega_min_radps, self.omega_max_radps, self.samples)
        x, y, _ = integrate_unicycle_batch(pose.x, pose.y, pose.theta, v, omega, self.dt_s)
        d = np.hypot(float(target_xy[0]) - x, float(target_xy[1]) - y)
        cost = np.abs(d - self.reach_radius_m) if self.objective == "reach_circle" else d
        best = int(np.argmin(cost))
        self.last_cost_m = float(cost[best])
        return BaseVelocity(float(v[best]), float(omega[best]))


def _finite(key: str, value: float) -> float:
    try:
        f = float(value)
    except (TypeError, ValueError):
        raise ConfigError(key, f"must be a finite number, got {value!r}") from None
    if not np.isfinite(f):
        raise ConfigError(key, f"must be a finite number, got {value!r}")
    return f
