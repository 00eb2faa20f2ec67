"""The PyBullet world of a trial: one physics client, the floor, and the scenario's obstacles as prisms."""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pybullet_data

from methods.errors import BackendError
from methods.planning.planned_trajectories import Obstacle
from sims.pybullet_quiet_import import p

#: Gravity along world Z in [m/s^2].
GRAVITY_MPS2 = -9.81
#: Friction coefficient of the floor (PyBullet multiplies it with the wheel's and caster's).
FLOOR_FRICTION = 1.0
#: A contact point counts as a collision when the bodies are this close or closer in [m].
CONTACT_DISTANCE_M = 0.0
#: Colour of obstacles in renders (r, g, b, a in 0..1).
OBSTACLE_RGBA = (0.75, 0.25, 0.2, 1.0)


@dataclass(frozen=True)
class Contact:
    """One contact between a body of interest and an obstacle.

    Attributes:
        body: PyBullet body id that touches the obstacle.
        link: Link index of ``body`` (-1 for its base).
        obstacle: Name of the obstacle.
        distance_m: Signed distance of the contact in [m] (negative = penetration).
    """

    body: int
    link: int
    obstacle: str
    distance_m: float


class PybulletWorld:
    """One PyBullet physics client with gravity, a floor and static obstacle prisms.

    Every call passes this world's ``client`` id, so several worlds can live in one process.
    Physics is set up for reproducibility: fixed time step, deterministic overlapping pairs.

    Args:
        physics_rate_hz: Physics rate in [Hz].
        solver_iterations: Constraint-solver iterations per physics step.
        gui: Open the viewer (needs a display) instead of the headless DIRECT mode.
        obstacles: The scenario's obstacles (vertical prisms on the floor).
        drawn: Whether anything will draw the world (the viewer or rendered frames). If not, the
            floor's looks are left out (``plane.urdf``, and the collision plane's own, for which
            PyBullet generates a 1024 x 1024 texture: ~8 ms); the physics is the same.

    Raises:
        BackendError: PyBullet could not connect (no display for the GUI).
    """

    def __init__(
        self,
        physics_rate_hz: float,
        solver_iterations: int,
        gui: bool,
        obstacles: Sequence[Obstacle] = (),
        drawn: bool = True,
    ) -> None:
        if gui and sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
            raise BackendError("sim.gui=true needs a display (DISPLAY is not set); use sim.render=true to record a GIF")
        client = p.connect(p.GUI if gui else p.DIRECT)
        if client < 0:
            raise BackendError("PyBullet could not connect" + (" to a display for sim.gui=true" if gui else ""))
        self.client = client
        self.physics_dt_s = 1.0 / physics_rate_hz
        self._closed = False
        cid = self.client
        if gui:
            p.configureDebugVisualizer(p.COV_ENABLE_GUI, 0, physicsClientId=cid)
        p.resetSimulation(physicsClientId=cid)
        p.setGravity(0.0, 0.0, GRAVITY_MPS2, physicsClientId=cid)
        p.setTimeStep(self.physics_dt_s, physicsClientId=cid)
        p.setPhysicsEngineParameter(
            numSolverIterations=solver_iterations,
            numSubSteps=0,
            deterministicOverlappingPairs=1,
            physicsClientId=cid,
        )
        p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=cid)
        # The floor collides as an infinite static plane: pybullet_data's plane.urdf collides as a
        # 200 m box, whose box-cylinder contacts cost far more than plane-cylinder ones. The URDF
        # stays for its chequered look (1 m squares), without collisions.
        floor = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=cid)
        look = -1  # drawn: PyBullet draws the collision plane itself
        if not drawn:  # an invisible speck instead of the plane and its generated texture
            look = p.createVisualShape(p.GEOM_SPHERE, radius=1e-3, rgbaColor=[0, 0, 0, 0], physicsClientId=cid)
        self.ground = p.createMultiBody(
            baseMass=0.0, baseCollisionShapeIndex=floor, baseVisualShapeIndex=look, physicsClientId=cid
        )
        p.changeDynamics(self.ground, -1, lateralFriction=FLOOR_FRICTION, physicsClientId=cid)
        #: The chequered floor drawn (no collisions), None when the world is not drawn.
        self.floor_visual: int | None = None
        if drawn:
            self.floor_visual = p.loadURDF("plane.urdf", useFixedBase=True, physicsClientId=cid)
            p.setCollisionFilterGroupMask(self.floor_visual, -1, 0, 0, physicsClientId=cid)
        #: Collision body id -> obstacle name.
        self.obstacle_bodies: dict[int, str] = {}
        for obstacle in obstacles:
            self._add_obstacle(obstacle)

    def step(self) -> None:
        """Advance the physics by one physics step."""
        p.stepSimulation(self.client)  # positional: the keyword costs a parse every physics step

    def obstacle_contacts(self) -> list[Contact]:
        """Contacts (distance <= 0) of any dynamic body with any obstacle after the last physics step."""
        found: list[Contact] = []
        for body, name in self.obstacle_bodies.items():
            # (bodyA, bodyB, linkIndexA, linkIndexB, client) positional: -1 and -2 are PyBullet's 'any'
            for cp in p.getContactPoints(body, -1, -2, -2, self.client):
                if cp[8] <= CONTACT_DISTANCE_M:
                    found.append(Contact(body=cp[2], link=cp[4], obstacle=name, distance_m=float(cp[8])))
        return found

    def touching(self, body_a: int, body_b: int) -> bool:
        """Whether two bodies are in contact (distance <= 0) after the last physics step."""
        points = p.getContactPoints(body_a, body_b, -2, -2, self.client)  # positional: -2 is any link
        return any(cp[8] <= CONTACT_DISTANCE_M for cp in points)

    def close(self) -> None:
        """Disconnect the client; safe to call twice."""
        if not self._closed:
            self._closed = True
            if p.isConnected(physicsClientId=self.client):
                p.disconnect(physicsClientId=self.client)

    def _add_obstacle(self, obstacle: Obstacle) -> None:
        cid = self.client
        polygon = np.asarray(obstacle.polygon, dtype=float)
        height = float(obstacle.height_m)
        vertices, indices = prism_mesh(polygon, height)
        visual = p.createVisualShape(
            p.GEOM_MESH, vertices=vertices, indices=indices, rgbaColor=OBSTACLE_RGBA, physicsClientId=cid
        )
        pieces = [polygon] if is_convex(polygon) else [polygon[list(t)] for t in triangulate(polygon)]
        for k, piece in enumerate(pieces):
            hull = [[x, y, 0.0] for x, y in piece] + [[x, y, height] for x, y in piece]
            shape = p.createCollisionShape(p.GEOM_MESH, vertices=hull, physicsClientId=cid)
            body = p.createMultiBody(
                baseMass=0.0,
                baseCollisionShapeIndex=shape,
                baseVisualShapeIndex=visual if k == 0 else -1,
                physicsClientId=cid,
            )
            p.changeDynamics(body, -1, lateralFriction=0.5, physicsClientId=cid)
            self.obstacle_bodies[body] = obstacle.name


def prism_mesh(polygon: np.ndarray, height_m: float) -> tuple[list[list[float]], list[int]]:
    """Vertices and outward-facing triangle indices of the prism over a CCW ``polygon`` (k, 2) [m]."""
    k = len(polygon)
    vertices = [[float(x), float(y), 0.0] for x, y in polygon] + [[float(x), float(y), height_m] for x, y in polygon]
    indices: list[int] = []
    for a, b, c in triangulate(polygon):
        indices += [a, c, b]  # bottom, facing down
        indices += [k + a, k + b, k + c]  # top, facing up
    for i in range(k):
        j = (i + 1) % k
        indices += [i, j, k + j, i, k + j, k + i]
    return vertices, indices


def is_convex(polygon: np.ndarray) -> bool:
    """Whether a CCW polygon (k, 2) is convex (collinear vertices allowed)."""
    pts = np.asarray(polygon, dtype=float)
    edges = np.roll(pts, -1, axis=0) - pts
    cross = edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1] - edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
    return bool(np.all(cross >= -1e-12))


def triangulate(polygon: np.ndarray) -> list[tuple[int, int, int]]:
    """Ear-clipping triangulation of a simple CCW polygon (k, 2); returns CCW index triples."""
    pts = np.asarray(polygon, dtype=float)
    remaining = list(range(len(pts)))
    triangles: list[tuple[int, int, int]] = []
    guard = 0
    while len(remaining) > 3 and guard < 10 * len(pts) ** 2:
        guard += 1
        n = len(remaining)
        for i in range(n):
            a, b, c = remaining[(i - 1) % n], remaining[i], remaining[(i + 1) % n]
            if _cross(pts[a], pts[b], pts[c]) <= 1e-12:
                continue  # reflex or degenerate corner
            if any(_inside(pts[m], pts[a], pts[b], pts[c]) for m in remaining if m not in (a, b, c)):
                continue
            triangles.append((a, b, c))
            remaining.pop(i)
            break
        else:
            break  # no ear found: not a simple CCW polygon; fan the rest
    for i in range(1, len(remaining) - 1):
        triangles.append((remaining[0], remaining[i], remaining[i + 1]))
    return triangles


def _cross(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    return float((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))


def _inside(m: np.ndarray, a: np.ndarray, b: np.ndarray, c: np.ndarray) -> bool:
    return _cross(a, b, m) >= 0 and _cross(b, c, m) >= 0 and _cross(c, a, m) >= 0
