"""Every shipped scenario plans into trajectories the bases can follow, and never touches an obstacle.

The clearance is re-checked from the output waypoints with `trajectory_check` (plain geometry,
not the planner's vectorised checker).
"""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from methods.errors import PlanningError
from methods.planning import build_trajectories
from methods.planning.trajectory_check import FootprintShape, closest_approach, waypoint_headings

CONF = Path(__file__).resolve().parents[3] / "conf"
SCENARIOS = sorted(p.stem for p in (CONF / "scenario").glob("*.yaml"))
PLANNING_WORLDS = (
    "corridor_bend",
    "warehouse_aisles",
    "doorway",
    "pillar_grid",
    "l_bend",
    "slalom",
    "dead_end",
)
GIVEN_PATHS = ("paper_semicircle", "s_curve", "tight_turn", "tandem")


def test_the_shipped_set():
    assert set(SCENARIOS) == set(PLANNING_WORLDS) | set(GIVEN_PATHS)


def _circumradii(points):
    a, b, c = points[:-2], points[1:-1], points[2:]
    ab, bc, ca = (np.linalg.norm(u - v, axis=1) for u, v in ((b, a), (c, b), (a, c)))
    cross = np.abs((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0]))
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(cross > 1e-12, ab * bc * ca / (2 * cross), np.inf)


def check_trajectories(scenario, planner, planned):
    w = planned.waypoints
    assert w.shape[0] == 2 and w.shape[2] == 3 and planned.n_waypoints >= 2
    np.testing.assert_allclose(w[:, :, 2], scenario["height_m"])
    np.testing.assert_allclose(np.linalg.norm(w[0, :, :2] - w[1, :, :2], axis=1), scenario["load_length_m"], atol=1e-9)
    centre = 0.5 * (w[0, :, :2] + w[1, :, :2])
    assert np.linalg.norm(np.diff(centre, axis=0), axis=1).max() <= scenario["waypoint_spacing_m"] + 1e-9
    for k in range(2):
        pose = planned.start_poses[k]
        np.testing.assert_allclose([pose.x, pose.y], w[k, 0, :2])
        first_step = w[k, 1, :2] - w[k, 0, :2]
        # the first chord turns away from the tangent by about half the turn over one step
        tolerance = 0.6 * scenario["waypoint_spacing_m"] / 0.625 + 0.05
        assert math.cos(pose.theta - math.atan2(first_step[1], first_step[0])) > math.cos(tolerance)
    if scenario.get("problem"):
        start, goal = scenario["problem"]["start"], scenario["problem"]["goal"]
        np.testing.assert_allclose(centre[0], start[:2], atol=1e-9)
        np.testing.assert_allclose(centre[-1], goal[:2], atol=1e-9)
        radius = planner.min_turn_radius_m
        for k in range(2):
            assert _circumradii(w[k, :, :2]).min() >= radius - 1e-6
        shape = FootprintShape(
            planner.footprint,
            planner.robot_radius_m,
            planner.robot_length_m,
            planner.robot_width_m,
            planner.footprint_offset_m,
        )
        headings = np.stack([waypoint_headings(w[k]) for k in range(2)])
        closest = closest_approach(w, headings, shape, planned.obstacles, planned.bounds, scenario["height_m"])
        assert closest.clearance_m > 0.0, closest.describe()
        assert closest.clearance_m >= planned.metrics["min_clearance_m"] - 1e-12
        # between the planner's checked poses too: the re-check resamples the path every 5 cm
        assert planned.metrics["min_clearance_m"] >= planner.clearance_m - 1e-12, closest.describe()
        m = planned.metrics
        assert m["planning_time_s"] > 0 and m["roadmap_vertices"] >= 2 and m["path_length_m"] > 0
        assert m["path_length_m"] >= math.dist(start[:2], goal[:2])


@pytest.mark.parametrize("name", GIVEN_PATHS)
def test_given_paths_with_any_planner(conf_group, name):
    scenario = conf_group("scenario", name)
    planned = build_trajectories(scenario, conf_group("planner", "none"), 0)
    check_trajectories(scenario, conf_group("planner", "none"), planned)
    same = build_trajectories(scenario, conf_group("planner", "prm"), 5)
    np.testing.assert_array_equal(planned.waypoints, same.waypoints)


@pytest.mark.parametrize("name", PLANNING_WORLDS)
def test_prm_plans_every_world(conf_group, name):
    scenario, planner = conf_group("scenario", name), conf_group("planner", "prm")
    fine = dict(scenario, waypoint_spacing_m=0.03)  # the same plan, re-checked between the waypoints too
    planned = build_trajectories(scenario, planner, 0)
    check_trajectories(scenario, planner, planned)
    check_trajectories(fine, planner, build_trajectories(fine, planner, 0))
    assert planned.metrics["path_length_ratio"] >= 1.0 - 1e-9  # no path beats the obstacle-free Dubins path


def test_the_dead_end_is_not_entered(conf_group):
    """No plan's formation gets into the closed corridor (it could not turn round in it)."""
    scenario, planner = conf_group("scenario", "dead_end"), conf_group("planner", "prm")
    for seed in range(3):
        w = build_trajectories(scenario, planner, seed).waypoints
        centre = 0.5 * (w[0, :, :2] + w[1, :, :2])
        inside = (centre[:, 0] > 3.5) & (centre[:, 0] < 6.5) & (centre[:, 1] < 2.2)
        assert not inside.any(), centre[inside][:3]


@pytest.mark.parametrize("name", PLANNING_WORLDS[:3])
@pytest.mark.parametrize("planner_name", ["ompl_prm", "prmstar"])
def test_planning_worlds_short(conf_group, name, planner_name):
    # A roadmap-size limit instead of the wall clock: the same result on a busy machine.
    scenario = conf_group("scenario", name)
    planner = dataclasses.replace(conf_group("planner", planner_name), time_limit_s=60.0, max_roadmap_vertices=1000)
    fine = dict(scenario, waypoint_spacing_m=0.03)  # the same plan, re-checked between the waypoints too
    for seed in range(2):
        check_trajectories(scenario, planner, build_trajectories(scenario, planner, seed))
        check_trajectories(fine, planner, build_trajectories(fine, planner, seed))


def test_rrtconnect_result_is_checked_too(conf_group):
    scenario, planner = conf_group("scenario", "doorway"), conf_group("planner", "rrtconnect")
    for seed in range(3):
        try:
            planned = build_trajectories(scenario, planner, seed)
        except PlanningError:
            continue
        check_trajectories(scenario, planner, planned)
        return
    pytest.fail("rrtconnect solved none of 3 seeds of the doorway")


def test_a_seed_reproduces_its_plan(conf_group):
    scenario, planner = conf_group("scenario", "corridor_bend"), conf_group("planner", "prm")
    a = build_trajectories(scenario, planner, 3)
    b = build_trajectories(scenario, planner, 3)
    np.testing.assert_array_equal(a.waypoints, b.waypoints)
    assert a.metrics["roadmap_vertices"] == b.metrics["roadmap_vertices"]
    c = build_trajectories(scenario, planner, 4)
    assert c.waypoints.shape != a.waypoints.shape or not np.array_equal(c.waypoints, a.waypoints)


def _checked_plans(scenario, planner, seeds) -> int:
    """How many of ``seeds`` plan; each plan found passes `check_trajectories`."""
    solved = 0
    for seed in seeds:
        try:
            planned = build_trajectories(scenario, planner, seed)
        except PlanningError:
            continue
        solved += 1
        check_trajectories(scenario, planner, planned)
    return solved


@pytest.mark.slow
@pytest.mark.parametrize("name", PLANNING_WORLDS)
def test_prm_solves_every_world_in_95_percent_of_20_seeds(conf_group, name):
    scenario, planner = conf_group("scenario", name), conf_group("planner", "prm")
    assert _checked_plans(scenario, planner, range(20)) >= 19


ACCEPTANCE = Path(__file__).resolve().parent / "data" / "acceptance_worlds"


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(p.stem for p in (ACCEPTANCE / "scenario").glob("*.yaml")))
def test_prm_solves_the_acceptance_worlds_in_95_percent_of_20_seeds(name):
    """Worlds of the shipped kinds, not shipped, kept to check the planner is not tuned to the shipped ones."""
    from bench.plan_benchmark import load_group, planner_settings

    scenario, planner = load_group("scenario", name, [ACCEPTANCE]), planner_settings("prm")
    assert _checked_plans(scenario, planner, range(20)) >= 19


def test_a_slow_machine_gets_the_same_improved_path(conf_group, monkeypatch):
    """OMPL's PRM: the clock bounds only the search for a first path; the improvement after it is bounded by size.

    A fake clock jumps far past the time limit the moment the first path is found (as on a
    machine much slower than this one); the plan must be the one a fast machine makes.
    """
    import time as real_time

    from methods.planning import ompl_planner

    scenario, planner = conf_group("scenario", "doorway"), conf_group("planner", "ompl_prm")
    fast = build_trajectories(scenario, planner, 1)
    offset = [0.0]

    class SlowClock:
        @staticmethod
        def perf_counter():
            return real_time.perf_counter() + offset[0]

        @staticmethod
        def process_time():
            return real_time.process_time()

    query = ompl_planner.OmplPlanner._query

    def first_path_then_late(self, *args):
        found = query(self, *args)
        if found is not None:
            offset[0] += 10.0 * planner.time_limit_s
        return found

    monkeypatch.setattr(ompl_planner, "time", SlowClock)
    monkeypatch.setattr(ompl_planner.OmplPlanner, "_query", first_path_then_late)
    slow = build_trajectories(scenario, planner, 1)
    assert offset[0] > 0.0  # the clock did jump
    np.testing.assert_array_equal(slow.waypoints, fast.waypoints)
    assert slow.metrics["roadmap_vertices"] == fast.metrics["roadmap_vertices"]
