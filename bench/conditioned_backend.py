"""A backend seen through the ``conditions``: what the robots sense, and how late their commands act.

`ConditionedBackend` wraps any backend. Its readings carry the poses the robots' localisation would
give (`methods.conditions.PoseSensor`; ``pose_true`` stays the truth) and its commands pass a delay
line (`methods.conditions.CommandDelay`) before the backend acts on them. It also measures what the
controllers believe: the rod length between the end effectors placed by forward kinematics on the
sensed base poses, against the true length the backend reports.

In PyBullet the per-trial physics draws (`methods.conditions.draw_disturbances`) change the rod's
mass (the payload), its axial stiffness and each wheel's friction. On hardware only the sensing is
injected on the host (the commands' latency and the physics are the robots' own).

With ``conditions=ideal`` (or any choice at ``scale=0``) nothing is wrapped: the trial runs the very
code it ran before the conditions existed, and its metrics are the same to the byte.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from methods.backend_protocol import Backend, BackendContext
from methods.conditions import (
    CommandDelay,
    ConditionLevels,
    ConditionSettings,
    PhysicalDisturbances,
    PoseSensor,
    condition_stream,
    draw_disturbances,
    rod_spring_stiffness_npm,
)
from methods.errors import ConfigError
from methods.robot_state import RobotCommand, RobotState, StepResult


def conditions_from_config(cfg: Mapping[str, Any]) -> ConditionSettings:
    """Check the ``conditions`` group against the trial (keys named from the config's root)."""
    group = cfg.get("conditions") or {}
    try:
        settings = ConditionSettings.from_config(group)
    except ConfigError as exc:
        raise exc.under("conditions") from None
    dt_s = float(cfg["dt_s"])
    if settings.link_wait_s >= dt_s:
        raise ConfigError("conditions.link_wait_s", f"must be below dt_s = {dt_s:g} s, got {settings.link_wait_s:g}")
    levels = settings.effective()
    both_ways = cfg.get("leader") == "auto" and cfg.get("leader_criterion") == "tracking_error"
    if both_ways and not levels.link_is_ideal(dt_s):
        raise ConfigError(
            "leader_criterion",
            "tracking_error solves both robots' IK on one computer each period; with a lossy or late "
            "link (conditions) use inside or outside",
        )
    return settings


class ConditionedBackend:
    """``backend`` with sensed poses, delayed commands and the belief metrics.

    Args:
        backend: The backend that holds the truth.
        levels: The scaled condition levels.
        context: What the harness gave the backend (period, seed, arm, rod length).
        delay_commands: Whether commands pass the delay line (not on hardware).
        disturbances: The physics draw applied to ``backend`` (reported in the metrics), or None.
    """

    def __init__(
        self,
        backend: Backend,
        levels: ConditionLevels,
        context: BackendContext,
        *,
        delay_commands: bool = True,
        disturbances: PhysicalDisturbances | None = None,
    ) -> None:
        self.inner = backend
        self.dt_s = backend.dt_s
        self.levels = levels
        self._context = context
        self._load_length_m = context.load_length_m
        self._sensors = [
            PoseSensor(levels, context.dt_s, condition_stream(context.seed, "pose_noise", a)) for a in range(2)
        ]
        self._delay = CommandDelay(levels.command_delay_steps if delay_commands else 0)
        self._disturbances = disturbances
        self._belief_max = 0.0
        self._belief_sq = 0.0
        self._pose_err_max = 0.0
        self._n = 0
        self._gap = np.empty(3)

    def reset(self, poses, joints) -> StepResult:
        """Reset the backend, the sensors and the delay line (it starts full of stop commands)."""
        reading = self.inner.reset(poses, joints)
        self._delay.reset([RobotCommand.stop(q) for q in joints])
        self._belief_max = self._belief_sq = self._pose_err_max = 0.0
        self._n = 0
        return self._sense(reading, first=True)

    def step(self, commands: Sequence[RobotCommand]) -> StepResult:
        """Queue this period's commands, step the backend with those due, sense the result."""
        return self._sense(self.inner.step(self._delay.push(commands)))

    def metrics(self) -> dict[str, Any]:
        """The backend's metrics, the belief's, and the physics draw."""
        out = dict(self.inner.metrics())
        out["believed_load_length_error_max_m"] = self._belief_max
        out["believed_load_length_error_rms_m"] = math.sqrt(self._belief_sq / self._n) if self._n else 0.0
        out["pose_error_max_m"] = self._pose_err_max
        out["command_delay_steps"] = self._delay.steps
        if self._disturbances is not None:
            out |= self._disturbances.as_metrics()
        return out

    def close(self) -> None:
        """Close the backend."""
        self.inner.close()

    def __enter__(self) -> ConditionedBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _sense(self, reading: StepResult, first: bool = False) -> StepResult:
        """``reading`` with the sensed poses; the belief's and the sensing's errors recorded."""
        time_s = reading.time_s
        robots, believed = [], []
        for sensor, state in zip(self._sensors, reading.robots, strict=True):
            true = state.pose_true
            pose = sensor.reset(time_s, state.pose) if first else sensor.measure(time_s, state.pose)
            robots.append(RobotState(pose, true, state.joints, state.ee_position, state.v, state.omega))
            # where the robot believes its end effector is: the true one carried by the sensing error
            # (sensed pose * true pose^-1), the arm's reach in its base frame being what it is;
            # Pose2D.to_base then to_world, in scalars (the same operations in the same order)
            tx, ty, tt = true.x, true.y, true.theta
            px, py, pt = pose.x, pose.y, pose.theta
            miss = math.hypot(px - tx, py - ty)
            if miss > self._pose_err_max:
                self._pose_err_max = miss
            ex, ey, ez = state.ee_position.tolist()
            c, s = math.cos(tt), math.sin(tt)
            dx, dy = ex - tx, ey - ty
            bx, by = c * dx + s * dy, -s * dx + c * dy
            c, s = math.cos(pt), math.sin(pt)
            believed.append((px + c * bx - s * by, py + s * bx + c * by, ez))
        (x0, y0, z0), (x1, y1, z1) = believed
        gap = self._gap  # np.linalg.norm's own sum (BLAS's dot), on a buffer rather than a new array
        gap[0], gap[1], gap[2] = x0 - x1, y0 - y1, z0 - z1
        belief_error = math.sqrt(gap.dot(gap)) - self._load_length_m
        if not first:
            if abs(belief_error) > self._belief_max:
                self._belief_max = abs(belief_error)
            self._belief_sq += belief_error * belief_error
            self._n += 1
        signals = {**reading.signals, "believed_load_length_error_m": belief_error}
        return StepResult(time_s, (robots[0], robots[1]), signals, reading.failure)


def make_conditioned_backend(
    name: str,
    sim_settings: Any,
    build: Callable[[Any], Backend],
    context: BackendContext,
    settings: ConditionSettings,
) -> Backend:
    """The backend ``build(sim_settings)`` of ``sim=name`` under ``settings``; bare when nothing would change.

    Args:
        name: ``sim.name``.
        sim_settings: The ``sim`` group's checked settings (`bench.sim_registry.SIMS`).
        build: Builds the backend from (possibly disturbed) ``sim`` settings.
        context: What the harness gives the backend.
        settings: The ``conditions``.
    """
    levels = settings.effective()
    disturbances = None
    if name == "pybullet" and levels.disturbs_physics:
        disturbances = draw_disturbances(levels, context.seed)
        sim_settings = disturbed_pybullet_config(sim_settings, disturbances)
    delay = name != "hardware" and levels.command_delay_steps > 0
    if levels.senses_ideally(context.dt_s) and not delay and disturbances is None:
        return build(sim_settings)
    backend = build(sim_settings)
    if disturbances is not None:
        for robot, factors in zip(backend.robots, disturbances.wheel_friction_factor, strict=True):  # type: ignore[attr-defined]
            robot.scale_wheel_friction(factors)
    return ConditionedBackend(backend, levels, context, delay_commands=name != "hardware", disturbances=disturbances)


def rod_stiffness_npm(name: str, sim_settings: Any, settings: ConditionSettings, seed: int) -> float:
    """The stiffness [N/m] the rod force model takes for ``sim=name`` (`methods.conditions.rod_spring_force`).

    PyBullet's own spring (``sim.rod_axial_stiffness_npm``) where it runs, else
    ``conditions.rod_axial_stiffness_npm``; either times the trial's drawn stiffness factor.
    """
    nominal = getattr(sim_settings, "rod_axial_stiffness_npm", None) if name == "pybullet" else None
    return rod_spring_stiffness_npm(settings.effective(), seed, nominal)


def disturbed_pybullet_config(config: Any, disturbances: PhysicalDisturbances) -> Any:
    """PyBullet's settings (`PybulletConfig`) with this trial's payload and rod stiffness drawn."""
    return dataclasses.replace(
        config,
        rod_mass_kg=float(config.rod_mass_kg) + disturbances.payload_mass_kg,
        rod_axial_stiffness_npm=float(config.rod_axial_stiffness_npm) * disturbances.rod_stiffness_factor,
    )


__all__ = [
    "ConditionedBackend", "conditions_from_config", "disturbed_pybullet_config", "make_conditioned_backend",
    "rod_stiffness_npm",
]
