"""The one builder: the composed config becomes checked settings (`parse_config`), then a trial's parts.

`parse_config` is the only code that reads the config mapping. It constructs each group's
settings through the group's registry (which adds the group's prefix to a bad key, once) and
checks what only the groups together decide (a speed above the robot's limit, a period that is
not whole physics steps), without building anything: `bench.config_check` calls it for every
sweep point. `TrialParts` then builds the arm model, the controller and the backend from it.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from bench.conditioned_backend import conditions_from_config, make_conditioned_backend
from bench.group_registries import BASE_METHODS, IKS, METHODS, PLANNERS, SYNCS
from bench.registry import settings_from_mapping, under
from bench.sim_registry import SIMS, parse_hardware
from bench.trial_settings import RobotSettings, TrialSettings
from methods.backend_protocol import BackendCapabilities, RobotLimits
from methods.errors import ConfigError


@dataclass(frozen=True)
class TrialConfig:
    """A trial's config, every group checked, nothing built.

    Attributes:
        trial: The primary config's own keys.
        limits: The ``robot`` group as the limits every part enforces.
        scenario: The ``scenario`` group, checked (`methods.planning.Scenario`).
        planner: The ``planner`` group's settings (`methods.planning.PlannerSettings`).
        load_length_m: The rod's length between the attachment points in [m].
        height_m: Height of the end-effector trajectories in [m].
        method: ``method.name`` and its settings.
        sync: ``sync.name`` and its settings (None with SLQ MPC, which has no sync policy).
        ik: ``ik.name`` and its settings.
        sim: ``sim.name`` and its settings.
        hardware: The ``hardware`` group's settings with ``sim=hardware``, else None.
        conditions: The ``conditions`` group's settings (`methods.conditions.ConditionSettings`).
    """

    trial: TrialSettings
    limits: RobotLimits
    scenario: Any
    planner: Any
    load_length_m: float
    height_m: float
    method: tuple[str, Any]
    sync: tuple[str, Any] | None
    ik: tuple[str, Any]
    sim: tuple[str, Any]
    hardware: Any = None
    conditions: Any = None

    @property
    def is_whole_body(self) -> bool:
        """SLQ MPC (base and arm together) rather than bases under a sync policy and the LF IK."""
        return self.method[0] not in BASE_METHODS

    @property
    def capabilities(self) -> BackendCapabilities:
        """What the backend will be (its drives ramp, its poses are estimated)."""
        return self.sim[1].capabilities


#: The primary config's keys that are not the trial's own: the groups, and a tuning study's settings
#: (``tuning``, read by bench/tuning, not by the trial).
_GROUPS = (
    "robot", "scenario", "planner", "method", "sync", "ik", "sim", "hardware", "conditions", "experiment", "local",
    "tuned", "tuning",
)


def parse_config(cfg: Mapping[str, Any]) -> TrialConfig:
    """Check the composed config (a plain mapping) group by group, building nothing.

    Raises:
        ConfigError: The first bad value; its key is dotted from the config's root.
    """
    own = {k: v for k, v in cfg.items() if k not in _GROUPS}
    trial = settings_from_mapping(TrialSettings, own, "the primary config")
    limits = under("robot", lambda: robot_settings(cfg["robot"]).limits())
    scenario = under("scenario", lambda: _scenario(cfg["scenario"]))
    load_length_m, height_m = scenario.load_length_m, scenario.height_m
    given = {"dt_s": trial.dt_s, "limits": limits}
    method_name = cfg["method"]["name"]
    method = (method_name, METHODS.parse(cfg["method"], **given))
    sync = None
    if method_name in BASE_METHODS:
        sync = (cfg["sync"]["name"], SYNCS.parse(cfg["sync"], **given))
    ik = (cfg["ik"]["name"], IKS.parse(cfg["ik"], **given))
    planner = PLANNERS.parse(cfg["planner"])
    sim = (cfg["sim"]["name"], SIMS.parse(cfg["sim"], **given))
    hardware = parse_hardware(cfg.get("hardware"), trial.dt_s) if sim[0] == "hardware" else None
    conditions = conditions_from_config(cfg)
    config = TrialConfig(
        trial=trial, limits=limits, scenario=scenario, planner=planner, load_length_m=load_length_m,
        height_m=height_m, method=method, sync=sync, ik=ik, sim=sim, hardware=hardware, conditions=conditions,
    )
    _check_reach(config)
    _check_planning(config.scenario, config.planner)
    return config


def robot_settings(robot: Mapping[str, Any]) -> RobotSettings:
    """The ``robot`` group's settings (keys unprefixed; a YAML's ``defaults`` list is left out)."""
    return settings_from_mapping(RobotSettings, {k: v for k, v in robot.items() if k != "defaults"}, "robot")


def robot_limits(robot: Mapping[str, Any]) -> RobotLimits:
    """The ``robot`` group as `RobotLimits` (joint limits from units of pi)."""
    return robot_settings(robot).limits()


@functools.cache
def _arm_for(lower: tuple[float, ...], upper: tuple[float, ...], rate: tuple[float, ...]):
    from methods.ik.arm_model import ArmModel
    from sims.assets import urdf_path

    return ArmModel.from_urdf(urdf_path(), lower=list(lower), upper=list(upper), velocity_limit=list(rate))


def _limits_key(limits: RobotLimits) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
    """The joint limits as the caches' key: lower [rad], upper [rad], rate [rad/s]."""
    return (tuple(limits.joint_lower_rad.tolist()), tuple(limits.joint_upper_rad.tolist()),
            tuple(limits.joint_velocity_radps.tolist()))


def arm_model(limits: RobotLimits):
    """The one arm model (Pinocchio, from the URDF) with the robot group's joint limits; cached."""
    return _arm_for(*_limits_key(limits))


def reach(config: TrialConfig):
    """The arm's reachable disc at the trajectory height (`methods.ik.reach_disc.ReachDisc`); cached.

    The disc (a fit, milliseconds) depends only on the joint limits, the height and the margin, and
    is immutable: the check of a sweep's points and each trial's build share one per process.

    Raises:
        ConfigError: ``reach_margin_m`` leaves no disc, or nothing is reachable at ``scenario.height_m``.
    """
    try:
        return _reach_for(*_limits_key(config.limits), config.height_m, config.trial.reach_margin_m)
    except ConfigError as exc:
        raise ConfigError(_REACH_KEYS.get(exc.key, exc.key), exc.problem) from None


@functools.cache
def _reach_for(lower: tuple[float, ...], upper: tuple[float, ...], rate: tuple[float, ...], height_m: float,
               margin_m: float):
    """`reach_disc` of the arm with these limits (an error is raised again at each call, never cached)."""
    from methods.ik.reach_disc import reach_disc

    return reach_disc(_arm_for(lower, upper, rate), height_m, margin_m)


#: `reach_disc`'s argument names -> the config keys they come from.
_REACH_KEYS = {"margin_m": "reach_margin_m", "height_m": "scenario.height_m"}


def _check_reach(config: TrialConfig) -> None:
    reach(config)


@dataclass(frozen=True)
class TrialParts:
    """What a trial builds once from its config, before planning.

    Attributes:
        config: The checked config.
        arm: The arm model (Pinocchio, from the URDF, with the robot group's limits).
        reach: The arm's reachable disc at the trajectory height (rho_l is its radius).
        reach_radius_m: rho_d = gamma * rho_l [m].
        ik: The leader-follower IK solver.
    """

    config: TrialConfig
    arm: Any
    reach: Any
    reach_radius_m: float
    ik: Any

    @staticmethod
    def build(config: TrialConfig) -> TrialParts:
        """The arm model, its reach and the IK solver of ``config``."""
        arm = arm_model(config.limits)
        disc = reach(config)
        ik = IKS.build(*config.ik, arm=arm)
        return TrialParts(config, arm, disc, config.trial.gamma * disc.radius_m, ik)

    def controller(self, waypoints: Any, curves: Any, base_targets: Any):
        """The trial's controller (`methods.control.TrialController`) for the planned trajectories.

        Args:
            waypoints: (2, n_d, 3) both robots' desired end-effector waypoints [m].
            curves: The two desired trajectories T_a through them (``reference`` decides their shape).
            base_targets: (2, n_d, 2) the bases' targets [m].
        """
        from methods.control.trial_controller import home_joints
        from methods.ik.leader_follower_ik import LeaderFollowerIK

        config, trial = self.config, self.config.trial
        home = home_joints(self.arm.lower, self.arm.upper)
        lf = LeaderFollowerIK(self.ik)
        if config.is_whole_body:
            from methods.control.whole_body_mpc_controller import WholeBodyMpcController
            from methods.mpc.slq_mpc import SlqMpc

            params = dataclasses.asdict(config.method[1])
            robots = [
                SlqMpc(waypoints[a], arm=self.arm, limits=config.limits, dt_s=trial.dt_s, group_waypoints=waypoints,
                       **params)
                for a in range(2)
            ]
            _follow_exact_curves(robots, curves)
            return WholeBodyMpcController(waypoints, robots, lf, load_length_m=config.load_length_m, home_joints=home)
        from methods.control.leader_follower_controller import LeaderFollowerController
        from methods.sync.leader_selection import LeaderSelection

        given = {"dt_s": trial.dt_s, "limits": config.limits, "reach_radius_m": self.reach_radius_m,
                 "seed": trial.seed}
        make_base = METHODS.build(*config.method, **given)
        args = (
            waypoints, curves, base_targets, [make_base(i) for i in range(2)], SYNCS.build(*config.sync, **given), lf,
            LeaderSelection(trial.leader, waypoints, criterion=trial.leader_criterion),
        )
        kwargs = dict(
            predict_roles=trial.leader == "auto" and trial.leader_criterion == "tracking_error",
            arm_offset_xy=self.reach.center_base_xy, reach_radius_m=self.reach_radius_m,
            load_length_m=config.load_length_m, dt_s=trial.dt_s, limits=config.limits,
            drives_ramp=config.capabilities.drives_ramp, home_joints=home,
        )
        levels = config.conditions.effective()
        if levels.link_is_ideal(trial.dt_s):
            return LeaderFollowerController(*args, **kwargs)
        from methods.conditions import LeaderFollowerLink
        from methods.control.linked_leader_follower_controller import LinkedLeaderFollowerController

        link = LeaderFollowerLink(levels, trial.dt_s, trial.seed)
        return LinkedLeaderFollowerController(*args, link=link, arm=self.arm, **kwargs)

    def delay_compensation(self):
        """The controllers' predictor through the command latency of the conditions (none on hardware)."""
        from methods.conditions import DelayCompensation

        config, lim, dt = self.config, self.config.limits, self.config.trial.dt_s
        steps = config.conditions.effective().command_delay_steps if config.sim[0] != "hardware" else 0
        accel = (lim.max_linear_accel_mps2, lim.max_angular_accel_radps2) if config.capabilities.drives_ramp else None
        return DelayCompensation(steps, dt, accel, lim.joint_velocity_radps * dt)

    def backend(self, context: Any):
        """The backend of ``sim`` (`methods.backend_protocol.Backend`) for ``context``, seen through the conditions."""
        name = self.config.sim[0]
        return make_conditioned_backend(
            name, self.config.sim[1], lambda s: SIMS.build(name, s, context=context, hardware=self.config.hardware),
            context, self.config.conditions,
        )


def _follow_exact_curves(controllers: Any, curves: Any) -> None:
    """With ``reference=exact``: each MPC's r(t) keeps its waypoint times but runs along the exact curve."""
    from methods.planning.desired_curves import CurveView

    for controller, curve in zip(controllers, curves, strict=True):
        if isinstance(curve, CurveView):
            controller.reference = controller.reference.following(curve.points, curve.curves.waypoint_s)


def _scenario(group: Mapping[str, Any]):
    from methods.planning import Scenario

    return Scenario.from_mapping(dict(group))


def _check_planning(scenario: Any, planner: Any) -> None:
    """Every input error planning would raise (a start in collision too), without planning."""
    from methods.planning import check_planning_inputs

    try:
        check_planning_inputs(scenario, planner)
    except ConfigError as exc:
        raise (exc if exc.key.startswith("planner.") else exc.under("scenario")) from None
