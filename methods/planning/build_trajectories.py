"""The planning entry point of a trial: scenario and planner groups in, both robots' trajectories out."""

from __future__ import annotations

import math
import time
from collections.abc import Mapping

import numpy as np

from methods.errors import ConfigError, PlanningError, ScenarioError
from methods.planning.desired_curves import DesiredCurves, DubinsChain
from methods.planning.dubins_path import DubinsPath
from methods.planning.formation import Formation
from methods.planning.formation_footprint import FormationFootprint
from methods.planning.planned_trajectories import PlannedTrajectories
from methods.planning.planner_settings import PLANNER_NAMES, PlannerSettings
from methods.planning.planning_problem import PlanningProblem
from methods.planning.scenario import Scenario
from methods.planning.segment_path import SegmentPath
from methods.planning.trajectory_check import Closest, FootprintShape, closest_approach, waypoint_headings
from methods.planning.waypoint_lists import WaypointLists
from methods.robot_state import Pose2D, wrap_angle

#: Largest step [m] along the load-centre path at which a planned path is re-checked.
RECHECK_SPACING_M = 0.05


def build_trajectories(scenario: Scenario | Mapping, planner: PlannerSettings, seed: int) -> PlannedTrajectories:
    """Turn a scenario into both robots' desired end-effector trajectories.

    A scenario with segments or waypoint lists is used as given (with every planner); one with a
    ``problem`` is planned with OMPL, post-processed and re-checked against the obstacles.

    Args:
        scenario: The checked scenario, or the ``scenario`` config group as a plain mapping (checked here).
        planner: The ``planner`` group's checked settings (its registry parses them from the config).
        seed: The trial's seed; it seeds OMPL's random number generator.

    Returns:
        Trajectories with the same number of waypoints for both robots at the scenario's height,
        the base start poses (each robot at its first waypoint, heading along its path) and the
        planning metrics ``planning_time_s`` (the search; for a given path the whole call),
        ``roadmap_vertices`` (0 for a given path), ``path_length_m`` (load centre),
        ``path_length_robot1_m``, ``path_length_robot2_m``, ``n_waypoints``, ``min_turn_radius_m``
        (smallest circumradius of three consecutive waypoints of either end), and where there is a
        world to keep clear of ``min_clearance_m`` (independent re-check) and, when planned,
        ``simplify_time_s``.

    Raises:
        ScenarioError: The scenario is malformed (key and problem named).
        ConfigError: The planner cannot serve this scenario (``planner.name``).
        PlanningError: The world is valid but the planner found no acceptable path.
    """
    t0 = time.perf_counter()
    parsed = _checked(scenario)
    settings = planner
    source = parsed.source
    metrics: dict[str, float | int] = {"roadmap_vertices": 0}
    if isinstance(source, PlanningProblem):
        ends, headings, centre_length, plan_metrics, exact = _plan(parsed, source, settings, seed)
    else:
        ends, headings, centre_length, plan_metrics, exact = _given(parsed, settings)
    metrics.update(plan_metrics)
    curves = None if exact is None else DesiredCurves(exact[0], parsed.formation, parsed.height_m, exact[1])
    z = source.points[:, :, 2] if isinstance(source, WaypointLists) else np.full(ends.shape[:2], parsed.height_m)
    waypoints = np.concatenate([ends, z[:, :, None]], axis=2)
    start_poses = (
        Pose2D(float(ends[0, 0, 0]), float(ends[0, 0, 1]), wrap_angle(float(headings[0]))),
        Pose2D(float(ends[1, 0, 0]), float(ends[1, 0, 1]), wrap_angle(float(headings[1]))),
    )
    metrics.update(
        {
            "path_length_m": float(centre_length),
            "path_length_robot1_m": _polyline_length(ends[0]),
            "path_length_robot2_m": _polyline_length(ends[1]),
            "n_waypoints": int(waypoints.shape[1]),
            "min_turn_radius_m": _min_turn_radius(ends),
        }
    )
    metrics.setdefault("planning_time_s", time.perf_counter() - t0)
    return PlannedTrajectories(waypoints, start_poses, parsed.obstacles, parsed.bounds, metrics, curves)


def check_planning_inputs(scenario: Scenario | Mapping, planner: PlannerSettings) -> None:
    """Raise every input error `build_trajectories` would raise, without planning (milliseconds).

    For a command line to refuse a malformed scenario before any trial runs: the same
    `ScenarioError` / `ConfigError` (key and problem), including a start or goal in collision
    and a given path through an obstacle.
    """
    parsed = _checked(scenario)
    if isinstance(parsed.source, PlanningProblem):
        _problem_footprint(parsed, parsed.source, planner)
    else:
        _given(parsed, planner)


def _checked(scenario: Scenario | Mapping) -> Scenario:
    return scenario if isinstance(scenario, Scenario) else Scenario.from_mapping(scenario)


#: The exact load-centre geometry of a path source and the arc lengths [m] of its waypoints (None: no geometry
#: beyond the waypoints, as for waypoint lists).
ExactGeometry = tuple[object, np.ndarray] | None


def _given(
    scenario: Scenario, settings: PlannerSettings
) -> tuple[np.ndarray, np.ndarray, float, dict[str, float], ExactGeometry]:
    """End paths of a given path source, re-checked against the world if there is one."""
    source = scenario.source
    metrics: dict[str, float] = {}
    exact: ExactGeometry = None
    if isinstance(source, SegmentPath):
        s = source.even_arc_lengths(scenario.waypoint_spacing_m)
        centre = source.sample(s)
        ends = scenario.formation.end_points(centre)
        headings = scenario.formation.end_headings(centre[:1])[:, 0]
        centre_length = source.length_m
        exact = (source, s)
    elif isinstance(source, WaypointLists):
        ends = source.points[:, :, :2]
        headings = np.array([_first_heading(ends[k]) for k in range(2)])
        centre_length = _polyline_length(0.5 * (ends[0] + ends[1]))
    else:  # pragma: no cover - callers pass a given path
        raise TypeError("not a given path")
    if scenario.obstacles or scenario.bounds is not None:
        robot_headings = np.stack([waypoint_headings(ends[k]) for k in range(2)])
        closest = closest_approach(
            ends, robot_headings, _shape(settings), scenario.obstacles, scenario.bounds, scenario.height_m
        )
        if closest is not None and closest.clearance_m <= 0.0:
            key = "path" if isinstance(source, SegmentPath) else "waypoints"
            raise ScenarioError(key, f"the given path is in collision: {closest.describe()}")
        if closest is not None:
            metrics["min_clearance_m"] = closest.clearance_m
    return ends, headings, centre_length, metrics, exact


def _problem_footprint(scenario: Scenario, problem: PlanningProblem, settings: PlannerSettings) -> FormationFootprint:
    """Check that the planner can serve the problem and its start and goal are free; the validity check."""
    if settings.name == "none":
        raise ConfigError(
            "planner.name",
            f"'none' uses a given path, but scenario {scenario.name!r} is a planning problem; "
            f"pick one of {', '.join(p for p in PLANNER_NAMES if p != 'none')}",
        )
    if scenario.formation.kind != "side_by_side":
        raise ScenarioError(
            "formation",
            "a planning problem needs side_by_side: with the rod along the path its ends' paths "
            "kink wherever the curvature changes (tandem works with a given path)",
        )
    bounds = scenario.bounds
    if bounds is None:  # Scenario.from_mapping refuses this already
        raise ScenarioError("bounds", "a planning problem needs workspace bounds")
    (sx, sy, sh), (gx, gy, gh) = problem.start, problem.goal
    if math.hypot(gx - sx, gy - sy) < 1e-6 and abs(math.remainder(gh - sh, math.tau)) < 1e-6:
        raise ScenarioError("problem.goal", "equals the start: there is nothing to plan")
    footprint = FormationFootprint(scenario.formation, settings, scenario.obstacles, bounds, scenario.height_m)
    shape = _shape(settings)
    for which, pose in (("start", problem.start), ("goal", problem.goal)):
        if not footprint.valid(np.array([pose])):
            closest = _pose_closest(scenario, shape, pose)
            where = closest.describe().replace(" at waypoint 0", "") if closest else "the bounds"
            raise ScenarioError(
                f"problem.{which}",
                f"the formation is in collision at the {which} (clearance_m = {settings.clearance_m} m): {where}",
            )
    return footprint


def _plan(
    scenario: Scenario, problem: PlanningProblem, settings: PlannerSettings, seed: int
) -> tuple[np.ndarray, np.ndarray, float, dict[str, float | int], ExactGeometry]:
    """Plan the load centre, resample it and re-check the result independently."""
    footprint = _problem_footprint(scenario, problem, settings)
    bounds = scenario.bounds
    shape = _shape(settings)
    turn_radius = footprint.turn_radius_m
    from methods.planning.ompl_planner import OmplPlanner  # OMPL and scipy: only where a world is planned

    try:
        polygons = [o.polygon for o in scenario.obstacles]
        planner = OmplPlanner(settings, footprint, bounds, turn_radius, polygons)
        result = planner.solve(problem.start, problem.goal, seed)
    except PlanningError as err:
        raise PlanningError(_diagnose(scenario, problem, settings, seed, str(err))) from err
    centre = _resample(result.pieces, scenario.waypoint_spacing_m)
    waypoint_s = _even_steps(sum(p.length_m for p in result.pieces), scenario.waypoint_spacing_m)
    ends = scenario.formation.end_points(centre)
    headings = scenario.formation.end_headings(centre[:1])[:, 0]
    # The re-check runs on the output waypoints and, between them, on the same path resampled
    # at RECHECK_SPACING_M at least, so a coarse waypoint spacing does not hide a contact.
    closest = None
    for spacing in sorted({scenario.waypoint_spacing_m, min(scenario.waypoint_spacing_m, RECHECK_SPACING_M)}):
        check_ends = (
            ends
            if spacing == scenario.waypoint_spacing_m
            else scenario.formation.end_points(_resample(result.pieces, spacing))
        )
        robot_headings = np.stack([waypoint_headings(check_ends[k]) for k in range(2)])
        found = closest_approach(check_ends, robot_headings, shape, scenario.obstacles, bounds, scenario.height_m)
        if found is not None and (closest is None or found.clearance_m < closest.clearance_m):
            closest = found
        if closest is not None and closest.clearance_m <= 0.0:
            raise PlanningError(
                f"{settings.name}: the trajectories resampled at {spacing} m fail the re-check: {closest.describe()}"
            )
    metrics: dict[str, float | int] = {
        "planning_time_s": result.planning_time_s,
        "simplify_time_s": result.simplify_time_s,
        "roadmap_vertices": result.roadmap_vertices,
        "path_length_ratio": result.path_length_ratio,
        "planning_cpu_s": result.planning_cpu_s,
        "min_clearance_m": closest.clearance_m if closest is not None else math.inf,
    }
    return ends, headings, result.length_m, metrics, (DubinsChain(result.pieces), waypoint_s)


def _shape(settings: PlannerSettings) -> FootprintShape:
    return FootprintShape(
        settings.footprint,
        settings.robot_radius_m,
        settings.robot_length_m,
        settings.robot_width_m,
        settings.footprint_offset_m,
    )


def _pose_closest(scenario: Scenario, shape: FootprintShape, pose: tuple[float, float, float]) -> Closest | None:
    ends = scenario.formation.end_points(np.array([pose]))
    headings = np.full((2, 1), pose[2])
    return closest_approach(ends, headings, shape, scenario.obstacles, scenario.bounds, scenario.height_m)


def _diagnose(scenario: Scenario, problem: PlanningProblem, settings: PlannerSettings, seed: int, reason: str) -> str:
    """Say whether the rod's length is what blocks the way: try a formation with a very short rod."""
    short = Formation(scenario.formation.kind, 1e-3)
    bounds = scenario.bounds
    world_bounds = bounds if bounds is not None else (0.0, 0.0, 1.0, 1.0)
    footprint = FormationFootprint(short, settings, scenario.obstacles, world_bounds, scenario.height_m)
    if not (footprint.valid(np.array([problem.start])) and footprint.valid(np.array([problem.goal]))):
        return reason
    polygons = [o.polygon for o in scenario.obstacles]
    from methods.planning.ompl_planner import OmplPlanner

    probe = OmplPlanner(settings, footprint, world_bounds, footprint.turn_radius_m, polygons)
    try:
        probe.solve(problem.start, problem.goal, seed)
    except PlanningError:
        return reason
    return (
        f"{reason}; load_length_m: the same robots without the rod got through in a second search, so "
        f"either the formation with a {scenario.load_length_m} m rod does not fit between the obstacles "
        f"or the search needs more time (planner.time_limit_s = {settings.time_limit_s} s)"
    )


def _resample(pieces: tuple[DubinsPath, ...], spacing_m: float) -> np.ndarray:
    """Poses at equal arc-length steps no longer than ``spacing_m`` along consecutive Dubins pieces."""
    lengths = np.array([p.length_m for p in pieces])
    cum = np.concatenate([[0.0], np.cumsum(lengths)])
    s = _even_steps(float(cum[-1]), spacing_m)
    which = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(pieces) - 1)
    out = np.empty((s.size, 4))
    for k, piece in enumerate(pieces):
        mask = which == k
        if np.any(mask):
            out[mask] = piece.at(np.clip(s[mask] - cum[k], 0.0, piece.length_m))
    return out


def _even_steps(total_m: float, spacing_m: float) -> np.ndarray:
    """Arc lengths [m] from 0 to ``total_m`` at equal steps no longer than ``spacing_m``."""
    n_steps = max(1, math.ceil(total_m / spacing_m - 1e-9))
    return np.linspace(0.0, total_m, n_steps + 1)


def _min_turn_radius(ends: np.ndarray) -> float:
    """Smallest circumradius in [m] of three consecutive waypoints over both end paths."""
    best = math.inf
    for k in range(ends.shape[0]):
        p = ends[k, :, :2]
        a, b, c = p[:-2], p[1:-1], p[2:]
        ab = np.linalg.norm(b - a, axis=1)
        bc = np.linalg.norm(c - b, axis=1)
        ca = np.linalg.norm(a - c, axis=1)
        cross = np.abs((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
        with np.errstate(divide="ignore", invalid="ignore"):
            r = np.where(cross > 1e-15, ab * bc * ca / (2.0 * cross), math.inf)
        if r.size:
            best = min(best, float(np.min(r)))
    return best


def _first_heading(points: np.ndarray) -> float:
    for p in points[1:]:
        d = p - points[0]
        if math.hypot(d[0], d[1]) > 1e-9:
            return math.atan2(d[1], d[0])
    return 0.0


def _polyline_length(points: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))
