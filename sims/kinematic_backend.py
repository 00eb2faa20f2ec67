"""The paper's ideal world: bases follow exact arcs, arms reach their targets within the joint-rate limit."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from methods.backend_protocol import BackendCapabilities, BackendContext
from methods.drive_model import DriveModel
from methods.errors import BackendError, ConfigError
from methods.robot_state import Pose2D, RobotCommand, RobotState, StepResult
from methods.unicycle import integrate_unicycle


@dataclass(frozen=True)
class KinematicSettings:
    """``sim=kinematic`` (values in ``conf/sim/kinematic.yaml``).

    Attributes:
        limit_acceleration: Also bound dv/dt and domega/dt by the robot's acceleration limits.
    """

    limit_acceleration: bool

    def __post_init__(self) -> None:
        if not isinstance(self.limit_acceleration, bool):
            raise ConfigError("limit_acceleration", f"must be true or false, got {self.limit_acceleration!r}")

    @property
    def capabilities(self) -> BackendCapabilities:
        """Exact poses; the drives ramp only with ``limit_acceleration``."""
        return BackendCapabilities(drives_ramp=self.limit_acceleration, poses_estimated=False)


class KinematicBackend:
    """Two mobile manipulators as pure kinematics, stepped once per control period.

    Commands are scaled to what the Waffle Pi's wheels can do (each rim at most
    ``max_linear_mps``, the curvature kept) and, if asked, bounded by its acceleration limits;
    each base then drives the exact circular arc of its (v, omega) for ``dt_s`` (straight line
    as omega -> 0). Each joint moves toward its target by at most
    ``velocity limit * dt_s`` and stays within its limits. Nothing slips: the pose the
    controllers see is the true pose.

    Args:
        context: What the harness knows of the robots (limits, arm model, period).
        limit_acceleration: Whether (v, omega) changes are also bounded by the acceleration limits.
    """

    def __init__(self, context: BackendContext, *, limit_acceleration: bool = False) -> None:
        if context.dt_s <= 0:
            raise ConfigError("dt_s", f"must be > 0, got {context.dt_s!r}")
        self.dt_s = context.dt_s
        self._context = context
        self._limit_acceleration = limit_acceleration
        self._drive = DriveModel.of(context.limits)
        self._poses: list[Pose2D] = []
        self._joints: list[np.ndarray] = []
        self._velocities: list[tuple[float, float]] = []
        #: Per joint: the largest step in one period [rad], the lower and upper limits [rad].
        self._joint_bounds: tuple[list[float], list[float], list[float]] | None = None
        self._time_s = 0.0

    def reset(self, poses: Sequence[Pose2D], joints: Sequence[np.ndarray]) -> StepResult:
        """Place both robots; joints are clamped to their limits."""
        if len(poses) != 2 or len(joints) != 2:
            raise BackendError(f"reset needs 2 poses and 2 joint vectors, got {len(poses)} and {len(joints)}")
        lim = self._context.limits
        self._poses = list(poses)
        self._joints = [np.clip(np.asarray(q, dtype=float), lim.joint_lower_rad, lim.joint_upper_rad) for q in joints]
        self._velocities = [(0.0, 0.0), (0.0, 0.0)]
        self._time_s = 0.0
        return self._reading()

    def step(self, commands: Sequence[RobotCommand]) -> StepResult:
        """Drive each base along its arc and move each arm for one period."""
        if not self._poses:
            raise BackendError("step() called before reset()")
        lim = self._context.limits
        for i, cmd in enumerate(commands):
            v, omega = self._drive.limit(cmd.v, cmd.omega)
            if self._limit_acceleration:
                v, omega = self._drive.ramp(self._velocities[i], (v, omega), self.dt_s)
            self._poses[i] = integrate_unicycle(self._poses[i], v, omega, self.dt_s)
            self._velocities[i] = (v, omega)
            if self._joint_bounds is None:
                steps = (lim.joint_velocity_radps * self.dt_s).tolist()
                self._joint_bounds = (steps, lim.joint_lower_rad.tolist(), lim.joint_upper_rad.tolist())
            # np.clip's arithmetic on the four joints as floats (min/max pick the same operand)
            steps, lower, upper = self._joint_bounds
            goal = np.asarray(cmd.joints, dtype=float).tolist()
            self._joints[i] = np.array([
                min(max(q + min(max(g - q, -m), m), lo), hi)
                for q, g, m, lo, hi in zip(self._joints[i].tolist(), goal, steps, lower, upper, strict=True)
            ])
        self._time_s += self.dt_s
        return self._reading()

    def metrics(self) -> dict[str, float | int | str | None]:
        """The ideal world adds no metrics of its own."""
        return {}

    def close(self) -> None:
        """Nothing to release."""

    def __enter__(self) -> KinematicBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _reading(self) -> StepResult:
        robots = tuple(
            RobotState(
                pose=pose,
                pose_true=pose,
                joints=q.copy(),
                ee_position=self._context.arm.ee_world(pose, q),
                v=vel[0],
                omega=vel[1],
            )
            for pose, q, vel in zip(self._poses, self._joints, self._velocities, strict=True)
        )
        return StepResult(time_s=self._time_s, robots=(robots[0], robots[1]))
