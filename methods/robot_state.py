"""Plain data shared by every layer: a planar base pose, a robot command, a measured robot state."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from methods.quick_init import quick_init

#: Number of arm joints of the OpenMANIPULATOR-X (the gripper is not commanded by the harness).
ARM_DOF = 4
_FLOAT64 = np.dtype(np.float64)


@quick_init
@dataclass(frozen=True, slots=True)
class Pose2D:
    """Pose of a mobile base (its ``base_footprint`` frame) in the world plane.

    Attributes:
        x: Position along world X in [m].
        y: Position along world Y in [m].
        theta: Heading in [rad], counter-clockwise from world X, wrapped to (-pi, pi].
    """

    x: float
    y: float
    theta: float

    @property
    def xy(self) -> np.ndarray:
        """Position as a (2,) array in [m]."""
        return np.array([self.x, self.y])

    def to_world(self, p_base: np.ndarray) -> np.ndarray:
        """Map a point from the base frame to the world frame (z passes through) in [m]."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        # one float point: the same arithmetic on floats, without NumPy's per-call cost
        p = p_base if type(p_base) is np.ndarray and p_base.dtype is _FLOAT64 else np.asarray(p_base, dtype=float)
        if p.shape == (3,):
            px, py, pz = p.tolist()
            return np.array([self.x + c * px - s * py, self.y + s * px + c * py, pz])
        out = p.copy()
        out[..., 0] = self.x + c * p[..., 0] - s * p[..., 1]
        out[..., 1] = self.y + s * p[..., 0] + c * p[..., 1]
        return out

    def to_base(self, p_world: np.ndarray) -> np.ndarray:
        """Map a point from the world frame to the base frame (z passes through) in [m]."""
        c, s = math.cos(self.theta), math.sin(self.theta)
        p = p_world if type(p_world) is np.ndarray and p_world.dtype is _FLOAT64 else np.asarray(p_world, dtype=float)
        if p.shape == (3,):
            px, py, pz = p.tolist()
            dx, dy = px - self.x, py - self.y
            return np.array([c * dx + s * dy, -s * dx + c * dy, pz])
        out = p.copy()
        dx, dy = p[..., 0] - self.x, p[..., 1] - self.y
        out[..., 0] = c * dx + s * dy
        out[..., 1] = -s * dx + c * dy
        return out


def wrap_angle(angle: float) -> float:
    """Wrap an angle in [rad] to (-pi, pi]."""
    wrapped = math.remainder(angle, 2.0 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped


@quick_init
@dataclass(frozen=True, slots=True)
class RobotCommand:
    """What the harness asks of one mobile manipulator for one control period.

    Attributes:
        v: Base linear velocity in [m/s].
        omega: Base angular velocity in [rad/s].
        joints: (4,) arm joint targets in [rad], reached within the period by a backend
            that respects the joint-rate limit.
    """

    v: float
    omega: float
    joints: np.ndarray = field(default_factory=lambda: np.zeros(ARM_DOF))

    @staticmethod
    def stop(joints: np.ndarray) -> RobotCommand:
        """Zero base velocity, arm held at ``joints``."""
        return RobotCommand(0.0, 0.0, np.asarray(joints, dtype=float).copy())


@quick_init
@dataclass(frozen=True, slots=True)
class RobotState:
    """What a backend measured of one mobile manipulator.

    Attributes:
        pose: Base pose the controllers use (ground truth, or an odometry estimate) in [m, m, rad].
        pose_true: Ground-truth base pose where the backend knows it, else equal to ``pose``.
        joints: (4,) measured arm joint angles in [rad].
        ee_position: (3,) measured end-effector (rod attachment) position in the world in [m].
        v: Measured base linear velocity in [m/s].
        omega: Measured base angular velocity in [rad/s].
    """

    pose: Pose2D
    pose_true: Pose2D
    joints: np.ndarray
    ee_position: np.ndarray
    v: float = 0.0
    omega: float = 0.0


@quick_init
@dataclass(frozen=True, slots=True)
class StepResult:
    """One backend reading after ``reset`` or ``step``.

    Attributes:
        time_s: Backend time since reset in [s].
        robots: The two robots' states, robot1 first.
        signals: Backend-specific scalar readings of this step (``"fixture_force_robot1_n"``,
            ``"bus_round_trip_s"``, ...), logged with the step.
        failure: ``None``, or why the backend cannot go on (collision, hardware fault);
            the harness then ends the trial as failed with this reason.
    """

    time_s: float
    robots: tuple[RobotState, RobotState]
    signals: dict[str, float] = field(default_factory=dict)
    failure: str | None = None
