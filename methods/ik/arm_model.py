"""Kinematic model of the OpenMANIPULATOR-X on its TurtleBot3 base, built with Pinocchio."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from methods.errors import ConfigError, IKError
from methods.robot_state import ARM_DOF, Pose2D

__all__ = [
    "ARM_JOINT_NAMES",
    "DEFAULT_LOWER",
    "DEFAULT_UPPER",
    "DEFAULT_VELOCITY_LIMIT",
    "EE_FRAME",
    "ArmModel",
    "RevoluteChain",
]

#: Names of the four arm joints in the URDF, in the order of the joint vector q.
ARM_JOINT_NAMES = ("joint1", "joint2", "joint3", "joint4")
#: Frame whose origin is the end effector (the rod attachment point).
EE_FRAME = "end_effector_link"
#: The paper's lower joint limits in [rad].
DEFAULT_LOWER = np.array([-0.9, -0.57, -0.3, -0.5]) * math.pi
#: The paper's upper joint limits in [rad].
DEFAULT_UPPER = np.array([0.9, 0.5, 0.44, 0.65]) * math.pi
#: The paper's joint-rate limit in [rad/s], the same for every joint.
DEFAULT_VELOCITY_LIMIT = np.full(ARM_DOF, 4.0)


_UNIT_AXES = {"JointModelRX": (1.0, 0.0, 0.0), "JointModelRY": (0.0, 1.0, 0.0), "JointModelRZ": (0.0, 0.0, 1.0)}


@dataclass(frozen=True)
class RevoluteChain:
    """A serial tree of revolute joints and its end-effector frame, in plain arrays.

    Attributes:
        parents: Parent joint index of each joint (0 = the root, base_footprint).
        placements: (4, 4) homogeneous placement of each joint in its parent's frame [m].
        axes: (3,) rotation axis of each joint in its own frame (unit).
        ee_parent: Index of the joint the end-effector frame is attached to.
        ee_placement: (4, 4) placement of the end-effector frame in that joint's frame [m].
    """

    parents: list[int]
    placements: list[np.ndarray]
    axes: list[np.ndarray]
    ee_parent: int
    ee_placement: np.ndarray


class ArmModel:
    """Forward kinematics and Jacobian of the 4-DOF arm, expressed in the base_footprint frame.

    The full URDF model (wheels, gripper fingers, arm) is reduced to the four arm joints;
    locked joints are held at their neutral value. The root frame of the model is the
    robot's ``base_footprint``, so every position is in the base frame.

    Attributes:
        lower: (4,) lower joint limits in [rad].
        upper: (4,) upper joint limits in [rad].
        velocity_limit: (4,) joint-rate limits in [rad/s].
    """

    def __init__(
        self,
        model: pin.Model,
        lower: np.ndarray | None = None,
        upper: np.ndarray | None = None,
        velocity_limit: np.ndarray | None = None,
    ) -> None:
        """Wrap a reduced Pinocchio model of the arm.

        Args:
            model: Pinocchio model with exactly the four arm joints and the frame ``EE_FRAME``.
            lower: (4,) lower joint limits in [rad]; the paper's when ``None``.
            upper: (4,) upper joint limits in [rad]; the paper's when ``None``.
            velocity_limit: (4,) or scalar joint-rate limit in [rad/s]; 4 rad/s when ``None``.

        Raises:
            IKError: The model does not have the four arm joints or the end-effector frame.
            ConfigError: A limit has the wrong shape, is not finite, or lower >= upper.
        """
        names = tuple(model.names[1:])
        if names != ARM_JOINT_NAMES or model.nq != ARM_DOF:
            raise IKError(f"arm model must have joints {ARM_JOINT_NAMES}, got {names}")
        if not model.existFrame(EE_FRAME):
            raise IKError(f"arm model has no frame {EE_FRAME!r}")
        self._model = model
        self._data = model.createData()
        self._ee_id = model.getFrameId(EE_FRAME)
        self.lower = _vector("lower", DEFAULT_LOWER if lower is None else lower)
        self.upper = _vector("upper", DEFAULT_UPPER if upper is None else upper)
        vel = np.asarray(DEFAULT_VELOCITY_LIMIT if velocity_limit is None else velocity_limit, float)
        self.velocity_limit = _vector("velocity_limit", np.full(ARM_DOF, float(vel)) if vel.ndim == 0 else vel)
        if np.any(self.lower >= self.upper):
            raise ConfigError("lower", f"must be < upper element-wise, got {self.lower} vs {self.upper}")
        if np.any(self.velocity_limit <= 0.0):
            raise ConfigError("velocity_limit", f"must be > 0, got {self.velocity_limit}")
        for arr in (self.lower, self.upper, self.velocity_limit):
            arr.setflags(write=False)

    @classmethod
    def from_urdf(
        cls,
        path: str | Path,
        lower: np.ndarray | None = None,
        upper: np.ndarray | None = None,
        velocity_limit: np.ndarray | None = None,
    ) -> ArmModel:
        """Load the robot URDF and reduce it to the four arm joints.

        Args:
            path: URDF file of the mobile manipulator (root link ``base_footprint``).
            lower: (4,) lower joint limits in [rad]; the paper's when ``None``.
            upper: (4,) upper joint limits in [rad]; the paper's when ``None``.
            velocity_limit: (4,) or scalar joint-rate limit in [rad/s]; 4 rad/s when ``None``.

        Raises:
            ConfigError: The file does not exist, or a limit is invalid.
            IKError: The URDF lacks an arm joint or the end-effector frame.
        """
        path = Path(path)
        if not path.is_file():
            raise ConfigError("urdf_path", f"no such file: {path}")
        full = pin.buildModelFromUrdf(str(path))
        missing = [n for n in ARM_JOINT_NAMES if not full.existJointName(n)]
        if missing:
            raise IKError(f"URDF {path} lacks arm joints {missing}")
        lock = [full.getJointId(n) for n in full.names[1:] if n not in ARM_JOINT_NAMES]
        reduced = pin.buildReducedModel(full, lock, pin.neutral(full))
        return cls(reduced, lower=lower, upper=upper, velocity_limit=velocity_limit)

    @property
    def model(self) -> pin.Model:
        """The reduced Pinocchio model (read-only use)."""
        return self._model

    def fk(self, q: np.ndarray) -> np.ndarray:
        """End-effector position in the base_footprint frame in [m].

        Args:
            q: (4,) joint angles in [rad].

        Returns:
            (3,) position, a fresh array.
        """
        pin.forwardKinematics(self._model, self._data, q)
        return pin.updateFramePlacement(self._model, self._data, self._ee_id).translation.copy()

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        """Translational Jacobian of the end effector, world-aligned at the ee, in [m/rad].

        Args:
            q: (4,) joint angles in [rad].

        Returns:
            (3, 4) d fk / d q.
        """
        return self.fk_jacobian(q)[1]

    def fk_jacobian(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """End-effector position [m] and translational Jacobian [m/rad] from one kinematics pass.

        Args:
            q: (4,) joint angles in [rad].

        Returns:
            ((3,) position in the base frame, (3, 4) Jacobian), fresh arrays.
        """
        jac = pin.computeFrameJacobian(self._model, self._data, q, self._ee_id, pin.LOCAL_WORLD_ALIGNED)
        pos = pin.updateFramePlacement(self._model, self._data, self._ee_id).translation.copy()
        return pos, jac[:3].copy()

    def ee_world(self, pose: Pose2D, q: np.ndarray) -> np.ndarray:
        """End-effector position in the world frame in [m] for a base at ``pose``.

        Args:
            pose: Base (base_footprint) pose in the world plane.
            q: (4,) joint angles in [rad].

        Returns:
            (3,) position in the world frame.
        """
        return pose.to_world(self.fk(q))

    def revolute_chain(self) -> RevoluteChain:
        """The model's kinematic tree as plain arrays, for the compiled SQP loop (`ProxsuiteSQP`).

        Raises:
            IKError: A joint is not revolute (only RX, RY, RZ and unaligned revolute joints are).
        """
        model = self._model
        axes = []
        for i in range(1, model.njoints):
            joint = model.joints[i]
            kind = joint.shortname()
            if kind in _UNIT_AXES:
                axes.append(np.array(_UNIT_AXES[kind], dtype=float))
            elif kind == "JointModelRevoluteUnaligned":
                axes.append(np.array(joint.extract().axis, dtype=float))
            else:
                raise IKError(f"arm joint {model.names[i]!r} is {kind}; allowed: revolute joints")
        frame = model.frames[self._ee_id]
        return RevoluteChain(
            parents=[int(model.parents[i]) for i in range(1, model.njoints)],
            placements=[np.array(model.jointPlacements[i].homogeneous) for i in range(1, model.njoints)],
            axes=axes,
            ee_parent=int(frame.parentJoint),
            ee_placement=np.array(frame.placement.homogeneous),
        )

    @staticmethod
    def gripper_pitch(q: np.ndarray) -> float:
        """Gripper pitch q2 + q3 + q4 in [rad]; zero when the gripper is horizontal."""
        return float(q[1] + q[2] + q[3])

    def within_limits(self, q: np.ndarray, tol_rad: float = 1e-9) -> bool:
        """Whether ``q`` lies inside [lower, upper] up to ``tol_rad`` in [rad]."""
        q = np.asarray(q, dtype=float)
        return bool(np.all(q >= self.lower - tol_rad) and np.all(q <= self.upper + tol_rad))


def _vector(key: str, value: np.ndarray) -> np.ndarray:
    arr = np.array(value, dtype=float).reshape(-1)
    if arr.shape != (ARM_DOF,):
        raise ConfigError(key, f"must have {ARM_DOF} elements, got shape {np.shape(value)}")
    if not np.all(np.isfinite(arr)):
        raise ConfigError(key, f"must be finite, got {arr}")
    return arr
