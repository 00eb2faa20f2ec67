"""One TurtleBot3 Waffle Pi + OpenMANIPULATOR-X in PyBullet: differential-drive wheels and a servoed arm."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from methods.backend_protocol import RobotLimits
from methods.errors import BackendError
from methods.ik.arm_model import ARM_JOINT_NAMES, EE_FRAME
from methods.robot_state import Pose2D, wrap_angle
from sims.pybullet_config import PybulletConfig
from sims.pybullet_drive_limiter import PybulletDriveLimiter
from sims.pybullet_quiet_import import p

#: URDF joint names of the left and right wheels.
WHEEL_JOINT_NAMES = ("wheel_left_joint", "wheel_right_joint")
#: URDF links whose name contains this are the ball casters.
CASTER_LINK_MARK = "caster"
#: URDF joints whose name starts with this are the gripper fingers (held, not commanded).
GRIPPER_JOINT_PREFIX = "gripper"
#: Largest lead of a wheel's integrated reference over its measured angle in [rad] (anti-windup).
WHEEL_WINDUP_WINDOW_RAD = 0.2


class PybulletRobot:
    """A mobile manipulator loaded from the project's URDF, commanded once per control step.

    Loading uses the URDF's inertias (``URDF_USE_INERTIA_FROM_FILE``; PyBullet would otherwise
    recompute them from the collision shapes) and true cylinders for the wheels
    (``URDF_USE_IMPLICIT_CYLINDER``; the default convex-hull cylinder rolls on its facets and
    rolls about 2 % too far per revolution). Wheels get ``wheel_friction``, casters
    ``caster_friction`` (a ball caster barely resists sliding).

    Wheels are velocity-controlled with the wheel torque limit; (v, omega) passes through
    `PybulletDriveLimiter` every physics step. The wheel servo has integral action like the
    XM430's PI velocity loop (PyBullet's plain ``VELOCITY_CONTROL`` lets a standing base creep
    under a steady rod force): it is PyBullet's position servo following the integral of the
    wheel-speed reference, with velocity feed-forward. Arm joints run in position control with the arm
    torque limit and ``maxVelocity`` = the joint-rate limit: each control step the command is
    clipped to the joint limits and to what the rate limit allows in one period, and the
    reference moves linearly (with matching velocity feed-forward) from the previous target to
    the new one over the period's physics steps, like a servo's profile generator.

    Args:
        client: PyBullet client id.
        urdf_path: Path of the project's URDF.
        limits: The robot's limits.
        config: The backend's parameters.
        name: Label of the robot (``"robot1"``).

    Raises:
        BackendError: The URDF lacks a joint or link the backend needs.
    """

    def __init__(self, client: int, urdf_path: Path, limits: RobotLimits, config: PybulletConfig, name: str) -> None:
        self.client = client
        self.name = name
        self._limits = limits
        self._config = config
        flags = p.URDF_USE_INERTIA_FROM_FILE | p.URDF_USE_IMPLICIT_CYLINDER
        self.body = p.loadURDF(str(urdf_path), [0.0, 0.0, 0.0], flags=flags, physicsClientId=client)
        joints: dict[str, int] = {}
        links: dict[str, int] = {}
        for j in range(p.getNumJoints(self.body, physicsClientId=client)):
            info = p.getJointInfo(self.body, j, physicsClientId=client)
            joints[info[1].decode()] = j
            links[info[12].decode()] = j
        missing = [n for n in (*WHEEL_JOINT_NAMES, *ARM_JOINT_NAMES) if n not in joints]
        missing += [] if EE_FRAME in links else [EE_FRAME]
        if missing:
            raise BackendError(f"{urdf_path.name} lacks {', '.join(missing)}")
        self.wheel_joints = [joints[n] for n in WHEEL_JOINT_NAMES]
        self.arm_joints = [joints[n] for n in ARM_JOINT_NAMES]
        self.gripper_joints = [j for n, j in joints.items() if n.startswith(GRIPPER_JOINT_PREFIX)]
        self.ee_link = links[EE_FRAME]
        self.link_names = {j: n for n, j in links.items()} | {-1: "base_footprint"}
        self.mass_kg = sum(
            p.getDynamicsInfo(self.body, j, physicsClientId=client)[0]
            for j in range(-1, p.getNumJoints(self.body, physicsClientId=client))
        )
        for j in self.wheel_joints:
            p.changeDynamics(self.body, j, lateralFriction=config.wheel_friction, physicsClientId=client)
        for n, j in links.items():
            if CASTER_LINK_MARK in n:
                p.changeDynamics(self.body, j, lateralFriction=config.caster_friction, physicsClientId=client)
        # The base's dynamics frame is its centre of mass; keep the inverse to recover base_footprint.
        info = p.getDynamicsInfo(self.body, -1, physicsClientId=client)
        self._com_in_base = (info[3], info[4])
        self._base_in_com = p.invertTransform(info[3], info[4])
        self.drive = PybulletDriveLimiter(limits, config.wheel_max_speed_radps)
        self._q_from = np.zeros(len(self.arm_joints))
        self._q_to = np.zeros(len(self.arm_joints))
        self._wheel_ref = [0.0, 0.0]
        self._dt_s = 1.0
        self._arm_plan: list[tuple[int, float, float, float, float]] = []
        self._arm_from: list[float] = []
        self._arm_move: list[float] = []
        self._arm_speed: list[float] = []
        self._clamp_due = True
        # the motors' constant arguments, built once (they are passed every physics step)
        self._wheel_gains = ([config.wheel_torque_nm] * 2, [config.wheel_position_gain] * 2, [1.0, 1.0])
        n_arm = len(self.arm_joints)
        self._arm_gains = (
            [config.arm_torque_nm] * n_arm, [config.arm_position_gain] * n_arm, [config.arm_velocity_gain] * n_arm
        )

    def scale_wheel_friction(self, factors: Sequence[float]) -> None:
        """Multiply the (left, right) wheels' friction by ``factors`` (a run-to-run spread, ``conditions``)."""
        for j, factor in zip(self.wheel_joints, factors, strict=True):
            mu = self._config.wheel_friction * float(factor)
            p.changeDynamics(self.body, j, lateralFriction=mu, physicsClientId=self.client)

    def reset(self, pose: Pose2D, joints: np.ndarray) -> np.ndarray:
        """Place the base at ``pose`` at rest on the floor, the arm at ``joints`` [rad]; return the clipped joints."""
        cid = self.client
        q = np.clip(np.asarray(joints, dtype=float), self._limits.joint_lower_rad, self._limits.joint_upper_rad)
        orn = p.getQuaternionFromEuler([0.0, 0.0, pose.theta])
        com_pos, com_orn = p.multiplyTransforms([pose.x, pose.y, 0.0], orn, *self._com_in_base)
        p.resetBasePositionAndOrientation(self.body, com_pos, com_orn, physicsClientId=cid)
        p.resetBaseVelocity(self.body, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], physicsClientId=cid)
        for j in self.wheel_joints + self.gripper_joints:
            p.resetJointState(self.body, j, 0.0, 0.0, physicsClientId=cid)
        for j, qj in zip(self.arm_joints, q, strict=True):
            p.resetJointState(self.body, j, float(qj), 0.0, physicsClientId=cid)
        for j in self.gripper_joints:
            p.setJointMotorControl2(
                self.body,
                j,
                p.POSITION_CONTROL,
                targetPosition=0.0,
                force=self._config.gripper_force_n,
                physicsClientId=cid,
            )
        self.drive.reset()
        self._clamp_due = True
        self._wheel_ref = [0.0, 0.0]
        self._q_from = q.copy()
        self._q_to = q.copy()
        self._plan_arm()
        self.apply(1.0, 1.0)
        return q

    def command(self, v: float, omega: float, joints: np.ndarray, dt_s: float) -> tuple[float, float, np.ndarray]:
        """Take one control step's command; return (v, omega) and joint targets as limited."""
        lim = self._limits
        v_c, w_c = self.drive.set_target(v, omega)
        target = np.asarray(joints, dtype=float)
        if target.shape != self._q_to.shape or not np.all(np.isfinite(target)):
            target = self._q_to.copy()
        target = np.clip(target, lim.joint_lower_rad, lim.joint_upper_rad)
        max_move = lim.joint_velocity_radps * dt_s
        self._q_from = self._q_to
        self._q_to = self._q_from + np.clip(target - self._q_from, -max_move, max_move)
        self._dt_s = dt_s
        self._plan_arm()
        return v_c, w_c, self._q_to.copy()

    def apply(self, fraction: float, physics_dt_s: float) -> None:
        """Set the motors for the physics step ending at ``fraction`` (0..1] of the control period."""
        # Runs every physics step: plain floats, no numpy temporaries.
        cid = self.client
        v, w = self.drive.advance(physics_dt_s)
        speeds = self.drive.wheel_speeds(v, w)
        # Velocity loop with integral action, as the XM430's velocity mode (PI): the wheel follows the
        # integral of its speed reference, kept within a window of the measured angle (anti-windup).
        states = p.getJointStates(self.body, self.wheel_joints, physicsClientId=cid)
        window = WHEEL_WINDUP_WINDOW_RAD
        ref = self._wheel_ref
        for i in (0, 1):
            measured = states[i][0]
            ref[i] = min(max(ref[i] + speeds[i] * physics_dt_s, measured - window), measured + window)
        forces, gains, velocity_gains = self._wheel_gains
        p.setJointMotorControlArray(
            self.body,
            self.wheel_joints,
            p.POSITION_CONTROL,
            targetPositions=ref,
            targetVelocities=speeds,
            forces=forces,
            positionGains=gains,
            velocityGains=velocity_gains,
            physicsClientId=cid,
        )
        if self._clamp_due:
            cfg = self._config
            # maxVelocity (the joint-rate limit) is only taken by the per-joint call, and PyBullet
            # keeps it for the motor: set it once, then one array call per physics step
            self._clamp_due = False
            for j, q0, dq, qd, vmax in self._arm_plan:
                p.setJointMotorControl2(self.body, j, p.POSITION_CONTROL, targetPosition=q0 + fraction * dq,
                                        targetVelocity=qd, force=cfg.arm_torque_nm, positionGain=cfg.arm_position_gain,
                                        velocityGain=cfg.arm_velocity_gain, maxVelocity=vmax, physicsClientId=cid)
            return
        forces, gains, velocity_gains = self._arm_gains
        p.setJointMotorControlArray(
            self.body,
            self.arm_joints,
            p.POSITION_CONTROL,
            targetPositions=[q0 + fraction * dq for q0, dq in zip(self._arm_from, self._arm_move, strict=True)],
            targetVelocities=self._arm_speed,
            forces=forces,
            positionGains=gains,
            velocityGains=velocity_gains,
            physicsClientId=cid,
        )

    def _plan_arm(self) -> None:
        """Per joint (index, start [rad], move [rad], speed [rad/s], rate limit [rad/s]) for this period."""
        delta = self._q_to - self._q_from
        self._arm_plan = [
            (j, float(q0), float(dq), float(dq / self._dt_s), float(vmax))
            for j, q0, dq, vmax in zip(
                self.arm_joints, self._q_from, delta, self._limits.joint_velocity_radps, strict=True
            )
        ]
        self._arm_from = [plan[1] for plan in self._arm_plan]
        self._arm_move = [plan[2] for plan in self._arm_plan]
        self._arm_speed = [plan[3] for plan in self._arm_plan]

    def true_pose(self) -> Pose2D:
        """Ground-truth pose of ``base_footprint`` projected on the floor."""
        pos, orn = self._base_frame()
        m = p.getMatrixFromQuaternion(orn)
        return Pose2D(float(pos[0]), float(pos[1]), wrap_angle(math.atan2(m[3], m[0])))

    def true_velocity(self) -> tuple[float, float]:
        """Ground-truth (v [m/s] along the heading, omega [rad/s] about Z) of ``base_footprint``."""
        cid = self.client
        lin, ang = p.getBaseVelocity(self.body, physicsClientId=cid)
        com, _ = p.getBasePositionAndOrientation(self.body, physicsClientId=cid)
        origin, orn = self._base_frame()
        # v_origin = lin + ang x (origin - com), on floats with np.cross's arithmetic (x and y suffice)
        r0, r1, r2 = origin[0] - com[0], origin[1] - com[1], origin[2] - com[2]
        a0, a1, a2 = ang
        vx = lin[0] + (a1 * r2 - a2 * r1)
        vy = lin[1] + (a2 * r0 - a0 * r2)
        m = p.getMatrixFromQuaternion(orn)
        return float(vx * m[0] + vy * m[3]), float(a2)

    def wheel_angles(self) -> np.ndarray:
        """(left, right) wheel joint angles in [rad]."""
        states = p.getJointStates(self.body, self.wheel_joints, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def joint_positions(self) -> np.ndarray:
        """(4,) measured arm joint angles in [rad]."""
        states = p.getJointStates(self.body, self.arm_joints, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def ee_frame(self) -> tuple[np.ndarray, tuple[float, float, float, float]]:
        """World position [m] and orientation (quaternion x, y, z, w) of the end-effector link frame."""
        state = p.getLinkState(self.body, self.ee_link, computeForwardKinematics=True, physicsClientId=self.client)
        return np.asarray(state[4], dtype=float), state[5]

    def _base_frame(self) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        com_pos, com_orn = p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        return p.multiplyTransforms(com_pos, com_orn, *self._base_in_com)
