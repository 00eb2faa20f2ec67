"""The exact desired curves (reference=exact): on the path's own geometry, the rod's length at every s."""

from __future__ import annotations

import math

import numpy as np
import pytest

from bench.plan_benchmark import planner_settings
from methods.mpc.reference_trajectory import ReferenceTrajectory
from methods.planning import build_trajectories
from methods.planning.desired_curves import CurveView, DesiredCurves, DubinsChain, desired_trajectories
from methods.planning.dubins_path import shortest_dubins
from methods.planning.formation import Formation
from methods.planning.polyline import Polyline

SEMICIRCLE = {
    "name": "semicircle", "load_length_m": 0.65, "height_m": 0.2, "formation": "side_by_side",
    "waypoint_spacing_m": 0.25,
    "path": {"start": [1.325, -1.0, 90.0], "segments": [{"line": 1.0}, {"arc": {"radius": 1.325, "angle_deg": 180}},
                                                      {"line": 1.0}]},
}


@pytest.fixture(scope="module")
def planned():
    return build_trajectories(SEMICIRCLE, planner_settings("none"), 0)


def test_curves_pass_through_the_waypoints(planned) -> None:
    curves = planned.curves
    assert isinstance(curves, DesiredCurves)
    np.testing.assert_allclose(curves.points(curves.waypoint_s), planned.waypoints, atol=1e-12)


def test_the_two_curves_are_the_rods_length_apart_everywhere(planned) -> None:
    s = np.random.default_rng(0).uniform(0.0, planned.curves.length_m, 500)
    p = planned.curves.points(s)
    np.testing.assert_allclose(np.linalg.norm(p[0] - p[1], axis=1), 0.65, atol=1e-12)


def test_the_polyline_between_waypoints_is_shorter_than_the_rod(planned) -> None:
    """The sag the exact reference removes: midpoints of corresponding chords on the arc are < l apart."""
    w = planned.waypoints
    mid = 0.5 * (w[:, 1:] + w[:, :-1])
    sag = 0.65 - np.linalg.norm(mid[0] - mid[1], axis=1)
    assert sag.max() == pytest.approx(0.65 * (1 - math.cos(0.25 / 1.325 / 2)), rel=0.05)  # 2.9 mm on the arc


def test_projection_lands_on_the_arc(planned) -> None:
    """A point off the inner arc (radius 1 m about the origin) projects radially onto it."""
    view = CurveView(planned.curves, 0)
    query = 1.02 * np.array([math.cos(1.0), math.sin(1.0)])
    found = view.project(query)
    assert np.hypot(found.point[0], found.point[1]) == pytest.approx(1.0, abs=1e-11)
    assert math.atan2(found.point[1], found.point[0]) == pytest.approx(1.0, abs=1e-7)  # nanometres along the arc
    assert found.distance == pytest.approx(0.02, abs=1e-13)
    chord = Polyline(planned.waypoints[0]).project(query)
    assert chord.distance > found.distance + 1e-4  # the polyline's chord lies inside the arc


def test_projection_respects_the_waypoint_window(planned) -> None:
    view = CurveView(planned.curves, 0)
    far = planned.waypoints[0, 10]
    found = view.project(far, first=0, last=1)
    assert found.segment == 1 and found.fraction == pytest.approx(1.0)


def test_dubins_chain_is_one_path() -> None:
    a = shortest_dubins((0.0, 0.0, 0.0), (2.0, 1.0, math.pi / 2), 0.8)
    b = shortest_dubins(tuple(a.at(np.array([a.length_m]))[0, :3]), (3.0, 3.0, math.pi), 0.8)
    chain = DubinsChain([a, b])
    assert chain.length_m == pytest.approx(a.length_m + b.length_m)
    np.testing.assert_allclose(chain.sample(np.array([a.length_m + 0.1]))[0], b.at(np.array([0.1]))[0], atol=1e-12)
    curves = DesiredCurves(chain, Formation("side_by_side", 0.65), 0.2, np.linspace(0, chain.length_m, 9))
    s = np.linspace(0, chain.length_m, 77)
    np.testing.assert_allclose(np.linalg.norm(np.diff(curves.points(s), axis=0)[0], axis=1), 0.65, atol=1e-12)


def test_exact_reference_keeps_the_rod_length_between_waypoints(planned) -> None:
    """Both robots' r(t) along the exact curves, timed like the polyline's: l at every instant."""
    times = ReferenceTrajectory.synchronised_times(planned.waypoints, 0.15)
    views = desired_trajectories(planned, "exact")
    refs = [ReferenceTrajectory(planned.waypoints[a], times).following(views[a].points, planned.curves.waypoint_s)
            for a in range(2)]
    polyline = [ReferenceTrajectory(planned.waypoints[a], times) for a in range(2)]
    t = np.linspace(0.0, times[-1], 2001)
    exact_gap = np.linalg.norm(refs[0].sample(t) - refs[1].sample(t), axis=1) - 0.65
    poly_gap = np.linalg.norm(polyline[0].sample(t) - polyline[1].sample(t), axis=1) - 0.65
    assert np.abs(exact_gap).max() < 1e-12
    assert np.abs(poly_gap).max() > 2.5e-3  # the paper's reference alone: 2.8 mm (issue 14)
    np.testing.assert_allclose(refs[0].sample(times), planned.waypoints[0], atol=1e-12)


def test_waypoint_lists_have_no_geometry_beyond_their_points() -> None:
    scenario = {"name": "w", "load_length_m": 0.65, "height_m": 0.2,
                "waypoints": {"robot1": [[0, 0.325, 0.2], [1, 0.325, 0.2]],
                              "robot2": [[0, -0.325, 0.2], [1, -0.325, 0.2]]}}
    planned = build_trajectories(scenario, planner_settings("none"), 0)
    assert planned.curves is None
    assert all(isinstance(t, Polyline) for t in desired_trajectories(planned, "exact"))


def test_one_robots_points_are_both_robots_points_to_the_bit(planned) -> None:
    """`robot_points` (what a projection refines on) computes `points()[robot]` and nothing else."""
    curves = planned.curves
    s = np.linspace(0.0, curves.length_m, 777)
    both = curves.points(s)
    for robot in (0, 1):
        assert np.array_equal(curves.robot_points(robot, s), both[robot])
