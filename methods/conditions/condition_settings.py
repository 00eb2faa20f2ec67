"""The ``conditions`` group's values, checked, and the one multiplier ``scale`` over all of them.

Every level is an imperfection of the ideal world: a standard deviation, a delay, a loss rate, a
spread, or the localisation's sampling interval (1 / rate). ``scale`` multiplies each of them (loss
rates are clipped at 1, a delay in periods is rounded), so ``scale = 0`` is the ideal world whatever
the choice and a sweep over ``scale`` walks from ideal through the chosen conditions to harsher
ones. What is a design choice rather than an imperfection is not scaled: how often the robots talk
(``link_rate_hz``), how long the follower waits and when the robots hold or give up, and the shapes
of the processes (the burst length of the losses, the bias's time constant, a scheduled outage).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from methods.errors import ConfigError, check_choice, check_in_range, check_non_negative, check_positive

#: How a pose is formed between two localisation samples.
BETWEEN_SAMPLES = ("hold", "odometry")


@dataclass(frozen=True)
class ConditionSettings:
    """What the robots sense, how late their commands act, how the two talk, and the physics' spread.

    Attributes:
        name: The choice (``ideal``, ``lab``, ``field`` or a lab's own).
        scale: Multiplier >= 0 over every level below (see the module docstring).
        pose_noise_m: Std of the white noise on each of x, y of a localisation sample in [m].
        heading_noise_deg: Std of the white noise on the heading of a sample in [deg].
        pose_bias_m: Stationary std of the slowly varying bias on each of x, y in [m]
            (a first-order Gauss-Markov process).
        heading_bias_deg: Stationary std of the heading bias in [deg].
        bias_time_constant_s: Correlation time of the biases in [s] (not scaled).
        pose_rate_hz: Localisation samples per second; between samples see ``pose_between_samples``.
        pose_between_samples: ``hold`` (the last sample) or ``odometry`` (the last sample's
            correction applied to the backend's own pose: AMCL's map -> odom over wheel odometry).
        command_delay_steps: Control periods between a command's computation and its action.
        link_rate_hz: Messages per second each robot sends the other (not scaled).
        link_delay_s: Fixed part of the one-way latency of a message in [s].
        link_jitter_s: Mean of the exponential extra latency of a message in [s].
        link_loss_rate: Long-run fraction of messages lost, in [0, 1].
        link_burst_length: Mean number of consecutive losses (Gilbert-Elliott channel), >= 1
            (not scaled).
        link_wait_s: How long into a period a robot waits for the other's message of that period
            before using the last one it has, in [s] (not scaled).
        link_timeout_s: Age of the newest message beyond which a robot stops and holds its arm
            in [s] (not scaled).
        link_abort_s: A hold longer than this fails the trial, in [s]; 0 never (not scaled).
        link_outage_start_s: Start of a scheduled total outage of both directions in [s] (not scaled).
        link_outage_s: Its duration in [s]; 0 for none (not scaled).
        wheel_friction_spread: Relative std of each wheel's friction factor (PyBullet).
        payload_mass_kg: Largest extra mass on the rod in [kg], drawn uniformly per trial (PyBullet).
        rod_stiffness_spread: Relative std of the rod's axial stiffness factor (PyBullet; also the
            rod force model's elsewhere).
        rod_axial_stiffness_npm: Axial stiffness of the load path (arms, grippers, fixtures) in
            [N/m] that turns the true rod-length error into the rod force where no backend
            measures it (`methods.conditions.rod_spring_force`; not scaled).
    """

    name: str = "ideal"
    scale: float = 1.0
    pose_noise_m: float = 0.0
    heading_noise_deg: float = 0.0
    pose_bias_m: float = 0.0
    heading_bias_deg: float = 0.0
    bias_time_constant_s: float = 10.0
    pose_rate_hz: float = 1000.0
    pose_between_samples: str = "hold"
    command_delay_steps: int = 0
    link_rate_hz: float = 1000.0
    link_delay_s: float = 0.0
    link_jitter_s: float = 0.0
    link_loss_rate: float = 0.0
    link_burst_length: float = 1.0
    link_wait_s: float = 0.02
    link_timeout_s: float = 0.25
    link_abort_s: float = 10.0
    link_outage_start_s: float = 0.0
    link_outage_s: float = 0.0
    wheel_friction_spread: float = 0.0
    payload_mass_kg: float = 0.0
    rod_stiffness_spread: float = 0.0
    rod_axial_stiffness_npm: float = 200.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise ConfigError("name", f"must be a non-empty string, got {self.name!r}")
        for key in (
            "scale", "pose_noise_m", "heading_noise_deg", "pose_bias_m", "heading_bias_deg", "link_delay_s",
            "link_jitter_s", "link_wait_s", "link_abort_s", "link_outage_start_s", "link_outage_s",
            "wheel_friction_spread", "payload_mass_kg", "rod_stiffness_spread",
        ):
            check_non_negative(key, getattr(self, key))
        for key in (
            "bias_time_constant_s", "pose_rate_hz", "link_rate_hz", "link_timeout_s", "rod_axial_stiffness_npm",
        ):
            check_positive(key, getattr(self, key))
        check_in_range("link_loss_rate", self.link_loss_rate, 0.0, 1.0)
        if not _finite(self.link_burst_length) or self.link_burst_length < 1.0:
            raise ConfigError("link_burst_length", f"must be >= 1 (messages), got {self.link_burst_length!r}")
        check_choice("pose_between_samples", self.pose_between_samples, BETWEEN_SAMPLES)
        steps = self.command_delay_steps
        if isinstance(steps, bool) or not isinstance(steps, int) or steps < 0:
            raise ConfigError("command_delay_steps", f"must be an integer >= 0, got {steps!r}")
        for key in ("wheel_friction_spread", "rod_stiffness_spread"):
            if getattr(self, key) >= 1.0:
                raise ConfigError(key, f"must be in [0, 1) (relative), got {getattr(self, key)!r}")

    @staticmethod
    def from_config(group: Mapping[str, Any]) -> ConditionSettings:
        """Check the ``conditions`` group (keys relative to it) and build the settings."""
        names = {f.name for f in dataclasses.fields(ConditionSettings)}
        unknown = sorted(set(group) - names)
        if unknown:
            raise ConfigError(unknown[0], f"is not a conditions key; the keys are {', '.join(sorted(names))}")
        values = dict(group)
        for key in ("command_delay_steps",):
            if isinstance(values.get(key), float) and float(values[key]).is_integer():
                values[key] = int(values[key])
        return ConditionSettings(**values)

    def effective(self) -> ConditionLevels:
        """The levels after ``scale``: what the models use."""
        s = self.scale
        return ConditionLevels(
            pose_noise_m=s * self.pose_noise_m,
            heading_noise_rad=math.radians(s * self.heading_noise_deg),
            pose_bias_m=s * self.pose_bias_m,
            heading_bias_rad=math.radians(s * self.heading_bias_deg),
            bias_time_constant_s=self.bias_time_constant_s,
            pose_interval_s=s / self.pose_rate_hz,
            pose_between_samples=self.pose_between_samples,
            command_delay_steps=int(round(s * self.command_delay_steps)),
            link_interval_s=1.0 / self.link_rate_hz,
            link_delay_s=s * self.link_delay_s,
            link_jitter_s=s * self.link_jitter_s,
            link_loss_rate=min(1.0, s * self.link_loss_rate),
            link_burst_length=self.link_burst_length,
            link_wait_s=self.link_wait_s,
            link_timeout_s=self.link_timeout_s,
            link_abort_s=self.link_abort_s,
            link_outage_start_s=self.link_outage_start_s,
            link_outage_s=self.link_outage_s,
            wheel_friction_spread=min(0.95, s * self.wheel_friction_spread),
            payload_mass_kg=s * self.payload_mass_kg,
            rod_stiffness_spread=min(0.95, s * self.rod_stiffness_spread),
            rod_axial_stiffness_npm=self.rod_axial_stiffness_npm,
        )


@dataclass(frozen=True)
class ConditionLevels:
    """The scaled levels the models use (see `ConditionSettings` for each; intervals in [s], angles in [rad])."""

    pose_noise_m: float
    heading_noise_rad: float
    pose_bias_m: float
    heading_bias_rad: float
    bias_time_constant_s: float
    pose_interval_s: float
    pose_between_samples: str
    command_delay_steps: int
    link_interval_s: float
    link_delay_s: float
    link_jitter_s: float
    link_loss_rate: float
    link_burst_length: float
    link_wait_s: float
    link_timeout_s: float
    link_abort_s: float
    link_outage_start_s: float
    link_outage_s: float
    wheel_friction_spread: float
    payload_mass_kg: float
    rod_stiffness_spread: float
    rod_axial_stiffness_npm: float

    def senses_ideally(self, dt_s: float) -> bool:
        """Whether the controllers see the backend's pose unchanged at every period of ``dt_s`` [s]."""
        return (
            self.pose_noise_m == 0.0 and self.heading_noise_rad == 0.0 and self.pose_bias_m == 0.0
            and self.heading_bias_rad == 0.0 and self.pose_interval_s <= dt_s * (1.0 + 1e-9)
        )

    def link_is_ideal(self, dt_s: float) -> bool:
        """Whether every message arrives within its own period (then the link changes nothing)."""
        return (
            self.link_loss_rate == 0.0 and self.link_outage_s == 0.0 and self.link_jitter_s == 0.0
            and self.link_delay_s <= self.link_wait_s and self.link_interval_s <= dt_s * (1.0 + 1e-9)
        )

    @property
    def disturbs_physics(self) -> bool:
        """Whether any physical parameter is drawn away from its nominal value."""
        return self.wheel_friction_spread > 0.0 or self.payload_mass_kg > 0.0 or self.rod_stiffness_spread > 0.0


def _finite(value: object) -> bool:
    try:
        return math.isfinite(float(value))  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return False
