"""The backend protocol: what the kinematic simulator, PyBullet and the real robots all offer.

`bench` drives a backend; `sims` and `hardware` implement it without importing each other.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np

from methods.planning.planned_trajectories import Obstacle
from methods.robot_state import Pose2D, RobotCommand, StepResult


@runtime_checkable
class Backend(Protocol):
    """Two mobile manipulators that take commands every control period and report their state.

    Lifecycle: ``reset`` once, ``step`` once per control period, ``close`` on every path
    (also after a failure or Ctrl-C). Backends are context managers that call ``close``.
    """

    #: Control period in [s]; ``step`` advances the world by exactly this much.
    dt_s: float

    def reset(self, poses: Sequence[Pose2D], joints: Sequence[np.ndarray]) -> StepResult:
        """Place both robots at ``poses`` with arms at ``joints`` [rad] and return the first reading."""
        ...

    def step(self, commands: Sequence[RobotCommand]) -> StepResult:
        """Apply one command per robot for one control period and return the new reading."""
        ...

    def metrics(self) -> dict[str, float | int | str | None]:
        """Backend-specific metrics of the trial so far (``fixture_force_max_n``, jitter, ...)."""
        ...

    def close(self) -> None:
        """Release the backend (stop robots safely, disconnect); safe to call twice."""
        ...

    def __enter__(self) -> Backend: ...

    def __exit__(self, *exc: object) -> None: ...


@dataclass(frozen=True)
class BackendCapabilities:
    """What a backend is, declared by its settings, so the controllers need not know its name.

    Attributes:
        drives_ramp: The bases reach a commanded (v, omega) at the robot's acceleration limits,
            not at once (physics, real drives; the kinematic world with ``limit_acceleration``).
        poses_estimated: The poses handed to the controllers are estimates (wheel odometry),
            not ground truth.
    """

    drives_ramp: bool
    poses_estimated: bool


@dataclass(frozen=True)
class DriveLimits:
    """The mobile base's limits and geometry (what `methods.drive_model.DriveModel` is made of).

    Attributes:
        max_linear_mps: Largest |v| (and rim speed of each wheel) in [m/s].
        max_angular_radps: Largest |omega| in [rad/s].
        max_linear_accel_mps2: Largest |dv/dt| in [m/s^2].
        max_angular_accel_radps2: Largest |domega/dt| in [rad/s^2].
        wheel_radius_m: Wheel radius in [m].
        wheel_separation_m: Distance between the wheels in [m].
    """

    max_linear_mps: float
    max_angular_radps: float
    max_linear_accel_mps2: float
    max_angular_accel_radps2: float
    wheel_radius_m: float
    wheel_separation_m: float


@dataclass(frozen=True)
class RobotLimits(DriveLimits):
    """Limits of one TurtleBot3 Waffle Pi + OMX that every backend enforces: the base's, then the arm's.

    Attributes:
        joint_lower_rad: (4,) lower joint limits in [rad].
        joint_upper_rad: (4,) upper joint limits in [rad].
        joint_velocity_radps: (4,) joint-rate limits in [rad/s].
    """

    joint_lower_rad: np.ndarray
    joint_upper_rad: np.ndarray
    joint_velocity_radps: np.ndarray


@dataclass(frozen=True)
class BackendContext:
    """What the harness hands a backend when it builds one.

    Attributes:
        dt_s: Control period in [s].
        seed: The trial's random seed (noise, faults).
        arm: The project's `methods.ik.arm_model.ArmModel` (forward kinematics of the one URDF).
        urdf_path: Path of the project's URDF.
        limits: The robots' limits.
        load_length_m: Length of the rod between the attachment points in [m].
        obstacles: The scenario's obstacles.
        run_dir: The trial's output directory (for renders, device logs), or None.
        desired_paths: (2, m, 3) robot1's and robot2's desired end-effector paths in [m], for
            drawing (a render), or None.
    """

    dt_s: float
    seed: int
    arm: Any
    urdf_path: Path
    limits: RobotLimits
    load_length_m: float
    obstacles: tuple[Obstacle, ...] = ()
    run_dir: Path | None = None
    desired_paths: Any = None
