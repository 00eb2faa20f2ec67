"""The carried rod: hinged to both grippers through vertical fixtures (a closed chain), axially compliant."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from sims.pybullet_quiet_import import p
from sims.pybullet_robot import PybulletRobot

#: Largest force each point constraint may apply in [N]; far above what the robots can exert
#: (two XM430-W210 wheels at 2.7 N m on 0.033 m wheels: ~160 N, and friction caps it near 25 N).
CONSTRAINT_MAX_FORCE_N = 2000.0
#: Colours (r, g, b, a) of the rod and the fixtures in renders.
ROD_RGBA = (0.95, 0.6, 0.1, 1.0)
FIXTURE_RGBA = (0.3, 0.3, 0.35, 1.0)
#: Radius of the drawn fixture posts in [m] (visual only).
FIXTURE_RADIUS_M = 0.008
#: How far robot2's half is drawn into robot1's in [m], and its relative radius (visual only).
SLEEVE_LENGTH_M = 0.06
SLEEVE_RADIUS_FRACTION = 0.7


class PybulletRod:
    """A rod whose two ends turn on vertical fixtures held by the two grippers, with an axial compliance.

    The paper's load is "supported by two vertical fixtures connected by revolute joints".
    Each fixture is rigid in its gripper (its axis is the end-effector link's Z axis, vertical
    when the gripper is horizontal); the rod turns about that axis. PyBullet's
    ``createConstraint`` has no revolute type between two bodies, so each hinge is made of two
    ``JOINT_POINT2POINT`` constraints ``fixture_height_m`` apart on the fixture axis: two
    coincident points on a line leave exactly the rotation about that line free. The chain
    robot1 - rod - robot2 is closed, so the rod transmits forces between the robots.

    A perfectly rigid closed chain leaves the force along the rod undetermined (any internal
    force satisfies the constraints, and PyBullet's iterative solver returns a value that
    depends on its iteration count and rate). The rod is therefore two rigid halves on a
    prismatic joint along its axis with a spring-damper (``stiffness_npm``, ``damping_nspm``),
    which lumps the compliance of the load path (arm servos, grippers, fixtures). The axial
    force is then well defined, ``tension = stiffness * extension + damping * rate``, and the
    measured load length is the rod length plus the spring's extension.

    The rod is created between the two end effectors as they are when it is built (the spring
    starts at their distance minus ``length_m``: check `reset_mismatch_m`). Collisions between
    the rod and the robots are disabled (it sits in their grippers); the rod still collides
    with the floor and obstacles.

    Args:
        client: PyBullet client id.
        robots: The two robots, whose arms are already at their initial joints.
        length_m: Distance between the two hinge axes at zero spring force in [m].
        mass_kg: Rod mass in [kg].
        radius_m: Rod radius in [m].
        fixture_height_m: Spacing of the two point constraints of each hinge in [m].
        stiffness_npm: Axial stiffness in [N/m].
        damping_nspm: Axial damping in [N s/m].
    """

    def __init__(
        self,
        client: int,
        robots: Sequence[PybulletRobot],
        length_m: float,
        mass_kg: float,
        radius_m: float,
        fixture_height_m: float,
        stiffness_npm: float,
        damping_nspm: float,
    ) -> None:
        self.client = client
        self.length_m = float(length_m)
        self._stiffness = float(stiffness_npm)
        self._damping = float(damping_nspm)
        self._robots = tuple(robots)
        cid = client
        (e1, o1), (e2, o2) = (r.ee_frame() for r in self._robots)
        self.reset_mismatch_m = float(np.linalg.norm(e2 - e1) - self.length_m)
        axis_x = _unit(e2 - e1, fallback=np.array([1.0, 0.0, 0.0]))
        axis_z = _unit(np.array([0.0, 0.0, 1.0]) - axis_x[2] * axis_x, fallback=np.array([0.0, 1.0, 0.0]))
        rot = np.column_stack([axis_x, np.cross(axis_z, axis_x), axis_z])
        orn = _quaternion(rot)
        quarter = 0.25 * self.length_m
        shapes = [self._half_shapes(radius_m, fixture_height_m, side) for side in (-1.0, 1.0)]
        self.body = p.createMultiBody(
            baseMass=0.5 * mass_kg,
            baseCollisionShapeIndex=shapes[0][0],
            baseVisualShapeIndex=shapes[0][1],
            basePosition=(e1 + quarter * axis_x).tolist(),
            baseOrientation=orn,
            linkMasses=[0.5 * mass_kg],
            linkCollisionShapeIndices=[shapes[1][0]],
            linkVisualShapeIndices=[shapes[1][1]],
            linkPositions=[[2.0 * quarter, 0.0, 0.0]],
            linkOrientations=[[0.0, 0.0, 0.0, 1.0]],
            linkInertialFramePositions=[[0.0, 0.0, 0.0]],
            linkInertialFrameOrientations=[[0.0, 0.0, 0.0, 1.0]],
            linkParentIndices=[0],
            linkJointTypes=[p.JOINT_PRISMATIC],
            linkJointAxis=[[1.0, 0.0, 0.0]],
            physicsClientId=cid,
        )
        p.resetJointState(self.body, 0, self.reset_mismatch_m, 0.0, physicsClientId=cid)
        p.setJointMotorControl2(self.body, 0, p.VELOCITY_CONTROL, force=0.0, physicsClientId=cid)
        for robot in self._robots:
            for link in range(-1, p.getNumJoints(robot.body, physicsClientId=cid)):
                for rod_link in (-1, 0):
                    p.setCollisionFilterPair(robot.body, self.body, link, rod_link, 0, physicsClientId=cid)
        #: Per robot, the ids of its hinge's two point constraints.
        self.constraints: list[list[int]] = []
        ends = ((e1, o1, -1, -quarter), (e2, o2, 0, quarter))
        for robot, (ee_pos, ee_orn, rod_link, end) in zip(self._robots, ends, strict=True):
            ee_rot = np.array(p.getMatrixFromQuaternion(ee_orn)).reshape(3, 3)
            axis_in_rod = rot.T @ ee_rot[:, 2]
            link_state = p.getLinkState(robot.body, robot.ee_link, computeForwardKinematics=True, physicsClientId=cid)
            world_to_com = p.invertTransform(link_state[0], link_state[1])
            ids = []
            for h in (0.0, -fixture_height_m):
                # The same point, in the end-effector link's CoM frame and in the rod half's frame.
                world = ee_pos + h * ee_rot[:, 2]
                in_link, _ = p.multiplyTransforms(*world_to_com, world.tolist(), [0, 0, 0, 1])
                in_rod = np.array([end, 0.0, 0.0]) + h * axis_in_rod
                c = p.createConstraint(
                    robot.body,
                    robot.ee_link,
                    self.body,
                    rod_link,
                    p.JOINT_POINT2POINT,
                    [0, 0, 0],
                    list(in_link),
                    in_rod.tolist(),
                    physicsClientId=cid,
                )
                p.changeConstraint(c, maxForce=CONSTRAINT_MAX_FORCE_N, physicsClientId=cid)
                ids.append(c)
            self.constraints.append(ids)

    def _half_shapes(self, radius_m: float, fixture_height_m: float, side: float) -> tuple[int, int]:
        """Collision and visual shapes of one half (side -1: robot1's, +1: robot2's), in its own frame."""
        cid = self.client
        half = 0.5 * self.length_m
        along_x = p.getQuaternionFromEuler([0.0, math.pi / 2, 0.0])
        collision = p.createCollisionShape(
            p.GEOM_CYLINDER, radius=radius_m, height=half, collisionFrameOrientation=along_x, physicsClientId=cid
        )
        shape_types = [p.GEOM_CYLINDER, p.GEOM_CYLINDER]
        radii = [radius_m, FIXTURE_RADIUS_M]
        lengths = [half, fixture_height_m]
        colours = [ROD_RGBA, FIXTURE_RGBA]
        positions = [[0, 0, 0], [side * 0.5 * half, 0, -0.5 * fixture_height_m]]
        orientations = [along_x, [0, 0, 0, 1]]
        if side > 0:
            # A thinner sleeve reaching into the other half: the rod looks telescopic, not broken, when stretched.
            shape_types.append(p.GEOM_CYLINDER)
            radii.append(SLEEVE_RADIUS_FRACTION * radius_m)
            lengths.append(2.0 * SLEEVE_LENGTH_M)
            colours.append(ROD_RGBA)
            positions.append([-0.5 * half, 0, 0])
            orientations.append(along_x)
        visual = p.createVisualShapeArray(
            shapeTypes=shape_types,
            radii=radii,
            lengths=lengths,
            rgbaColors=colours,
            visualFramePositions=positions,
            visualFrameOrientations=orientations,
            physicsClientId=cid,
        )
        return collision, visual

    def extension(self) -> tuple[float, float]:
        """Spring extension [m] (positive: longer than ``length_m``) and its rate [m/s]."""
        q, qd, _, _ = p.getJointState(self.body, 0, physicsClientId=self.client)
        return float(q), float(qd)

    def tension(self) -> float:
        """Axial force of the spring-damper in [N] (positive: the rod is pulled apart)."""
        q, qd = self.extension()
        return self._stiffness * q + self._damping * qd

    def apply_spring(self) -> float:
        """Set the spring-damper force for the next physics step; return the tension [N]."""
        # `tension` inlined, positional arguments: this runs every physics step
        cid = self.client
        q, qd, _, _ = p.getJointState(self.body, 0, cid)
        tension = self._stiffness * q + self._damping * qd
        # (body, joint, mode, targetPosition, targetVelocity, force, ..., client); TORQUE_CONTROL reads force alone
        p.setJointMotorControl2(self.body, 0, p.TORQUE_CONTROL, 0.0, 0.0, -tension, 0.1, 1.0, -1.0, cid)
        return tension

    def fixture_forces(self) -> np.ndarray:
        """(2, 3) force each fixture applies to the rod in the world frame in [N] (robot1 first)."""
        return np.array(self.add_fixture_forces([0.0] * 6)).reshape(2, 3)

    def add_fixture_forces(self, sums: list[float]) -> list[float]:
        """Add the fixture forces (robot1 x, y, z, robot2 x, y, z) [N] to ``sums`` in place and return it."""
        cid = self.client
        (a, b), (c, d) = self.constraints
        a, b, c, d = (
            p.getConstraintState(a, cid),
            p.getConstraintState(b, cid),
            p.getConstraintState(c, cid),
            p.getConstraintState(d, cid),
        )
        # each hinge's two points added one after the other, as a += per point would
        sums[0] = sums[0] + a[0] + b[0]
        sums[1] = sums[1] + a[1] + b[1]
        sums[2] = sums[2] + a[2] + b[2]
        sums[3] = sums[3] + c[0] + d[0]
        sums[4] = sums[4] + c[1] + d[1]
        sums[5] = sums[5] + c[2] + d[2]
        return sums

    def axis(self) -> np.ndarray:
        """Unit vector along the rod, from robot1's end toward robot2's, in the world frame."""
        _, orn = p.getBasePositionAndOrientation(self.body, physicsClientId=self.client)
        return np.array(p.getMatrixFromQuaternion(orn)[0::3])

    def remove(self) -> None:
        """Remove the constraints and the rod from the world."""
        for ids in self.constraints:
            for c in ids:
                p.removeConstraint(c, physicsClientId=self.client)
        self.constraints = []
        p.removeBody(self.body, physicsClientId=self.client)


def _unit(v: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-9 else fallback


def _quaternion(rot: np.ndarray) -> tuple[float, float, float, float]:
    """Quaternion (x, y, z, w) of a rotation matrix whose columns are the body axes in the world."""
    m = rot
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        return ((m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s)
    i = int(np.argmax(np.diag(m)))
    j, k = (i + 1) % 3, (i + 2) % 3
    s = 2.0 * math.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
    q = [0.0, 0.0, 0.0, 0.0]
    q[i] = 0.25 * s
    q[j] = (m[j, i] + m[i, j]) / s
    q[k] = (m[k, i] + m[i, k]) / s
    q[3] = (m[k, j] - m[j, k]) / s
    return (q[0], q[1], q[2], q[3])
