"""The messages `bench.mcap_trial_sink.McapTrialSink` writes, built as plain dicts (no I/O).

Foxglove scene entities, transforms and the harness's own messages, from step records.

Times are integers in [ns]; lengths in [m]; colours are RGBA in [0, 1].
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from bench.arm_link_chain import LinkTransform
from bench.foxglove_schemas import LINE_STRIP
from bench.step_record import ROBOTS, StepRecord
from methods.planning.planned_trajectories import Obstacle, PlannedTrajectories
from methods.robot_state import Pose2D

WORLD_FRAME = "world"
ROBOT_COLOURS = {"robot1": (0.12, 0.47, 0.71), "robot2": (1.0, 0.50, 0.05)}
ROD_DIAMETER_M = 0.02
#: Load-length errors [m] at which the rod is drawn fully green and fully red.
ROD_GREEN_M, ROD_RED_M = 0.005, 0.05

IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])


def to_ns(time_s: float) -> int:
    """A time in [s] as integer nanoseconds (0 for a negative or non-finite time)."""
    t = float(time_s)
    if not math.isfinite(t) or t < 0.0:
        return 0
    return int(round(t * 1e9))


def ros_time(ns: int) -> dict[str, int]:
    """Nanoseconds as Foxglove's ``{sec, nsec}`` time."""
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


#: ``json.dumps(message, separators=(",", ":"), allow_nan=False)``, its encoder built once: every message.
encode_json = json.JSONEncoder(separators=(",", ":"), allow_nan=False).encode


def finite_or_none(x: float) -> float | None:
    """``x`` as a float, or None (JSON's null) when it is NaN or infinite."""
    f = float(x)
    return f if math.isfinite(f) else None


def scalar(value: Any) -> float | int | str | bool | None:
    """A value as JSON can hold it: numbers, strings, booleans; None for a non-finite float."""
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, int | np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        return finite_or_none(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return str(value)


def vector(v: tuple[float, ...] | np.ndarray) -> dict[str, float]:
    """The first three entries of ``v`` as a Foxglove ``Vector3`` [m]."""
    return {"x": float(v[0]), "y": float(v[1]), "z": float(v[2])}


def _quaternion(q: np.ndarray) -> dict[str, float]:
    return {"x": float(q[0]), "y": float(q[1]), "z": float(q[2]), "w": float(q[3])}


def pose_message(position: tuple[float, ...] | np.ndarray, rotation: np.ndarray) -> dict[str, Any]:
    """A Foxglove ``Pose``: ``position`` [m] and the quaternion ``rotation`` (x, y, z, w)."""
    return {"position": vector(position), "orientation": _quaternion(rotation)}


def rgba(r: float, g: float, b: float, a: float) -> dict[str, float]:
    """A Foxglove ``Color`` from components in [0, 1]."""
    return {"r": float(r), "g": float(g), "b": float(b), "a": float(a)}


def z_to(direction: np.ndarray) -> np.ndarray:
    """Shortest-arc quaternion (x, y, z, w) that turns +z onto the unit ``direction``."""
    return np.array(z_to_floats(*(float(v) for v in direction)))


def z_to_floats(dx: float, dy: float, dz: float) -> tuple[float, float, float, float]:
    """`z_to` of the unit direction (dx, dy, dz), as four floats."""
    if dz > 1.0 - 1e-12:
        return 0.0, 0.0, 0.0, 1.0
    if dz < -1.0 + 1e-12:
        return 1.0, 0.0, 0.0, 0.0
    # q = (z x d, 1 + z.d) normalised; z x d = (-dy, dx, 0)
    w = 1.0 + dz
    norm = math.sqrt(dx * dx + dy * dy + w * w)
    return -dy / norm, dx / norm, 0.0, w / norm


def frame_transform(stamp: dict[str, int], t: LinkTransform, robot: str) -> dict[str, Any]:
    """The ``FrameTransform`` of link transform ``t`` of ``robot`` at ``stamp``."""
    return {
        "timestamp": stamp,
        "parent_frame_id": f"{robot}/{t.parent}",
        "child_frame_id": f"{robot}/{t.child}",
        "translation": vector(t.translation),
        "rotation": _quaternion(t.rotation),
    }


def scene_entity(stamp: dict[str, int], frame_id: str, entity_id: str, *, frame_locked: bool) -> dict[str, Any]:
    """An empty ``SceneEntity`` in ``frame_id``: the caller adds its primitives."""
    return {
        "timestamp": stamp,
        "frame_id": frame_id,
        "id": entity_id,
        "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": frame_locked,
        "metadata": [],
        "arrows": [],
        "cubes": [],
        "spheres": [],
        "cylinders": [],
        "lines": [],
        "triangles": [],
        "texts": [],
        "models": [],
    }


def scene_update(entities: list[dict[str, Any]]) -> dict[str, Any]:
    """A ``SceneUpdate`` that adds ``entities`` and deletes nothing."""
    return {"deletions": [], "entities": entities}


def cylinder(centre: tuple[float, ...], rotation: np.ndarray, size: tuple[float, ...],
             colour: dict[str, float]) -> dict[str, Any]:
    """A ``CylinderPrimitive`` at ``centre`` [m], turned by ``rotation``, of ``size`` [m]."""
    return {"pose": pose_message(centre, rotation), "size": vector(size), "bottom_scale": 1.0, "top_scale": 1.0,
            "color": colour}


def _line(points: np.ndarray, colour: dict[str, float], thickness: float, kind: int = LINE_STRIP) -> dict:
    return {
        "type": kind,
        "pose": pose_message((0.0, 0.0, 0.0), IDENTITY),
        "thickness": float(thickness),
        "scale_invariant": True,
        "points": [vector(p) for p in points],
        "color": colour,
        "colors": [],
        "indices": [],
    }


def obstacle_entity(obstacle: Obstacle, index: int, stamp: dict[str, int]) -> dict[str, Any]:
    """The prism of obstacle ``index`` as a triangle mesh (walls and top) in the world frame."""
    polygon = np.asarray(obstacle.polygon, dtype=float)
    if _signed_area(polygon) < 0.0:
        polygon = polygon[::-1]
    h = float(obstacle.height_m)
    k = len(polygon)
    points: list[tuple[float, float, float]] = []
    for i in range(k):
        (x0, y0), (x1, y1) = polygon[i], polygon[(i + 1) % k]
        points += [(x0, y0, 0.0), (x1, y1, 0.0), (x1, y1, h), (x0, y0, 0.0), (x1, y1, h), (x0, y0, h)]
    for a, b, c in _ear_clip(polygon):
        points += [(*polygon[a], h), (*polygon[b], h), (*polygon[c], h)]
    entity = scene_entity(stamp, WORLD_FRAME, f"obstacle/{index}/{obstacle.name}", frame_locked=False)
    entity["triangles"] = [{
        "pose": pose_message((0.0, 0.0, 0.0), IDENTITY),
        "points": [vector(p) for p in points],
        "color": rgba(0.55, 0.55, 0.58, 0.85),
        "colors": [],
        "indices": [],
    }]
    outline = np.column_stack([polygon, np.full(k, h)])
    entity["lines"] = [_line(outline, rgba(0.2, 0.2, 0.2, 1.0), 2.0, kind=1)]
    entity["texts"] = [{
        "pose": pose_message((*polygon.mean(axis=0), h + 0.1), IDENTITY),
        "billboard": True,
        "font_size": 14.0,
        "scale_invariant": True,
        "color": rgba(0.1, 0.1, 0.1, 1.0),
        "text": obstacle.name,
    }]
    return entity


def trajectory_entities(trajectories: PlannedTrajectories, stamp: dict[str, int]) -> list[dict[str, Any]]:
    """Both robots' desired end-effector paths as line strips in the world frame."""
    entities = []
    for i, name in enumerate(ROBOTS):
        r, g, b = ROBOT_COLOURS[name]
        waypoints = trajectories.waypoints[i]
        entity = scene_entity(stamp, WORLD_FRAME, f"{name}/desired", frame_locked=False)
        floor = waypoints.copy()
        floor[:, 2] = 0.002
        entity["lines"] = [_line(waypoints, rgba(r, g, b, 1.0), 3.0),
                           _line(floor, rgba(r, g, b, 0.4), 1.5)]
        entities.append(entity)
    return entities


def _pose2d(pose: Pose2D) -> dict[str, float]:
    return {"x_m": float(pose.x), "y_m": float(pose.y), "theta_rad": float(pose.theta)}


def world_message(trajectories: PlannedTrajectories, stamp: dict[str, int]) -> dict[str, Any]:
    """The trial's world: waypoints, start poses, obstacles, bounds and the planning metrics."""
    return {
        "timestamp": stamp,
        "waypoints_m": {name: trajectories.waypoints[i].tolist() for i, name in enumerate(ROBOTS)},
        "start_poses": {name: _pose2d(p) for name, p in zip(ROBOTS, trajectories.start_poses, strict=True)},
        "obstacles": [
            {"name": o.name, "height_m": float(o.height_m),
             "polygon": np.asarray(o.polygon, dtype=float).tolist()}
            for o in trajectories.obstacles
        ],
        "bounds_m": None if trajectories.bounds is None else [float(b) for b in trajectories.bounds],
        "planning_metrics": {str(k): scalar(v) for k, v in trajectories.metrics.items()},
    }


def derived_events(previous: StepRecord, record: StepRecord) -> list[tuple[str, str]]:
    """Target switches (one line when both robots advance together, as Stop-and-Sync makes them) and stops."""
    events = []
    switched = [(name, before.target_index, now.target_index)
                for name, before, now in zip(ROBOTS, previous.robots, record.robots, strict=True)
                if now.target_index != before.target_index]
    if len(switched) == 2 and switched[0][1:] == switched[1][1:]:
        events.append(("info", f"targets {switched[0][1]} -> {switched[0][2]}"))
    else:
        events += [("info", f"{name}: target {a} -> {b}") for name, a, b in switched]
    for name, before, now in zip(ROBOTS, previous.robots, record.robots, strict=True):
        if now.stopped != before.stopped:
            events.append(("info", f"{name}: {'stopped by sync' if now.stopped else 'resumed'}"))
    return events


def plain_config(config: Mapping[str, Any]) -> dict[str, Any]:
    """A JSON-safe nested dict of ``config`` (an OmegaConf DictConfig or a plain mapping)."""
    container: Any = config
    try:
        from omegaconf import DictConfig, OmegaConf
        from omegaconf.errors import OmegaConfBaseException

        if isinstance(config, DictConfig):
            try:
                container = OmegaConf.to_container(config, resolve=True)
            except OmegaConfBaseException:
                container = OmegaConf.to_container(config, resolve=False)
    except ImportError:  # pragma: no cover - omegaconf is a dependency
        pass
    safe = _json_safe(container)
    return safe if isinstance(safe, dict) else {"value": safe}


def _json_safe(value: Any) -> Any:
    """``value`` with mappings and sequences made plain, non-finite floats null, the rest strings."""
    if isinstance(value, Mapping):
        return {str(k): _json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple | np.ndarray):
        return [_json_safe(v) for v in value]
    return scalar(value)


def _signed_area(polygon: np.ndarray) -> float:
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _ear_clip(polygon: np.ndarray) -> list[tuple[int, int, int]]:
    """Triangles (index triples) covering a simple counter-clockwise polygon."""
    remaining = list(range(len(polygon)))
    triangles = []

    def cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
        return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))

    guard = 0
    while len(remaining) > 3 and guard < 10 * len(polygon) ** 2:
        guard += 1
        n = len(remaining)
        for k in range(n):
            ia, ib, ic = remaining[k - 1], remaining[k], remaining[(k + 1) % n]
            a, b, c = polygon[ia], polygon[ib], polygon[ic]
            if cross(a, b, c) <= 1e-12:
                continue
            inside = any(
                cross(a, b, polygon[m]) >= 0 and cross(b, c, polygon[m]) >= 0 and cross(c, a, polygon[m]) >= 0
                for m in remaining
                if m not in (ia, ib, ic)
            )
            if not inside:
                triangles.append((ia, ib, ic))
                remaining.pop(k)
                break
        else:
            break
    if len(remaining) == 3:
        triangles.append((remaining[0], remaining[1], remaining[2]))
    return triangles
