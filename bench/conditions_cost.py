"""What ``conditions=lab`` costs against ``ideal`` on the kinematic PNG trial: the harness's share and the total.

Three trials run alternately in one process, so load on the machine hits them alike:

- ``ideal``: the trial as the paper runs it;
- ``zero_effect``: ``lab``'s machinery with levels that change nothing (noise, bias and loss rate of
  1e-300, a link whose every message arrives within its period, no command latency). The wrapper,
  the pose sensors with their draws, the link and the linked controller all run, and the trial is
  the ideal one to the bit (same steps, same metrics), so its ratio to ``ideal`` is the harness's
  own overhead. The command delay line is the one part left out: one period of latency changes the
  trial;
- ``lab``: the full ``lab`` trial. It also does the trial's own extra work (noisy poses make the IK
  iterate more, the robots stop more often and take more steps): its per-step ratio counts that,
  the whole-trial ratio the extra steps too; its per-step ratio without the IK solves' own time
  (their wall time, from the step records, taken out of both trials) leaves the more iterations out.

Each ratio is in wall time and in CPU time (``time.process_time``: on a shared machine the time the
process was not running is left out). Measured by `alternating`; nothing is asserted about time.
"""

from __future__ import annotations

import math
import statistics
import time
from collections.abc import Sequence
from typing import Any

#: ``lab`` with every effect at zero (module docstring); the trial equals ``ideal``'s to the bit.
ZERO_EFFECT = [
    "conditions=lab", "conditions.pose_noise_m=1e-300", "conditions.heading_noise_deg=1e-300",
    "conditions.pose_bias_m=1e-300", "conditions.heading_bias_deg=1e-300", "conditions.command_delay_steps=0",
    "conditions.link_loss_rate=1e-300", "conditions.link_jitter_s=1e-12",
]
#: The per-step, per-trial and per-step-without-IK ratios.
UNITS = ("step", "trial", "step_ex_ik")
#: The three trials, by name.
KINDS = {"ideal": ["conditions=ideal"], "zero_effect": ZERO_EFFECT, "lab": ["conditions=lab"]}


def conditions_trial(overrides: Sequence[str]):
    """The kinematic paper trial (`bench.trial.Trial`, no MCAP, no progress lines) with ``overrides``."""
    from omegaconf import OmegaConf

    from bench.config_check import compose_config
    from bench.trial import Trial

    cfg = compose_config(["sim=kinematic", "log_mcap=false", "progress=false", *overrides])
    return Trial(OmegaConf.to_container(cfg, resolve=True))


def alternating(rounds: int) -> tuple[dict[str, float], dict[str, dict[str, Any]]]:
    """``rounds`` rounds of the three trials: the ratios to ``ideal`` (medians) and each kind's last metrics.

    Ratio keys are ``<kind>_<clock>_<unit>`` (kind ``zero_effect`` or ``lab``, clock ``wall`` or
    ``cpu``, unit in `UNITS`), plus, for every kind, ``<kind>_steps`` and ``<kind>_wall_step_us``
    (its median wall time a step [µs], the scale the ratios are of).
    """
    times: dict[tuple[str, str, str], list[float]] = {
        (clock, unit, k): [] for clock in ("wall", "cpu") for unit in UNITS for k in KINDS
    }
    metrics: dict[str, dict[str, Any]] = {}
    for _ in range(rounds):
        for kind, overrides in KINDS.items():
            trial = conditions_trial(overrides)
            tic, cpu = time.perf_counter(), time.process_time()
            outcome = trial.run()
            spent = {"wall": time.perf_counter() - tic, "cpu": time.process_time() - cpu}
            metrics[kind] = outcome.metrics
            ik_s = math.fsum(t for r in outcome.records for t in (r.ik_time_leader_s, r.ik_time_follower_s) if t == t)
            for clock, value in spent.items():
                times[clock, "trial", kind].append(value)
                times[clock, "step", kind].append(value / outcome.metrics["steps"])
                times[clock, "step_ex_ik", kind].append((value - ik_s) / outcome.metrics["steps"])

    def ratio(clock: str, unit: str, kind: str) -> float:
        return statistics.median(times[clock, unit, kind]) / statistics.median(times[clock, unit, "ideal"])

    ratios = {
        f"{kind}_{clock}_{unit}": ratio(clock, unit, kind)
        for kind in ("zero_effect", "lab") for clock in ("wall", "cpu") for unit in UNITS
    } | {f"{kind}_steps": metrics[kind]["steps"] for kind in KINDS}
    ratios |= {f"{kind}_wall_step_us": statistics.median(times["wall", "step", kind]) * 1e6 for kind in KINDS}
    return ratios, metrics
