"""The ``sim=hardware`` config group: pacing and safety thresholds of the hardware control loop."""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from hardware.hardware_config import int_key, reject_unknown
from methods.backend_protocol import BackendCapabilities
from methods.errors import ConfigError, check_in_range, check_non_negative, check_positive


@dataclass(frozen=True)
class TrialTiming:
    """``sim=hardware``: pacing and safety thresholds of the control loop.

    Attributes:
        realtime: Pace the loop at the control period on the wall clock (``None``: decide by
            hardware kind, True on real robots, False on the emulators).
        deadline_tolerance_s: Lateness of a step beyond which it counts as a missed deadline [s].
        max_consecutive_deadline_misses: Misses in a row that stop the trial.
        max_overrun_s: A single step this late stops the trial at once [s].
        comm_failure_budget: Consecutive failed exchanges with one robot tolerated (holding the
            last state) before the safe stop.
        command_timeout_s: Host watchdog: a base whose command is older than this is braked [s].
        reset_joint_speed_radps: Joint speed of the move to the start configuration [rad/s].
        reset_timeout_s: Longest time for that move [s].
        joint_tolerance_rad: Joint error at which the move counts as done [rad].
        frozen_encoder_steps: Steps of commanded motion with an unchanged encoder that count as a frozen encoder.
    """

    realtime: bool | str | None
    deadline_tolerance_s: float
    max_consecutive_deadline_misses: int
    max_overrun_s: float
    comm_failure_budget: int
    command_timeout_s: float
    reset_joint_speed_radps: float
    reset_timeout_s: float
    joint_tolerance_rad: float
    frozen_encoder_steps: int

    def __post_init__(self) -> None:
        """Check every key (named without the ``sim.`` prefix, which the harness adds); ``auto`` -> None."""
        if self.realtime in ("auto", None):
            object.__setattr__(self, "realtime", None)
        elif not isinstance(self.realtime, bool):
            raise ConfigError("realtime", f"must be true, false or auto; got {self.realtime!r}")
        values = dataclasses.asdict(self)
        check_non_negative("deadline_tolerance_s", self.deadline_tolerance_s)
        int_key(values, "max_consecutive_deadline_misses", 0, "", low=1)
        check_positive("max_overrun_s", self.max_overrun_s)
        int_key(values, "comm_failure_budget", 0, "", low=0)
        check_positive("command_timeout_s", self.command_timeout_s)
        check_in_range("reset_joint_speed_radps", self.reset_joint_speed_radps, 0.0, 4.0, low_open=True)
        check_positive("reset_timeout_s", self.reset_timeout_s)
        check_positive("joint_tolerance_rad", self.joint_tolerance_rad)
        int_key(values, "frozen_encoder_steps", 0, "", low=2)

    @property
    def capabilities(self) -> BackendCapabilities:
        """Real drives ramp at their acceleration limits; poses come from wheel odometry."""
        return BackendCapabilities(drives_ramp=True, poses_estimated=True)

    @staticmethod
    def from_config(cfg: Mapping[str, Any]) -> TrialTiming:
        """Read the ``sim`` group; a key it leaves out takes its value from ``conf/sim/hardware.yaml``.

        Raises:
            ConfigError: (key unprefixed) An unknown key or a value out of range.
        """
        known = {f.name for f in dataclasses.fields(TrialTiming)}
        reject_unknown(cfg, known | {"name", "defaults"}, "")  # "defaults": the YAML's schema line
        values = {**_conf_values(), **{key: cfg[key] for key in known if key in cfg}}
        return TrialTiming(**{key: values[key] for key in known})


@functools.cache
def _conf_values() -> dict[str, Any]:
    """The values ``conf/sim/hardware.yaml`` sets (the one home of this group's defaults)."""
    with open(Path(__file__).resolve().parents[1] / "conf" / "sim" / "hardware.yaml", encoding="utf-8") as f:
        return {k: v for k, v in yaml.safe_load(f).items() if k not in ("name", "defaults")}
