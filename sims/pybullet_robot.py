"""One TurtleBot3 Waffle Pi + OpenMANIPULATOR-X in PyBullet: differential-drive wheels and a servoed arm."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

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


class RobotMeasurement(NamedTuple):
    """One robot's state after a control period, as `PybulletRobot.measure` reads it.

    Attributes:
        pose: Ground-truth pose of ``base_footprint`` on the floor in [m, m, rad].
        v: Ground-truth speed along the heading in [m/s].
        omega: Ground-truth turn rate about Z in [rad/s].
        wheels: (left, right) wheel angles in [rad].
        joints: (4,) arm joint angles in [rad].
        ee: (3,) world position of the end-effector link frame in [m].
    """

    pose: Pose2D
    v: float
    omega: float
    wheels: np.ndarray
    joints: np.ndarray
    ee: np.ndarray


class PybulletRobot:
    """A mobile manipulator loaded from the project's URDF, commanded once per control step.

    Loading uses the URDF's inertias (``URDF_USE_INERTIA_FROM_FILE``; PyBullet would otherwise
    recompute them from the collision shapes) and true cylinders for the wheels
    (``URDF_USE_IMPLICIT_CYLINDER``; the default convex-hull cylinder rolls on its facets and
    rolls about 2 % too far per revolution), without its visual shapes when nothing draws the
    world (no ``gui``, no ``render``). Wheels get ``wheel_friction``, casters ``caster_friction``
    (a ball caster barely resists sliding).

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
        if not (config.gui or config.render):
            flags |= p.URDF_IGNORE_VISUAL_SHAPES  # nothing draws them; the physics the same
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
        #: The wheels then the arm: every physics step sets these six motors in one call.
        self.motor_joints = self.wheel_joints + self.arm_joints
        n_arm = len(self.arm_joints)
        # the motors' constant arguments, built once (they are passed every physics step)
        self._motor_forces = [config.wheel_torque_nm] * 2 + [config.arm_torque_nm] * n_arm
        self._motor_position_gains = [config.wheel_position_gain] * 2 + [config.arm_position_gain] * n_arm
        self._motor_velocity_gains = [1.0, 1.0] + [config.arm_velocity_gain] * n_arm
        self._physics_dt_s = 1.0 / config.physics_rate_hz
        self._q_from = np.zeros(n_arm)
        self._q_to = np.zeros(n_arm)
        self._wheel_ref = (0.0, 0.0)
        # the period's motor arguments per physics step (`command` builds them, `apply` sends them)
        self._wheel_speeds: list[tuple[float, float]] = []
        self._targets: list[list[float]] = []
        self._velocities: list[list[float]] = []
        self._period_s = 0.0
        self._max_move = np.zeros(n_arm)
        self._fractions = np.zeros((0, 1))
        self._rows = np.zeros((0, 2 + n_arm))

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
        self._q_from = q.copy()
        self._q_to = q.copy()
        self._hold(q)
        return q

    def _hold(self, q: np.ndarray) -> None:
        """Hold the wheels still and the arm at ``q`` [rad]; give the arm motors their rate limit."""
        cid = self.client
        cfg = self._config
        self._wheel_ref = (0.0, 0.0)  # the wheels were just reset to angle 0
        p.setJointMotorControlArray(
            self.body,
            self.wheel_joints,
            p.POSITION_CONTROL,
            targetPositions=[0.0, 0.0],
            targetVelocities=[0.0, 0.0],
            forces=self._motor_forces[:2],
            positionGains=self._motor_position_gains[:2],
            velocityGains=self._motor_velocity_gains[:2],
            physicsClientId=cid,
        )
        # maxVelocity (the joint-rate limit) is only taken by the per-joint call, and PyBullet keeps it for
        # the motor (a later array call leaves it): set it here, then one array call per physics step
        for j, qj, vmax in zip(self.arm_joints, q.tolist(), self._limits.joint_velocity_radps.tolist(), strict=True):
            p.setJointMotorControl2(
                self.body,
                j,
                p.POSITION_CONTROL,
                targetPosition=qj + 0.0,  # -0.0 -> 0.0 as before
                targetVelocity=0.0,
                force=cfg.arm_torque_nm,
                positionGain=cfg.arm_position_gain,
                velocityGain=cfg.arm_velocity_gain,
                maxVelocity=vmax,
                physicsClientId=cid,
            )

    def command(self, v: float, omega: float, joints: np.ndarray, dt_s: float) -> tuple[float, float, np.ndarray]:
        """Take one control step's command; return (v, omega) and joint targets as limited.

        Plans the period's physics steps: the ramped wheel speeds and the arm's interpolated
        targets, so that `apply` only measures the wheels and sends the motors.
        """
        lim = self._limits
        v_c, w_c = self.drive.set_target(v, omega)
        target = np.asarray(joints, dtype=float)
        if target.shape != self._q_to.shape or not all(map(math.isfinite, target.tolist())):
            target = self._q_to.copy()
        # np.clip's values (its documented equivalent), without its dispatch
        target = np.minimum(np.maximum(target, lim.joint_lower_rad), lim.joint_upper_rad)
        if dt_s != self._period_s:
            self._period_s = dt_s
            self._max_move = lim.joint_velocity_radps * dt_s
            n = self._config.substeps(dt_s)
            self._fractions = (np.arange(1, n + 1) / n)[:, None]  # k / n, as Python's division rounds it
            self._rows = np.zeros((n, 2 + len(self.arm_joints)))
        q_from = self._q_from = self._q_to
        self._q_to = q_from + np.minimum(np.maximum(target - q_from, -self._max_move), self._max_move)
        delta = self._q_to - q_from
        arm_speed = (delta / dt_s).tolist()
        # the arm's reference moves linearly from the previous target to the new one over the period;
        # each row's first two (the wheels') are set by `apply`
        rows = self._rows
        rows[:, 2:] = q_from + self._fractions * delta
        self._targets = rows.tolist()
        ramp = self.drive.ramp_wheel_speeds(len(rows), self._physics_dt_s)
        held = len(rows) - len(ramp)  # the steps after the ramp's fixed point repeat its last speeds
        self._wheel_speeds = ramp + [ramp[-1]] * held
        velocities = [[*pair, *arm_speed] for pair in ramp]
        self._velocities = velocities + [velocities[-1]] * held
        return v_c, w_c, self._q_to.copy()

    def apply(self, k: int) -> None:
        """Set the motors for physics step ``k`` (0-based) of the period `command` planned."""
        # Runs every physics step: plain floats, positional arguments (PyBullet's keyword parsing costs more
        # than the call), one motor call for the six joints.
        cid = self.client
        (left, _, _, _), (right, _, _, _) = p.getJointStates(self.body, self.wheel_joints, cid)
        speed_left, speed_right = self._wheel_speeds[k]
        dt = self._physics_dt_s
        ref_left, ref_right = self._wheel_ref
        # Velocity loop with integral action, as the XM430's velocity mode (PI): the wheel follows the
        # integral of its speed reference, kept within a window of the measured angle (anti-windup).
        ref_left = _within_windup(ref_left + speed_left * dt, left)
        ref_right = _within_windup(ref_right + speed_right * dt, right)
        self._wheel_ref = (ref_left, ref_right)
        targets = self._targets[k]
        targets[0] = ref_left
        targets[1] = ref_right
        # (body, joints, mode, targetPositions, targetVelocities, forces, positionGains, velocityGains, client)
        p.setJointMotorControlArray(
            self.body,
            self.motor_joints,
            p.POSITION_CONTROL,
            targets,
            self._velocities[k],
            self._motor_forces,
            self._motor_position_gains,
            self._motor_velocity_gains,
            cid,
        )

    def measure(self) -> RobotMeasurement:
        """Everything a reading takes of this robot, each PyBullet state read once (positional calls).

        Its wheels, joints and end effector are what `wheel_angles`, `joint_positions` and
        `ee_frame` read.
        """
        cid, body = self.client, self.body
        com, com_orn = p.getBasePositionAndOrientation(body, cid)
        origin, orn = p.multiplyTransforms(com, com_orn, *self._base_in_com, cid)
        m = p.getMatrixFromQuaternion(orn)
        pose = Pose2D(float(origin[0]), float(origin[1]), wrap_angle(math.atan2(m[3], m[0])))
        lin, ang = p.getBaseVelocity(body, cid)
        # v_origin = lin + ang x (origin - com), on floats with np.cross's arithmetic (x and y suffice)
        r0, r1, r2 = origin[0] - com[0], origin[1] - com[1], origin[2] - com[2]
        a0, a1, a2 = ang
        vx = lin[0] + (a1 * r2 - a2 * r1)
        vy = lin[1] + (a2 * r0 - a0 * r2)
        states = p.getJointStates(body, self.motor_joints, cid)
        # (body, link, computeLinkVelocity, computeForwardKinematics, client)
        ee = p.getLinkState(body, self.ee_link, 0, 1, cid)[4]
        return RobotMeasurement(
            pose,
            float(vx * m[0] + vy * m[3]),
            float(a2),
            np.array([states[0][0], states[1][0]]),
            np.array([s[0] for s in states[2:]]),
            np.asarray(ee, dtype=float),
        )

    def true_pose(self) -> Pose2D:
        """Ground-truth pose of ``base_footprint`` projected on the floor."""
        return self.measure().pose

    def true_velocity(self) -> tuple[float, float]:
        """Ground-truth (v [m/s] along the heading, omega [rad/s] about Z) of ``base_footprint``."""
        m = self.measure()
        return m.v, m.omega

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


def _within_windup(reference_rad: float, measured_rad: float) -> float:
    """The wheel's integrated reference [rad] kept within `WHEEL_WINDUP_WINDOW_RAD` of its measured angle.

    ``min(max(reference, low), high)`` written out: the same result to the bit, without the builtins' calls.
    """
    low, high = measured_rad - WHEEL_WINDUP_WINDOW_RAD, measured_rad + WHEEL_WINDUP_WINDOW_RAD
    if low > reference_rad:
        reference_rad = low
    if high < reference_rad:
        reference_rad = high
    return reference_rad
