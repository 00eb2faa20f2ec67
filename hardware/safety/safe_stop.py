"""The safe stop: zero every base's velocity, then switch off every arm servo's torque, trying each device."""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass

from hardware.drivers.robot_io import RobotIO, StopAction


@dataclass(frozen=True)
class SafeStopReport:
    """What a safe stop did.

    Attributes:
        reason: Why it ran.
        actions: Every action tried, in order.
        started_wall_s: ``time.monotonic()`` at its start [s].
        finished_wall_s: ``time.monotonic()`` at its end [s].
    """

    reason: str
    actions: tuple[StopAction, ...]
    started_wall_s: float
    finished_wall_s: float

    @property
    def ok(self) -> bool:
        """Whether every device confirmed its action."""
        return all(action.ok for action in self.actions)

    def summary(self) -> str:
        """One line: confirmed actions per kind, and the devices that did not confirm."""
        parts = []
        for kind in dict.fromkeys(a.action for a in self.actions):
            done = [a for a in self.actions if a.action == kind]
            parts.append(f"{kind} {sum(a.ok for a in done)}/{len(done)}")
        failed: dict[tuple[str, str], list[str]] = {}
        for a in self.actions:
            if not a.ok:
                failed.setdefault((a.device, a.detail), []).append(a.action)
        text = ", ".join(parts)
        if not failed:
            return text
        words = "; ".join(f"{device} {', '.join(kinds)}: {detail}" for (device, detail), kinds in failed.items())
        return f"{text} (not confirmed: {words})"


_PHASES = (
    ("send_stop_base", "zero velocity sent"),
    ("send_torque_off", "torque off sent"),
    ("stop_base", "zero velocity"),
    ("torque_off", "torque off"),
)


def safe_stop(ios: Sequence[RobotIO], reason: str) -> SafeStopReport:
    """Zero base velocity on every robot, then torque off on every arm servo of every robot.

    First both commands are broadcast to every robot without waiting for replies (Sync Write,
    RPDO), so that every device that can hear has them within milliseconds even on a lossy bus;
    then each device is written again and its status confirmed. Every device is tried even when
    others fail or raise; a Ctrl-C during the stop is held until the stop is complete and then
    raised again, carrying the report as its ``safe_stop_report`` attribute.

    Args:
        ios: The robots' buses.
        reason: Why the trial stops.
    """
    started = time.monotonic()
    actions: list[StopAction] = []
    interrupted: BaseException | None = None
    for phase, action in _PHASES:
        for io in ios:
            try:
                result = getattr(io, phase)()
                actions.extend(result if isinstance(result, list) else [result])
            except (KeyboardInterrupt, SystemExit) as exc:
                interrupted = interrupted or exc
                actions.append(StopAction(io.name, action, False, "interrupted", time.monotonic()))
            except Exception as exc:  # noqa: BLE001 - every device must be tried
                actions.append(StopAction(io.name, action, False, f"{type(exc).__name__}: {exc}", time.monotonic()))
    report = SafeStopReport(reason, tuple(actions), started, time.monotonic())
    if interrupted is not None:
        interrupted.safe_stop_report = report  # type: ignore[attr-defined] # the caller keeps the record
        raise interrupted
    return report
