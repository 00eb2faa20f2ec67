"""The real robots (or their emulators) behind the harness's backend protocol, with the safety layer."""

from __future__ import annotations

import gc
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hardware.backend_metrics import step_signals, trial_metrics
from hardware.hardware_config import ROBOTS, HardwareConfig
from hardware.hardware_session import HardwareSession
from hardware.lifecycle import LifecycleState
from hardware.period_exchange import Verdict, verdict
from hardware.safety.safe_stop import HARD, SOFT
from hardware.start_move import move_arms_to_start
from hardware.trial_timing import TrialTiming
from methods.backend_protocol import BackendContext
from methods.errors import BackendError, HardwareFault
from methods.robot_state import Pose2D, RobotCommand, RobotState, StepResult

#: A wheel commanded faster than this is expected to turn its encoder [rad/s].
_MOVING_WHEEL_RADPS = 0.5
#: A joint whose goal is this far from its reading is expected to move [rad].
_MOVING_JOINT_RAD = 0.05


class HardwareBackend(HardwareSession):
    """Two TurtleBot3 Waffle Pi + OMX on their buses, driven once per control period.

    `reset` configures and activates the session (`HardwareSession`), sets each robot's odometry
    origin where the operator placed it and moves the arms slowly to the start joints (from
    outside their limits with ``hardware.recover_joints``); `step` limits the commands, writes
    them, waits for the period's deadline and reads the state; a fault ends in the stop its kind
    calls for and is returned as ``StepResult.failure``. ``hardware.speed_scale`` s runs the
    robots' time 1/s slower: each period lasts dt/s on the robots, base speeds are sent times s
    and read divided by s, the joints' profile is scaled, the harness sees trial time.

    Args:
        timing: ``sim=hardware`` settings.
        config: ``hardware`` settings.
        context: What the harness knows of the robots.
    """

    @classmethod
    def from_config(
        cls, sim_cfg: Mapping[str, Any], hardware_cfg: Mapping[str, Any], context: BackendContext
    ) -> HardwareBackend:
        """The backend of the ``sim=hardware`` and ``hardware`` groups, given as plain mappings.

        Args:
            sim_cfg: The ``sim`` group (``name: hardware``, pacing and safety thresholds).
            hardware_cfg: The ``hardware`` group (kind, ports, IDs, robots, faults).
            context: What the harness knows of the robots.
        """
        return cls(TrialTiming.from_config(sim_cfg), HardwareConfig.from_config(hardware_cfg, context.dt_s), context)

    def reset(self, poses: Sequence[Pose2D], joints: Sequence[np.ndarray]) -> StepResult:
        """Take the robots where the operator placed them (odometry origin) and move the arms to ``joints`` slowly."""
        if len(poses) != 2 or len(joints) != 2:
            raise BackendError(f"reset needs 2 poses and 2 joint vectors, got {len(poses)} and {len(joints)}")
        if self.lifecycle.state in (LifecycleState.ERROR, LifecycleState.FINALIZED):
            raise BackendError(f"hardware backend is {self.lifecycle.state.value}: {self.exit_reason or 'closed'}")
        targets = [np.asarray(q, dtype=float).reshape(4) for q in joints]
        try:
            if self.lifecycle.state is LifecycleState.UNCONFIGURED:
                if self.config.emulated:
                    self.rig = self._make_rig()
                    for name, pose in zip(ROBOTS, poses, strict=True):
                        self.rig.place(name, pose, self.config.initial_joints_rad)
                    self.rig.start()
                self.configure()
            if not self._gc_frozen:
                # one full collection now, torque still off and no watchdog armed, and what survives
                # it frozen out of later ones: a periodic collection then scans only what the trial
                # allocates (tens of ms otherwise: a missed deadline, or a reply timeout)
                gc.collect()
                gc.freeze()
                self._gc_frozen = True
            if self.lifecycle.state is LifecycleState.INACTIVE:
                self.activate()
            failure = self._move_arms(targets)
            for i in range(2):
                reading = self.readings[i]
                if reading is None:
                    raise HardwareFault(ROBOTS[i], "no reading after the arm move")
                self.odometry[i].reset(poses[i], reading.wheel_position_rad)
                self.limiters[i].reset(reading.joints_rad)
                self.budgets[i].consecutive = 0
            self.encoders.reset()
            if self.rig is not None:
                self.rig.start_trial()
            self._step = 0
            self._t0 = time.monotonic()
            self.deadline.start()
            self.states = self._build_states()
            if failure is not None:
                return self._fail(failure.reason, failure.kind)
            self._event("reset: odometry origins set, arms at the start joints")
            return StepResult(0.0, self.states, step_signals(self, 0.0, 0.0, 0, float("nan")))
        except HardwareFault as exc:
            return self._fail_at_setup(poses, targets, exc)
        except BaseException as exc:
            self._stop_on_exception(exc)
            raise

    def step(self, commands: Sequence[RobotCommand]) -> StepResult:
        """Limit, send, wait for the period, read; a fault returns a failure after the safe stop."""
        if self.lifecycle.state is LifecycleState.ERROR:
            raise BackendError(f"hardware backend stopped: {self.exit_reason}")
        self.lifecycle.require(LifecycleState.ACTIVE, "step")
        if len(commands) != 2:
            raise BackendError(f"step needs 2 commands, got {len(commands)}")
        try:
            return self._step_once(commands)
        except BaseException as exc:
            self._stop_on_exception(exc)
            raise

    def metrics(self) -> dict[str, float | int | str | None]:
        """Timing, communication, limiter, lifecycle and safe-stop figures of the trial so far."""
        return trial_metrics(self)

    def _step_once(self, commands: Sequence[RobotCommand]) -> StepResult:
        limited = [self.limiters[i].limit(commands[i]) for i in range(2)]
        clipped = [c.clipped for c in limited if c.clipped]
        if clipped:
            self.clipped_steps += 1
            for reasons in clipped:
                for reason in reasons:
                    self.clip_reasons[reason] = self.clip_reasons.get(reason, 0) + 1
        s = self.scale
        assert self.exchange is not None
        result = self.exchange.run([(c.v_mps * s, c.omega_radps * s, c.joints_rad) for c in limited])
        self.step_io.add(result.io_time_s)
        self._step += 1
        failure = verdict(result, self.budgets, ROBOTS)
        if failure is not None:
            return self._fail(failure.reason, failure.kind)
        for i, read in enumerate(result.reads):
            self.held[i] = not read.ok
            if read.ok:  # a fresh reading is used even when a write of this period failed
                self.readings[i] = read.reading
        if result.timing.trip is not None:
            return self._fail(result.timing.trip, SOFT)
        frozen = self._check_encoders(limited, [r.ok for r in result.reads])
        if frozen is not None:
            return self._fail(frozen, HARD)
        for i, reading in enumerate(self.readings):
            if reading is not None and result.reads[i].ok:
                self.odometry[i].update(reading.wheel_position_rad)
        self.states = self._build_states()
        signals = step_signals(self, result.io_time_s, result.timing.lateness_s, len(clipped), result.timing.period_s)
        return StepResult(self._time_s(), self.states, signals)

    def _check_encoders(self, limited: list, fresh: list[bool]) -> str | None:
        """Feed the frozen-encoder monitor with this period's fresh readings (held ones prove nothing)."""
        lim = self.context.limits
        half = 0.5 * lim.wheel_separation_m
        for i, reading in enumerate(self.readings):
            if reading is None or not fresh[i]:
                continue
            cmd = limited[i]
            wheel_cmd = (
                (cmd.v_mps - cmd.omega_radps * half) / lim.wheel_radius_m,
                (cmd.v_mps + cmd.omega_radps * half) / lim.wheel_radius_m,
            )
            for side, speed, value in zip(("left", "right"), wheel_cmd, reading.wheel_position_rad, strict=True):
                moving = abs(speed) * self.scale > _MOVING_WHEEL_RADPS
                reason = self.encoders.update(f"{ROBOTS[i]} {side} wheel", moving, value)
                if reason is not None:
                    return reason
            for k in range(4):
                expect = abs(float(cmd.joints_rad[k]) - float(reading.joints_rad[k])) > _MOVING_JOINT_RAD
                reason = self.encoders.update(f"{ROBOTS[i]} joint{k + 1}", expect, float(reading.joints_rad[k]))
                if reason is not None:
                    return reason
        return None

    def _move_arms(self, targets: list[np.ndarray]) -> Verdict | None:
        """Both arms to ``targets`` [rad] at the reset speed from where they rest (outside the limits: recovering)."""
        lim = self.context.limits
        targets = [np.clip(q, lim.joint_lower_rad, lim.joint_upper_rad) for q in targets]
        starts = []
        for i, reading in enumerate(self.readings):
            if reading is None:
                raise HardwareFault(ROBOTS[i], "no reading before the arm move")
            starts.append(reading.joints_rad.copy() if self.config.recover_joints else reading.joints_rad.clip(
                lim.joint_lower_rad, lim.joint_upper_rad))  # fmt: skip
        assert self.exchange is not None
        failure = move_arms_to_start(
            self.exchange, self.readings, self.budgets, ROBOTS, starts, targets,
            self.timing.reset_joint_speed_radps * self.dt_s, self.dt_s, self.timing.reset_timeout_s,
            self.timing.joint_tolerance_rad,
        )  # fmt: skip
        for io in self.ios:
            io.set_goal_bounds(lim.joint_lower_rad, lim.joint_upper_rad)
        return failure

    def _fail(self, reason: str, kind: str) -> StepResult:
        """Run the safe stop of ``kind`` for ``reason`` and return the failed reading."""
        self.detected_wall_s = time.monotonic()
        self.exit_reason = reason
        if self.watchdog is not None:
            self.watchdog.stop()
        report = self._run_safe_stop(reason, kind)
        if self.lifecycle.state is not LifecycleState.ERROR:
            self.lifecycle.transition("error")
        self._event(f"safe stop: {reason}; {report.summary()}")
        states = self.states or self._build_states()
        signals = step_signals(self, 0.0, 0.0, 0, float("nan"))
        return StepResult(self._time_s(), states, signals, f"{reason}; {report.summary()}")

    def _fail_at_setup(self, poses: Sequence[Pose2D], targets: list[np.ndarray], fault: HardwareFault) -> StepResult:
        """A device missing or faulty at start-up: hard stop of what answers, report the requested start."""
        self.detected_wall_s = time.monotonic()
        self.exit_reason = str(fault)
        if self.watchdog is not None:
            self.watchdog.stop()
        report = self._run_safe_stop(str(fault), HARD)
        if self.lifecycle.state is not LifecycleState.ERROR:
            self.lifecycle.transition("error")
        self._event(f"start-up failed: {fault}")
        arm = self.context.arm
        states = tuple(
            RobotState(pose, pose, q.copy(), arm.ee_world(pose, q)) for pose, q in zip(poses, targets, strict=True)
        )
        return StepResult(0.0, states, {}, f"start-up: {fault}; {report.summary()}")  # type: ignore[arg-type]

    def _build_states(self) -> tuple[RobotState, RobotState]:
        arm = self.context.arm
        states = []
        for i, name in enumerate(ROBOTS):
            reading = self.readings[i]
            pose = self.odometry[i].pose
            joints = reading.joints_rad.copy() if reading is not None else np.zeros(4)
            if reading is not None:
                v, omega = self.odometry[i].body_velocity(tuple(w / self.scale for w in reading.wheel_velocity_radps))
            else:
                v, omega = 0.0, 0.0
            true_pose = self.rig.true_pose(name) if self.rig is not None else pose
            states.append(RobotState(pose, true_pose, joints, arm.ee_world(pose, joints), v, omega))
        return states[0], states[1]
