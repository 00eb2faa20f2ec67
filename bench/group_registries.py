"""The ``method``, ``sync``, ``ik`` and ``planner`` groups' registries (``sim``'s is `bench.sim_registry`).

Each choice is a frozen settings dataclass (the group's schema, its own checks) and a build
function; `bench.trial_builder.parse_config` reads the config through them.
"""

from __future__ import annotations

import dataclasses
from typing import Any

from bench.registry import Choice, NoSettings, Registry
from bench.sim_registry import SIMS
from methods.backend_protocol import RobotLimits
from methods.base_tracking.proportional_navigation import PngSettings
from methods.base_tracking.rrt_sampling import RrtSettings
from methods.errors import ConfigError
from methods.ik.ik_settings import ProxsuiteSettings, SlsqpSettings, build_ik_solver, check_proxsuite_kernel
from methods.mpc.mpc_settings import MpcSettings
from methods.planning.planner_settings import PLANNER_NAMES, PlannerSettings
from methods.sync.speed_scaling import SpeedScalingSettings


def _png(settings: PngSettings, *, dt_s: float, limits: RobotLimits, **_: Any):
    from methods.base_tracking.proportional_navigation import ProportionalNavigation

    return lambda i: ProportionalNavigation(
        settings.speed_mps, settings.navigation_constant, dt_s, limits.max_angular_radps
    )


def _rrt(settings: RrtSettings, *, dt_s: float, reach_radius_m: float, seed: int, **_: Any):
    from methods.base_tracking.rrt_sampling import RrtSampling

    params = dataclasses.asdict(settings)
    return lambda i: RrtSampling(reach_radius_m=reach_radius_m, dt_s=dt_s, seed=seed, stream=i, **params)


def _mpc(settings: MpcSettings, **_: Any) -> MpcSettings:
    return settings  # SLQ MPC is built per robot on its waypoints (`TrialParts.controller`)


def _check_png(settings: PngSettings, *, limits: RobotLimits, **_: Any) -> None:
    if settings.speed_mps > limits.max_linear_mps:
        raise ConfigError(
            "speed_mps", f"must be <= robot.max_linear_mps = {limits.max_linear_mps}, got {settings.speed_mps}"
        )


def _check_mpc(settings: MpcSettings, *, limits: RobotLimits, **_: Any) -> None:
    settings.input_limits(limits.max_linear_mps, limits.max_angular_radps)


def _stop_and_sync(settings: NoSettings, **_: Any):
    from methods.sync.stop_and_sync import StopAndSync

    return StopAndSync()


def _no_sync(settings: NoSettings, **_: Any):
    from methods.sync.no_sync import NoSync

    return NoSync()


def _speed_scaling(settings: SpeedScalingSettings, *, dt_s: float, **_: Any):
    from methods.sync.speed_scaling import SpeedScaling

    return SpeedScaling(dt_s=dt_s, **dataclasses.asdict(settings))


#: ``method``: base tracking (PNG, RRT-sampling; the build gives robot i's base controller) or SLQ MPC.
METHODS = Registry(
    "method",
    {
        "png": Choice(PngSettings, _png, _check_png),
        "rrt": Choice(RrtSettings, _rrt),
        "mpc": Choice(MpcSettings, _mpc, _check_mpc),
    },
)
#: Methods that steer the bases only, under a sync policy and the leader-follower IK.
BASE_METHODS = ("png", "rrt")
#: ``sync``: how the two bases keep in step (read with the base methods only).
SYNCS = Registry(
    "sync",
    {
        "stop_and_sync": Choice(NoSettings, _stop_and_sync),
        "none": Choice(NoSettings, _no_sync),
        "speed_scaling": Choice(SpeedScalingSettings, _speed_scaling),
    },
)
#: ``ik``: the leader-follower IK solver.
IKS = Registry(
    "ik",
    {
        "proxsuite": Choice(ProxsuiteSettings, lambda s, *, arm, **_: build_ik_solver(s, arm), check_proxsuite_kernel),
        "slsqp": Choice(SlsqpSettings, lambda s, *, arm, **_: build_ik_solver(s, arm)),
    },
)
#: ``planner``: how a scenario's planning problem is solved (its settings carry the choice's name;
#: planning consumes the settings themselves, `methods.planning.build_trajectories`).
PLANNERS = Registry("planner", {name: Choice(PlannerSettings, lambda s, **_: s) for name in PLANNER_NAMES})
#: Every registry, by group.
REGISTRIES = {r.group: r for r in (METHODS, SYNCS, IKS, PLANNERS, SIMS)}
