"""The PyBullet backend (``sim=pybullet``): two physical mobile manipulators carrying the rod."""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from methods.backend_protocol import BackendContext
from methods.errors import BackendError, ConfigError
from methods.robot_state import Pose2D, RobotCommand, RobotState, StepResult
from sims.pybullet_config import PybulletConfig
from sims.pybullet_quiet_import import p
from sims.pybullet_robot import PybulletRobot, RobotMeasurement
from sims.pybullet_rod import PybulletRod
from sims.pybullet_wheel_odometry import PybulletWheelOdometry
from sims.pybullet_world import PybulletWorld

if TYPE_CHECKING:
    from sims.pybullet_recorder import PybulletRecorder

#: Names of the two robots, in the order of poses, commands and readings.
ROBOT_NAMES = ("robot1", "robot2")
#: File name of the rendered trial in the run directory.
RENDER_FILE = "trial.gif"
#: Height of the camera's target above the floor in [m].
CAMERA_TARGET_Z_M = 0.15


class PybulletBackend:
    """Two TurtleBot3 Waffle Pi + OMX in a PyBullet world, joined by the rod; one `step` per control period.

    Each `step` applies the commands and runs ``physics_rate_hz * dt_s`` physics steps: wheel
    servos (PI-like, torque-limited) on the speeds of the limited (v, omega), arm servos along
    the interpolated joint targets (torque- and rate-limited), the rod hinged to both grippers
    with its axial spring (`PybulletRod`). After them it reads the ground-truth base poses, the
    wheel odometry, joints, end effectors, the load length between the attachment points and
    the fixture forces, and checks for collisions with obstacles (every physics step) and
    between the robots (every control step); a collision ends the trial through
    `StepResult.failure`, which stays set.

    Signals of every reading: ``fixture_force_robot1_n``, ``fixture_force_robot2_n`` (magnitude of the
    force each fixture exerts on the rod, averaged over the control period's physics steps;
    at rest each carries half the rod's weight), ``rod_axial_force_n`` (the force along the rod,
    positive when the robots pull it apart, same average) and ``odometry_error_robot{1,2}_m``.
    The distance between the attachment points is the end effectors' (the harness's ``load_length_m``).

    Args:
        config: The backend's parameters.
        context: What the harness hands every backend.

    Raises:
        ConfigError: ``render`` without a run directory.
        BackendError: PyBullet could not start or the URDF lacks what the backend needs.
    """

    @classmethod
    def from_config(cls, sim_cfg: Mapping[str, Any], context: BackendContext) -> PybulletBackend:
        """The backend of the ``sim=pybullet`` group, given as a plain mapping.

        Raises:
            ConfigError: A key of the group is missing, unknown or out of range, or the physics
                rate does not divide the control period into whole physics steps.
        """
        return cls(PybulletConfig.from_mapping(sim_cfg, context.dt_s), context)

    def __init__(self, config: PybulletConfig, context: BackendContext) -> None:
        if config.render and context.run_dir is None:
            raise ConfigError("render", "needs the trial's run directory to write trial.gif (run_dir is None)")
        self.dt_s = float(context.dt_s)
        self.config = config
        self._context = context
        self._substeps = config.substeps(self.dt_s)
        self._world = PybulletWorld(
            config.physics_rate_hz, config.solver_iterations, config.gui, context.obstacles, config.gui or config.render
        )
        try:
            self._robots = tuple(
                PybulletRobot(self._world.client, context.urdf_path, context.limits, config, name)
                for name in ROBOT_NAMES
            )
        except Exception:
            self._world.close()
            raise
        lim = context.limits
        self._odometry = tuple(
            PybulletWheelOdometry(
                lim.wheel_radius_m,
                lim.wheel_separation_m,
                config.encoder_resolution_rad,
                config.odometry_noise_std,
                np.random.default_rng(seq),
            )
            for seq in np.random.SeedSequence(context.seed).spawn(len(ROBOT_NAMES))
        )
        self._rod: PybulletRod | None = None
        self._recorder: PybulletRecorder | None = None
        self._render_file: str | None = None
        self._closed = False
        self._steps = 0
        self._failure: str | None = None
        self._force_max = 0.0
        self._force_sq_sum = 0.0
        self._tension_abs_max = 0.0
        self._wall_s = 0.0
        self._last_forces = np.zeros((2, 3))
        self._last_tension = 0.0
        self._final_drift = 0.0
        self._last_shown = time.perf_counter()

    # ------------------------------------------------------------------ protocol

    def reset(self, poses: Sequence[Pose2D], joints: Sequence[np.ndarray]) -> StepResult:
        """Place both robots at rest with their arms at ``joints``, hinge the rod between their grippers.

        The first reading's ``failure`` is set when the end effectors are further from the
        rod's length than ``reset_length_tolerance_m`` (the rod would be torn into place).
        """
        self._check_open()
        if len(poses) != 2 or len(joints) != 2:
            raise BackendError(f"reset needs 2 poses and 2 joint vectors, got {len(poses)} and {len(joints)}")
        if self._rod is not None:
            self._rod.remove()
            self._rod = None
        for robot, odometry, pose, q in zip(self._robots, self._odometry, poses, joints, strict=True):
            robot.reset(pose, q)
            odometry.reset(pose, robot.wheel_angles())
        cfg = self.config
        self._rod = PybulletRod(
            self._world.client,
            self._robots,
            self._context.load_length_m,
            cfg.rod_mass_kg,
            cfg.rod_radius_m,
            cfg.fixture_height_m,
            cfg.rod_axial_stiffness_npm,
            cfg.rod_axial_damping_nspm,
        )
        self._steps = 0
        self._failure = None
        self._force_max = self._force_sq_sum = self._tension_abs_max = 0.0
        self._wall_s = 0.0
        self._last_forces = np.zeros((2, 3))
        self._last_tension = self._rod.tension()
        mismatch = self._rod.reset_mismatch_m
        if abs(mismatch) > cfg.reset_length_tolerance_m:
            self._failure = (
                f"rod: the end effectors are {self._context.load_length_m + mismatch:.3f} m apart at reset, "
                f"the rod is {self._context.load_length_m:.3f} m (tolerance {cfg.reset_length_tolerance_m:.3f} m)"
            )
        if cfg.render and self._recorder is None and self._context.run_dir is not None:
            from sims.pybullet_recorder import PybulletRecorder  # PIL: only when rendering

            self._recorder = PybulletRecorder(
                self._world.client,
                self._context.run_dir / RENDER_FILE,
                cfg.render_width_px,
                cfg.render_height_px,
                cfg.render_every * self.dt_s,
                cfg.render_playback_speed,
                cfg.camera_distance_m,
                cfg.camera_yaw_deg,
                cfg.camera_pitch_deg,
                self._context.desired_paths,
            )
        reading = self._reading()
        self._show(reading)
        return reading

    def step(self, commands: Sequence[RobotCommand]) -> StepResult:
        """Apply one command per robot and simulate one control period."""
        self._check_open()
        if self._rod is None:
            raise BackendError("step() called before reset()")
        if len(commands) != 2:
            raise BackendError(f"step needs 2 commands, got {len(commands)}")
        started = time.perf_counter()
        for robot, cmd in zip(self._robots, commands, strict=True):
            robot.command(cmd.v, cmd.omega, cmd.joints, self.dt_s)
        n = self._substeps
        sums = [0.0] * 6
        tension = 0.0
        check_obstacles = self._failure is None and bool(self._world.obstacle_bodies)
        robot1, robot2 = self._robots
        rod, world = self._rod, self._world
        for k in range(n):
            robot1.apply(k)
            robot2.apply(k)
            tension += rod.apply_spring()
            world.step()
            rod.add_fixture_forces(sums)
            if check_obstacles and self._failure is None:
                self._failure = self._obstacle_collision((self._steps + (k + 1) / n) * self.dt_s)
        if self._failure is None and self._world.touching(self._robots[0].body, self._robots[1].body):
            self._failure = f"collision: robot1 with robot2 at t={(self._steps + 1) * self.dt_s:.2f} s"
        forces = np.array(sums).reshape(2, 3)
        self._steps += 1
        self._last_forces = forces / n
        self._last_tension = tension / n
        measured = (robot1.measure(), robot2.measure())
        for m, odometry in zip(measured, self._odometry, strict=True):
            odometry.update(m.wheels, self.dt_s)
        reading = self._reading(measured)
        f1, f2 = reading.signals["fixture_force_robot1_n"], reading.signals["fixture_force_robot2_n"]
        self._force_max = max(self._force_max, f1, f2)
        self._force_sq_sum += f1 * f1 + f2 * f2
        self._tension_abs_max = max(self._tension_abs_max, abs(reading.signals["rod_axial_force_n"]))
        self._wall_s += time.perf_counter() - started
        self._show(reading)
        return reading

    def metrics(self) -> dict[str, float | int | str | None]:
        """Rod forces, odometry drift and speed of the trial so far.

        Returns:
            ``fixture_force_max_n`` and ``fixture_force_rms_n`` (over control steps and both fixtures),
            ``rod_axial_force_max_n`` (largest |axial force|), ``odometry_drift_m`` (final
            |odometry - truth|, the larger of the two robots), ``real_time_factor`` (simulated
            time / wall time spent in `step`), ``physics_rate_hz``, and ``render_file`` when rendering.
        """
        drift = self._final_drift if self._closed else self._drift()
        out: dict[str, float | int | str | None] = {
            "fixture_force_max_n": self._force_max,
            "fixture_force_rms_n": math.sqrt(self._force_sq_sum / (2 * self._steps)) if self._steps else 0.0,
            "rod_axial_force_max_n": self._tension_abs_max,
            "odometry_drift_m": drift,
            "real_time_factor": self._steps * self.dt_s / self._wall_s if self._wall_s > 0 else None,
            "physics_rate_hz": self.config.physics_rate_hz,
        }
        if self._render_file is not None or self._recorder is not None:
            out["render_file"] = self._render_file or str(self._recorder.path)  # type: ignore[union-attr]
        return out

    def close(self) -> None:
        """Finish the GIF (if rendering) and disconnect PyBullet; safe to call twice."""
        if self._closed:
            return
        self._final_drift = self._drift()
        self._closed = True
        try:
            if self._recorder is not None:
                path = self._recorder.close()
                self._render_file = str(path) if path is not None else None
                self._recorder = None
        finally:
            self._world.close()

    def __enter__(self) -> PybulletBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ internals

    @property
    def world(self) -> PybulletWorld:
        """The PyBullet world (client id, floor, obstacles), for inspection and tests."""
        return self._world

    @property
    def robots(self) -> tuple[PybulletRobot, ...]:
        """The two simulated robots, robot1 first."""
        return self._robots

    @property
    def rod(self) -> PybulletRod | None:
        """The rod, once `reset` has placed it."""
        return self._rod

    def _check_open(self) -> None:
        if self._closed:
            raise BackendError("the PyBullet backend is closed")

    def _reading(self, measured: Sequence[RobotMeasurement] | None = None) -> StepResult:
        """The reading of the robots as they are (``measured``: what `PybulletRobot.measure` read of them now)."""
        if measured is None:
            measured = [robot.measure() for robot in self._robots]
        truth_source = self.config.pose_source == "truth"
        states = []
        errors = []
        for m, odometry in zip(measured, self._odometry, strict=True):
            truth = m.pose
            if truth_source:
                pose, v, omega = truth, m.v, m.omega
            else:
                pose, (v, omega) = odometry.pose, odometry.velocity
            errors.append(math.hypot(odometry.pose.x - truth.x, odometry.pose.y - truth.y))
            states.append(RobotState(pose=pose, pose_true=truth, joints=m.joints, ee_position=m.ee, v=v, omega=omega))
        f1, f2 = self._last_forces
        signals = {  # |f| as np.linalg.norm computes it (sqrt of the dot), without its dispatch
            "fixture_force_robot1_n": math.sqrt(float(f1.dot(f1))),
            "fixture_force_robot2_n": math.sqrt(float(f2.dot(f2))),
            "rod_axial_force_n": float(self._last_tension),
            "odometry_error_robot1_m": errors[0],
            "odometry_error_robot2_m": errors[1],
        }
        return StepResult(
            time_s=self._steps * self.dt_s, robots=(states[0], states[1]), signals=signals, failure=self._failure
        )

    def _drift(self) -> float:
        if self._rod is None:
            return 0.0
        return max(
            math.hypot(o.pose.x - t.x, o.pose.y - t.y)
            for o, t in ((o, r.true_pose()) for o, r in zip(self._odometry, self._robots, strict=True))
        )

    def _obstacle_collision(self, time_s: float) -> str | None:
        for contact in self._world.obstacle_contacts():
            robot = next((r for r in self._robots if r.body == contact.body), None)
            if robot is not None:
                what = f"{robot.name} {robot.link_names.get(contact.link, contact.link)}"
            elif self._rod is not None and contact.body == self._rod.body:
                what = "rod"
            else:
                continue
            return f"collision: {what} with obstacle '{contact.obstacle}' at t={time_s:.2f} s"
        return None

    def _show(self, reading: StepResult) -> None:
        """Render a GIF frame when one is due, and follow the formation in the viewer."""
        cfg = self.config
        if self._recorder is None and not cfg.gui:
            return
        bases = [s.pose_true for s in reading.robots]
        target = np.array([0.5 * (bases[0].x + bases[1].x), 0.5 * (bases[0].y + bases[1].y), CAMERA_TARGET_Z_M])
        if self._recorder is not None and self._steps % cfg.render_every == 0:
            s = reading.signals
            caption = (
                f"t = {reading.time_s:6.2f} s   l = {1000 * _ee_distance(reading):6.1f} mm\n"
                f"fixture force: robot1 {s['fixture_force_robot1_n']:4.2f} N, "
                f"robot2 {s['fixture_force_robot2_n']:4.2f} N"
            )
            if reading.failure:
                caption += "   " + reading.failure
            self._recorder.capture(target, caption, np.array([r.ee_position for r in reading.robots]))
        if cfg.gui:
            p.resetDebugVisualizerCamera(
                cfg.camera_distance_m,
                cfg.camera_yaw_deg,
                cfg.camera_pitch_deg,
                target.tolist(),
                physicsClientId=self._world.client,
            )
            # The viewer plays in real time.
            time.sleep(max(0.0, self.dt_s - (time.perf_counter() - self._last_shown)))
            self._last_shown = time.perf_counter()


def _ee_distance(reading: StepResult) -> float:
    """Distance [m] between the two end effectors of a reading."""
    return float(np.linalg.norm(reading.robots[1].ee_position - reading.robots[0].ee_position))
