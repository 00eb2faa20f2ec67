"""The ``scenario`` config group's dataclass schema, for Hydra's ConfigStore.

(The ``planner`` group's schema is derived from `PlannerSettings` by its registry, ``bench.group_registries``.)

Fields are plain types so OmegaConf can type-check a yaml file at composition; geometry
(polygons, segment kinds, the one-path-source rule) is checked afterwards by `Scenario.from_mapping`.
A scenario's defining keys are required (``MISSING``): a file without its rod length, height,
formation, waypoint spacing or name is refused, never filled in. Nested coordinate lists are
typed ``Any`` so that integers (``[[4, 0], [5, 0]]``) are accepted; `Scenario.from_mapping`
checks each entry is a finite number and names it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from omegaconf import MISSING


@dataclass
class ArcSchema:
    """An arc of the load-centre path: ``radius`` in [m], ``angle_deg`` in [deg] (positive turns left)."""

    radius: float = MISSING
    angle_deg: float = MISSING


@dataclass
class SegmentSchema:
    """One path piece: exactly one of ``line`` (a length in [m]) or ``arc``."""

    line: float | None = None
    arc: ArcSchema | None = None


@dataclass
class PathSchema:
    """A load-centre path: ``start`` = [x [m], y [m], heading [deg]], then the segments."""

    start: list[float] = MISSING
    segments: list[SegmentSchema] = MISSING


@dataclass
class WaypointsSchema:
    """Explicit end-effector waypoints per robot, each [x, y] or [x, y, z] in [m]."""

    robot1: list[Any] = MISSING
    robot2: list[Any] = MISSING


@dataclass
class ProblemSchema:
    """Start and goal of the load centre, each [x [m], y [m], heading [deg]]."""

    start: list[float] = MISSING
    goal: list[float] = MISSING


@dataclass
class ObstacleSchema:
    """A vertical prism: ``polygon`` [[x, y], ...] in [m] and ``height_m`` in [m]."""

    name: str = "obstacle"
    polygon: list[Any] = MISSING
    height_m: float = MISSING


@dataclass
class ScenarioSchema:
    """The ``scenario`` group: the rod, the formation, the world and one path source."""

    name: str = MISSING
    load_length_m: float = MISSING
    height_m: float = MISSING
    formation: str = MISSING
    waypoint_spacing_m: float = MISSING
    waypoint_tolerance_m: float = 0.005
    bounds: list[float] | None = None
    obstacles: list[ObstacleSchema] = field(default_factory=list)
    path: PathSchema | None = None
    waypoints: WaypointsSchema | None = None
    problem: ProblemSchema | None = None
