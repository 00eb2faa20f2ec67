"""One trial of collaborative rod transport: plan, then the control loop of the paper's Algorithms 1 and 2."""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from bench.conditioned_backend import rod_stiffness_npm
from bench.deferred_interrupt import deferred_interrupt
from bench.metrics import compute_metrics
from bench.step_record import RobotStepRecord, StepRecord
from bench.trial_builder import TrialParts, parse_config
from bench.trial_sink import TrialSink
from methods.backend_protocol import Backend, BackendContext, RobotLimits
from methods.control.trial_controller import ControllerStep, Observation, TrialController
from methods.errors import HarnessError, PlanningError
from methods.planning.desired_curves import desired_trajectories
from methods.planning.planned_trajectories import PlannedTrajectories
from methods.robot_state import Pose2D, RobotCommand, StepResult
from sims.assets import urdf_path

#: Segments searched behind and ahead of a robot's last projection when finding its desired point.
PROJECTION_WINDOW = (3, 6)


#: The ``failure`` of a trial ended by Ctrl-C.
INTERRUPTED = "interrupted (Ctrl-C)"


@dataclass
class TrialOutcome:
    """What a trial leaves: its metrics and its step records.

    Attributes:
        metrics: Flat metrics (``reached_goal``, ``failure``, ``load_length_error_max_m``, ...).
        records: One `StepRecord` per control step, step 0 being the state after reset.
        interrupt_pending: A Ctrl-C came while the outputs were being completed; the caller
            raises it once they are written (`bench.run_trial.run_in_directory` does).
    """

    metrics: dict[str, Any]
    records: list[StepRecord] = field(default_factory=list)
    interrupt_pending: bool = False

    @property
    def interrupted(self) -> bool:
        """Whether Ctrl-C ended the trial (its outputs are complete up to that step)."""
        return self.metrics.get("failure") == INTERRUPTED


class Trial:
    """A configured trial, its config checked and its parts built before anything runs.

    Args:
        cfg: The composed config as a plain mapping (``OmegaConf.to_container(cfg, resolve=True)``).
        run_dir: Where the backend may write (renders, device logs); None for none.

    Raises:
        ConfigError: A value is out of range; its key is dotted from the config's root.
    """

    def __init__(self, cfg: Mapping[str, Any], run_dir: Path | None = None) -> None:
        self.cfg = cfg
        self.run_dir = run_dir
        self.config = parse_config(cfg)
        self.parts = TrialParts.build(self.config)
        self.settings = self.config.trial
        self.limits: RobotLimits = self.config.limits
        self.arm = self.parts.arm
        self.reach = self.parts.reach
        self.reach_radius_m = self.parts.reach_radius_m
        self.load_length_m = self.config.load_length_m

    def run(self, sinks: Sequence[TrialSink] = (), progress: bool = False) -> TrialOutcome:
        """Plan, then step the control loop until both robots pass their last waypoint or time runs out."""
        wall_start = time.perf_counter()
        records: list[StepRecord] = []
        failure: str | None = None
        planned: PlannedTrajectories | None = None
        backend_metrics: dict[str, Any] = {}
        try:
            planned = self._plan()
        except PlanningError as exc:
            failure = f"planning: {exc}"
        except KeyboardInterrupt:
            failure = INTERRUPTED
        if planned is not None:
            for sink in sinks:
                sink.start(self.cfg, planned)
            try:
                failure, backend_metrics = self._control_loop(planned, records, sinks, progress)
            except HarnessError as exc:
                # the arms cannot take up the rod, a backend cannot start: a result with its reason,
                # and the steps recorded so far are kept
                failure = f"{type(exc).__name__}: {exc}"
            finally:
                if failure is not None:
                    _event(sinks, records, "error", f"trial failed: {failure}")
        with deferred_interrupt() as held:  # a Ctrl-C now waits until the record is complete
            outcome = self._finish(records, failure, planned, backend_metrics, wall_start, sinks)
        outcome.interrupt_pending = held.received
        return outcome

    def _finish(
        self,
        records: list[StepRecord],
        failure: str | None,
        planned: PlannedTrajectories | None,
        backend_metrics: dict[str, Any],
        wall_start: float,
        sinks: Sequence[TrialSink],
    ) -> TrialOutcome:
        """The trial's metrics from its records, handed to the sinks."""
        metrics = compute_metrics(
            records,
            load_length_m=self.load_length_m,
            dt_s=self.settings.dt_s,
            failure=failure,
            wall_time_s=time.perf_counter() - wall_start,
            leader_slot=self.settings.leader_slot,
            rod_stiffness_npm=rod_stiffness_npm(*self.config.sim, self.config.conditions, self.settings.seed),
        )
        metrics |= {"reach_radius_rho_d_m": self.reach_radius_m, "arm_reach_rho_l_m": self.reach.radius_m}
        if planned is not None:
            metrics |= dict(planned.metrics)
        metrics |= backend_metrics
        for sink in sinks:
            sink.finish(metrics)
        return TrialOutcome(metrics=metrics, records=records)

    # -- planning -----------------------------------------------------------------------------
    def _plan(self) -> PlannedTrajectories:
        from methods.planning import build_trajectories

        return build_trajectories(self.config.scenario, self.config.planner, self.settings.seed)

    def base_targets(self, planned: PlannedTrajectories, trajectories: Sequence[Any]) -> np.ndarray:
        """Base targets (2, n_d, 2) [m]: each end-effector waypoint moved back by the arm's nominal offset.

        The arm reaches best a disc centred ``reach.center_base_xy`` ahead of the base, so the base
        aims at the point from which that disc's centre lies on the waypoint, along the path tangent.
        ``trajectories`` are the two T_a (`desired_trajectories`).
        """
        cx, cy = self.reach.center_base_xy
        out = np.empty((2, planned.n_waypoints, 2))
        for a in range(2):
            xy = planned.targets_xy(a)
            tangent = trajectories[a].tangents()[:, :2]
            normal = np.stack([-tangent[:, 1], tangent[:, 0]], axis=1)
            out[a] = xy - cx * tangent - cy * normal
        return out

    def base_start_poses(self, base_targets: np.ndarray) -> tuple[Pose2D, Pose2D]:
        """Each base at its first target, heading along its first target segment."""
        poses = []
        for a in range(2):
            d = base_targets[a, 1] - base_targets[a, 0]
            poses.append(Pose2D(float(base_targets[a, 0, 0]), float(base_targets[a, 0, 1]), math.atan2(d[1], d[0])))
        return poses[0], poses[1]

    # -- the loop -----------------------------------------------------------------------------
    def _control_loop(
        self, planned: PlannedTrajectories, records: list[StepRecord], sinks: Sequence[TrialSink], progress: bool
    ) -> tuple[str | None, dict[str, Any]]:
        dt = self.settings.dt_s
        curves = desired_trajectories(planned, self.settings.reference)  # T_a: polyline or exact curves
        targets = self.base_targets(planned, curves)
        poses = self.base_start_poses(targets)
        context = BackendContext(
            dt_s=dt, seed=self.settings.seed, arm=self.arm, urdf_path=urdf_path(), limits=self.limits,
            load_length_m=self.load_length_m, obstacles=planned.obstacles, run_dir=self.run_dir,
            desired_paths=_drawn_paths(planned),
        )
        controller = self.parts.controller(planned.waypoints, curves, targets)
        recorder = _StepRecorder(curves, self.load_length_m)  # the same curves: no answer depends on an earlier one
        n_max = int(math.ceil(self.settings.max_duration_s / dt))
        backend: Backend | None = None
        try:
            joints0 = controller.start(poses)
            backend = self.parts.backend(context)
            failure, backend_metrics = self._steps(backend, controller, recorder, poses, joints0, n_max, records, sinks,
                                                   progress)
        except KeyboardInterrupt:
            # Ctrl-C is a result too: the backend's exit has made its safe stop (on hardware: zero
            # velocity, torque off), and the steps so far, its report and the metrics are kept
            failure = INTERRUPTED
            backend_metrics = _metrics_after_interrupt(backend) if backend is not None else {}
        if failure is None and not controller.done:
            failure = "stopped before the goal"
        return failure, backend_metrics | controller.metrics()

    def _steps(
        self,
        backend: Backend,
        controller: TrialController,
        recorder: _StepRecorder,
        poses: tuple[Pose2D, Pose2D],
        joints0: list[np.ndarray],
        n_max: int,
        records: list[StepRecord],
        sinks: Sequence[TrialSink],
        progress: bool,
    ) -> tuple[str | None, dict[str, Any]]:
        """Reset the backend and step it until the goal, a failure or ``n_max`` steps; close it."""
        failure: str | None = None
        latency = self.parts.delay_compensation()
        with backend:
            reading = backend.reset(poses, joints0)
            latency.reset([RobotCommand.stop(q) for q in joints0])
            records.append(recorder.record(0, reading, None, controller.step(reading.time_s)))
            _emit(sinks, records[-1])
            observed = Observation.of(reading)
            controller.observe(observed, first=True)
            delayed = latency.steps > 0  # without latency the controller is handed what it observed
            for k in range(1, n_max + 1):
                if reading.failure:
                    failure = reading.failure
                    break
                if controller.done:
                    break
                t0 = time.perf_counter()
                commands = controller.commands(latency.observation(reading) if delayed else observed)
                latency.sent(commands)
                control_time = time.perf_counter() - t0
                for event in controller.take_events():
                    _event(sinks, None, event.level, event.message, event.time_s)
                reading = backend.step(commands)
                record = recorder.record(k, reading, commands, controller.step(reading.time_s), control_time)
                records.append(record)
                if sinks:
                    _emit(sinks, record)
                observed = Observation.of(reading)
                controller.observe(observed)
                failure = _check_abort(self, record) or controller.failure
                if failure:
                    break
                if progress and k % 250 == 0:
                    _progress_line(k, reading.time_s, controller.progress_fraction)
            else:
                if not controller.done:
                    failure = f"time limit: {self.settings.max_duration_s:g} s reached before the goal"
            if failure is None and reading.failure:
                failure = reading.failure
        backend_metrics = backend.metrics()  # after close: a hardware backend's final stop is in it
        for time_s, level, text in getattr(backend, "drain_events", list)():  # its lifecycle -> /events
            _event(sinks, records, level, text, time_s)
        return failure, backend_metrics


def _metrics_after_interrupt(backend: Backend) -> dict[str, Any]:
    """The backend's metrics after Ctrl-C (its safe-stop report on hardware), or none if it cannot say."""
    try:
        return dict(backend.metrics())
    except Exception:  # noqa: BLE001 - an interrupted backend may be half torn down; keep the rest
        return {}


class _StepRecorder:
    """Turns each reading into a `StepRecord`: tracking error is the distance of each end effector to its T_a."""

    def __init__(self, curves: Sequence[Any], load_length_m: float) -> None:
        self.curves = list(curves)
        self.segments = [0, 0]
        self.load_length_m = load_length_m

    def record(
        self, k: int, reading: StepResult, commands: Sequence[RobotCommand] | None, step: ControllerStep,
        control_time: float = float("nan"),
    ) -> StepRecord:
        """Step ``k``'s record from the backend's reading and what the controller decided."""
        state0, state1 = reading.robots
        cmd0, cmd1 = (None, None) if commands is None else commands
        robot0, robot1 = self._robot(0, state0, cmd0, step), self._robot(1, state1, cmd1, step)
        gap = robot0.ee - robot1.ee
        length = math.sqrt(float(gap.dot(gap)))  # np.linalg.norm's arithmetic, without its dispatch
        ik_leader, ik_follower = step.ik_time_s
        return StepRecord(
            k, reading.time_s, (robot0, robot1), length, length - self.load_length_m, ik_leader, ik_follower,
            control_time, dict(reading.signals),
        )

    def _robot(self, a: int, state: Any, cmd: RobotCommand | None, step: ControllerStep) -> RobotStepRecord:
        """Robot ``a``'s part of the record; its desired point is searched near its last one."""
        back, ahead = PROJECTION_WINDOW
        segment = self.segments[a]
        proj = self.curves[a].project(state.ee_position, segment - back, segment + ahead, 3)
        self.segments[a] = proj.segment
        targets, references = step.targets, step.references
        # RobotStepRecord's fields in order: positional arguments cost less than fourteen keywords
        return RobotStepRecord(
            state.pose, state.pose_true,
            cmd.v if cmd else 0.0, cmd.omega if cmd else 0.0,  # v_cmd, omega_cmd
            state.joints, step.joints_cmd[a], state.ee_position, proj.point,  # joints, joints_cmd, ee, ee_desired
            targets[a] if targets is not None else proj.segment + 1,  # target_index
            step.stopped[a], step.leader is not None and a == step.leader,  # stopped, is_leader
            None if references is None else references[a],  # ee_reference
            state.v, state.omega,  # v_measured, omega_measured
        )


def _drawn_paths(planned: PlannedTrajectories) -> np.ndarray:
    """Both desired end-effector paths for drawing: the exact curves every 2 cm, else the waypoints."""
    if planned.curves is None:
        return planned.waypoints
    return np.stack([planned.curves.dense(a, 0.02) for a in range(2)])


def _check_abort(trial: Trial, record: StepRecord) -> str | None:
    limit = trial.settings.abort_load_length_error_m
    if limit is not None and abs(record.load_length_error_m) > limit:
        return f"load length error {record.load_length_error_m * 1e3:+.1f} mm exceeds {limit * 1e3:.1f} mm"
    return None


def _emit(sinks: Sequence[TrialSink], record: StepRecord) -> None:
    for sink in sinks:
        sink.step(record)


def _event(sinks, records, level: str, message: str, time_s: float | None = None) -> None:
    if time_s is None:
        time_s = records[-1].time_s if records else 0.0
    for sink in sinks:
        sink.event(time_s, level, message)


def _progress_line(step: int, time_s: float, fraction: float) -> None:
    import sys

    print(f"  step {step:5d}  t = {time_s:6.1f} s  progress {fraction * 100:5.1f} %", file=sys.stderr, flush=True)


__all__ = ["Trial", "TrialOutcome"]
