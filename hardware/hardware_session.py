"""The hardware session: ports, devices and their lifecycle, and the two kinds of safe stop."""

from __future__ import annotations

import gc
import threading
import time

import numpy as np

from hardware.drivers.canopen_master import CanopenMaster
from hardware.drivers.robot_io import RobotIO, RobotReading
from hardware.drivers.setup_retry import retry_outcome
from hardware.emulation.emulated_rig import EmulatedRig
from hardware.first_run import confirm_torque_on, joints_outside_limits
from hardware.hardware_config import ROBOTS, HardwareConfig
from hardware.lifecycle import Lifecycle, LifecycleState
from hardware.period_exchange import PeriodExchange
from hardware.robot_io_factory import build_emulated_rig, build_robot_ios
from hardware.safety.command_limiter import CommandLimiter
from hardware.safety.command_watchdog import CommandWatchdog
from hardware.safety.deadline_monitor import DeadlineMonitor
from hardware.safety.failure_budget import FailureBudget
from hardware.safety.frozen_encoder_monitor import FrozenEncoderMonitor
from hardware.safety.safe_stop import HARD, SOFT, SafeStopReport, safe_stop
from hardware.timing_stats import TimingStats
from hardware.trial_timing import TrialTiming
from hardware.wheel_odometry import WheelOdometry
from methods.backend_protocol import BackendContext
from methods.errors import ConfigError, HardwareFault
from methods.robot_state import RobotState


class HardwareSession:
    """Two robots' buses through their lifecycle (after ros2_control), and the stops that end it.

    ``configure`` opens the ports, pings every device, reads each once, checks the joints against
    their limits and sets the modes; ``activate`` asks the operator (real robots, unless
    ``hardware.yes``), holds the present state, switches torque on and writes the joints' motion
    profile (read back); ``deactivate`` and `close` end in a soft stop; a fault's stop leaves the
    session in ``error``. Two stops (`safe_stop`): soft (bases to zero, arms holding under a slow
    profile) after Ctrl-C, SIGTERM, an exception, a missed deadline or an exhausted failure
    budget; hard (bases to zero, arm torque off) after a servo hardware error or shutdown, a frozen
    encoder or a lost port. ``hardware.soft_stop_arms=torque_off`` makes the arms' stop hard always.

    Args:
        timing: ``sim=hardware`` settings.
        config: ``hardware`` settings.
        context: What the harness knows of the robots.
    """

    def __init__(self, timing: TrialTiming, config: HardwareConfig, context: BackendContext) -> None:
        if context.dt_s <= 0:
            raise ConfigError("dt_s", f"must be > 0, got {context.dt_s!r}")
        realtime = timing.realtime if timing.realtime is not None else not config.emulated
        if not config.emulated and not realtime:
            raise ConfigError("sim.realtime", "must be true (or auto) on real robots")
        self.scale = config.speed_scale
        self.period_s = context.dt_s / self.scale
        if config.device == "opencr" and self.period_s > config.heartbeat_period_s + 1e-9:
            key = "hardware.speed_scale" if self.scale < 1 else "dt_s"
            raise ConfigError(
                key, f"OpenCR needs a heartbeat every {config.heartbeat_period_s} s; a period lasts {self.period_s:g} s"
            )
        if realtime and timing.command_timeout_s <= self.period_s:
            raise ConfigError("sim.command_timeout_s", f"must exceed the period on the robots, {self.period_s:g} s")
        self.dt_s = context.dt_s
        self.timing, self.config, self.context, self.realtime = timing, config, context, realtime
        self.lifecycle = Lifecycle()
        lim = context.limits
        self.rig: EmulatedRig | None = None
        self.ios: list[RobotIO] = []
        self.master: CanopenMaster | None = None
        self.exchange: PeriodExchange | None = None
        self.limiters = [CommandLimiter(lim, self.dt_s) for _ in ROBOTS]
        self.budgets = [FailureBudget(timing.comm_failure_budget) for _ in ROBOTS]
        self.odometry = [WheelOdometry(lim.wheel_radius_m, lim.wheel_separation_m) for _ in ROBOTS]
        self.encoders = FrozenEncoderMonitor(timing.frozen_encoder_steps)
        self.deadline = DeadlineMonitor(
            self.period_s, realtime, timing.deadline_tolerance_s, timing.max_consecutive_deadline_misses,
            timing.max_overrun_s,
        )  # fmt: skip
        self.watchdog = CommandWatchdog(timing.command_timeout_s, self._on_command_timeout) if realtime else None
        self.io_lock = threading.RLock()
        self.readings: list[RobotReading | None] = [None, None]
        self.held = [False, False]
        self.states: tuple[RobotState, RobotState] | None = None
        self.step_io = TimingStats("step bus exchange")
        self.clipped_steps = 0
        self.clip_reasons: dict[str, int] = {}
        self.final_stop: SafeStopReport | None = None
        self.safe_stop_report: SafeStopReport | None = None
        self.exit_reason: str | None = None
        self.detected_wall_s: float | None = None
        self.events: list[tuple[float, str]] = []
        self._drained = 0
        self._step = 0
        self._t0 = 0.0
        self._closed = False
        self._gc_frozen = False

    def __enter__(self) -> HardwareSession:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: object) -> None:
        try:
            if exc is not None and self.lifecycle.state is LifecycleState.ACTIVE:
                self._stop_on_exception(exc)  # Ctrl-C or an error in the harness between two steps
        finally:
            self.close()  # also after a second Ctrl-C during that stop: ports, emulators, heap freeze

    def configure(self) -> None:
        """Open every port, ping and read every device once, then set the modes (torque off)."""
        self.lifecycle.require(LifecycleState.UNCONFIGURED, "configure")
        cfg, lim = self.config, self.context.limits
        if cfg.emulated and self.rig is None:
            self.rig = self._make_rig()
            self.rig.start()
        self.ios, self.master = build_robot_ios(cfg, lim, self.rig)
        self.exchange = PeriodExchange(self.ios, self.io_lock, self.watchdog, self._pace, self.deadline)
        for io in self.ios:
            io.open()
        for i, io in enumerate(self.ios):
            outcome = io.read_initial()
            if not outcome.ok:
                raise outcome.fault or HardwareFault(io.name, f"first read failed: {outcome.reason}")
            self.readings[i] = outcome.reading
        for io in self.ios:
            io.configure()
        self.lifecycle.transition("configure")
        self._event("configured")

    def activate(self) -> None:
        """Check the joints against their limits, ask the operator (real robots), hold, torque on, profile."""
        self.lifecycle.require(LifecycleState.INACTIVE, "activate")
        for i, io in enumerate(self.ios):
            outcome = retry_outcome(io.read)
            if not outcome.ok:
                raise outcome.fault or HardwareFault(io.name, f"read before enabling failed: {outcome.reason}")
            self.readings[i] = outcome.reading
        lim = self.context.limits
        for io, reading in zip(self.ios, self.readings, strict=True):
            assert reading is not None
            outside = joints_outside_limits(io.name, reading.joints_rad, lim.joint_lower_rad, lim.joint_upper_rad)
            if outside and not self.config.recover_joints:
                raise HardwareFault(io.name, f"{outside}: move it inside by hand, or set hardware.recover_joints=true")
            if outside:  # recovery: goals (and a direct bus's position limits) widened to where it rests
                low = np.minimum(lim.joint_lower_rad, reading.joints_rad)
                io.set_goal_bounds(low, np.maximum(lim.joint_upper_rad, reading.joints_rad))
                io.configure()  # torque is still off: the servos' position limits follow
                self._event(f"{outside}: recovering slowly under the profile")
        if not self.config.emulated and not self.config.yes and not confirm_torque_on(", ".join(ROBOTS)):
            raise HardwareFault("operator", "torque-on declined at the prompt")
        for io in self.ios:
            io.enable()
        self.lifecycle.transition("activate")
        if self.watchdog is not None:
            self.watchdog.start()
        self._event("activated: torque on, joint profile written and read back")

    def deactivate(self, reason: str = "deactivated") -> SafeStopReport:
        """Soft stop (bases to zero, arms held), release the wheels; back to inactive."""
        self.lifecycle.require(LifecycleState.ACTIVE, "deactivate")
        if self.watchdog is not None:
            self.watchdog.stop()
        with self.io_lock:
            report = safe_stop(self.ios, reason, self._arms(SOFT))  # an orderly stop, not a fault's
            self._release_bases()
        self.lifecycle.transition("deactivate")
        self._event(f"deactivated: {report.summary()}")
        return report

    def drain_events(self) -> list[tuple[float, str, str]]:
        """Lifecycle events not handed out yet, as (trial time [s], level, text), for the trial's event log."""
        fresh = self.events[self._drained :]
        self._drained = len(self.events)
        return [(t, "warning" if "stop" in text or "fail" in text else "info", text) for t, text in fresh]

    def close(self) -> None:
        """Soft-stop and release whatever is still active, close every port, stop the emulators (idempotent)."""
        if self._closed:
            return
        self._closed = True
        try:
            if self.watchdog is not None:
                self.watchdog.stop()
            if self.lifecycle.state is LifecycleState.ACTIVE:
                with self.io_lock:
                    self.final_stop = safe_stop(self.ios, "trial ended", self._arms(SOFT))
                    self._release_bases()
                self._event(f"closed: {self.final_stop.summary()}")
            elif self.lifecycle.state is LifecycleState.ERROR:
                with self.io_lock:
                    self._release_bases()
                self._event("closed after the safe stop")
        finally:
            for io in self.ios:
                try:
                    io.close()
                except Exception:  # noqa: BLE001 - closing must go on
                    pass
            if self.master is not None:
                self.master.disconnect()
            if self.rig is not None:
                self.rig.stop()
            if self._gc_frozen:
                gc.unfreeze()
                self._gc_frozen = False
            if self.lifecycle.state is not LifecycleState.FINALIZED:
                self.lifecycle.transition("finalize")

    def _pace(self) -> None:
        if self.rig is not None and not self.realtime:
            self.rig.advance(self.period_s, self._sent_counts())
        else:
            self.deadline.wait()

    def _sent_counts(self) -> dict[str, int]:
        sent: dict[str, int] = {}
        for io in self.ios:
            port = getattr(io, "port", None)
            if port is not None:
                sent[io.name] = port.handler.bytes_written
        if self.master is not None:
            for node_id, count in self.master.rpdo_sent.items():
                sent[f"can{node_id}"] = count
        return sent

    def _time_s(self) -> float:
        """Trial time [s]: the robots' time times the speed scale."""
        if self.rig is not None and not self.realtime:
            return self._step * self.dt_s
        return (time.monotonic() - self._t0) * self.scale

    def _arms(self, kind: str) -> str:
        """The stop the arms get: a soft stop holds them unless ``hardware.soft_stop_arms=torque_off``."""
        return HARD if kind == HARD or self.config.soft_stop_arms == "torque_off" else SOFT

    def _stop_on_exception(self, exc: BaseException) -> None:
        if self.lifecycle.state in (LifecycleState.ERROR, LifecycleState.FINALIZED):
            return
        if self.exit_reason is not None and self.safe_stop_report is not None:
            # a fault's safe stop ran to the end and a Ctrl-C came during it: the fault is the reason
            self.lifecycle.transition("error")
            return
        if isinstance(exc, KeyboardInterrupt):
            reason = "interrupted (Ctrl-C)"
        elif isinstance(exc, SystemExit):
            reason = "terminated (SIGTERM or exit)"
        else:
            reason = f"{type(exc).__name__}: {exc}"
        self.detected_wall_s = time.monotonic()
        self.exit_reason = self.exit_reason or reason
        if self.watchdog is not None:
            self.watchdog.stop()
        try:
            report = self._run_safe_stop(reason, SOFT)
        finally:
            self.lifecycle.transition("error")
        self._event(f"safe stop: {reason}; {report.summary()}")

    def _run_safe_stop(self, reason: str, kind: str) -> SafeStopReport:
        """`safe_stop` under the I/O lock, its report kept even when a Ctrl-C during it is raised again."""
        with self.io_lock:
            try:
                report = safe_stop(self.ios, reason, self._arms(kind))
            except (KeyboardInterrupt, SystemExit) as exc:
                self.safe_stop_report = getattr(exc, "safe_stop_report", None) or self.safe_stop_report
                raise
        self.safe_stop_report = report
        return report

    def _on_command_timeout(self, age_s: float) -> None:
        """Watchdog thread: the harness has not stepped for ``age_s`` [s]; brake the bases."""
        if not self.io_lock.acquire(timeout=0.2):
            return
        try:
            if self.lifecycle.state is LifecycleState.ACTIVE:
                for io in self.ios:
                    io.stop_base()
                self._event(f"command timeout: no step for {age_s:.3f} s, bases braked")
        finally:
            self.io_lock.release()

    def _release_bases(self) -> None:
        for io in self.ios:
            try:
                io.release_base()
            except Exception:  # noqa: BLE001 - release every base
                pass

    def _make_rig(self) -> EmulatedRig:
        return build_emulated_rig(self.config, self.context.limits, realtime=self.realtime, seed=self.context.seed)

    def _event(self, text: str) -> None:
        self.events.append((self._time_s() if self._t0 else 0.0, text))
