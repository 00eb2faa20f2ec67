"""Each bad input of issue 3 gets one error naming the scenario key (malformed) or a failed plan (no solution)."""

import copy
import dataclasses

import pytest

from bench.group_registries import PLANNERS
from bench.plan_benchmark import planner_settings
from methods.errors import ConfigError, PlanningError, ScenarioError
from methods.planning import Scenario, build_trajectories


@pytest.fixture
def doorway(conf_group):
    return conf_group("scenario", "doorway")


@pytest.fixture
def prm(conf_group):
    return conf_group("planner", "prm")


def _raises(exc, scenario, planner=None, seed=0):
    with pytest.raises(exc) as err:
        build_trajectories(scenario, planner or planner_settings(), seed)
    return err.value


def test_start_in_collision(doorway, prm):
    doorway["problem"]["start"] = [3.0, 1.0, 0.0]  # inside the lower wall
    err = _raises(ScenarioError, doorway, prm)
    assert err.key == "problem.start" and "wall_lower" in err.problem


def test_goal_in_collision(doorway, prm):
    doorway["problem"]["goal"] = [5.8, 4.0, 0.0]  # the right robot would stand in the bounds
    err = _raises(ScenarioError, doorway, prm)
    assert err.key == "problem.goal" and "bounds" in err.problem


def test_hitting_the_safety_time_limit_is_a_failure_that_says_so(doorway, prm):
    doorway["obstacles"].append(
        {"name": "door_shut", "polygon": [[2.9, 1.8], [3.1, 1.8], [3.1, 3.2], [2.9, 3.2]], "height_m": 2.5}
    )
    prm = dataclasses.replace(prm, time_limit_s=1e-4)  # checked after the first round of the roadmap: surely hit
    err = _raises(PlanningError, doorway, prm)
    assert "safety time limit time_limit_s = 0.0001 s was hit" in str(err)


def test_ompl_prm_without_a_path_within_its_time_limit(doorway, prm):
    doorway["obstacles"].append(
        {"name": "door_shut", "polygon": [[2.9, 1.8], [3.1, 1.8], [3.1, 3.2], [2.9, 3.2]], "height_m": 2.5}
    )
    prm = dataclasses.replace(prm, name="ompl_prm", time_limit_s=0.2)
    err = _raises(PlanningError, doorway, prm)
    assert "no path" in str(err)


def test_goal_that_no_path_reaches(doorway, prm):
    doorway["obstacles"].append(
        {"name": "door_shut", "polygon": [[2.9, 1.8], [3.1, 1.8], [3.1, 3.2], [2.9, 3.2]], "height_m": 2.5}
    )
    prm = dataclasses.replace(prm, max_roadmap_vertices=150, time_limit_s=60.0)
    err = _raises(PlanningError, doorway, prm)
    assert "no path" in str(err) and "max_roadmap_vertices = 150" in str(err)
    assert "load_length_m" not in str(err)  # nothing gets through: not the rod's fault


def test_load_length_that_does_not_fit(doorway, prm):
    # a door 0.8 m wide: each robot alone passes, the 1.09 m formation does not
    doorway["obstacles"][0]["polygon"] = [[2.9, 0.0], [3.1, 0.0], [3.1, 2.1], [2.9, 2.1]]
    doorway["obstacles"][1]["polygon"] = [[2.9, 2.9], [3.1, 2.9], [3.1, 5.0], [2.9, 5.0]]
    prm = dataclasses.replace(prm, max_roadmap_vertices=300, time_limit_s=60.0)
    err = _raises(PlanningError, doorway, prm)
    assert "load_length_m" in str(err) and "does not fit" in str(err) and "planner.time_limit_s" in str(err)


@pytest.mark.parametrize(
    ("polygon", "problem"),
    [
        ([[0.0, 0.0], [1.0, 0.0]], "at least 3 vertices"),
        ([[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]], "self-intersecting"),
    ],
)
def test_bad_polygons(doorway, polygon, problem):
    doorway["obstacles"][1]["polygon"] = polygon
    err = _raises(ScenarioError, doorway)
    assert err.key == "obstacles[1].polygon" and problem in err.problem


def test_non_positive_radius_and_zero_arc(conf_group):
    paper = conf_group("scenario", "paper_semicircle")
    bad = copy.deepcopy(paper)
    bad["path"]["segments"][1]["arc"]["radius"] = -1.0
    err = _raises(ScenarioError, bad)
    assert err.key == "path.segments[1].arc.radius"
    bad = copy.deepcopy(paper)
    bad["path"]["segments"][1]["arc"]["angle_deg"] = 0.0
    err = _raises(ScenarioError, bad)
    assert err.key == "path.segments[1].arc.angle_deg" and "zero angle" in err.problem


def test_arc_too_tight_for_the_inner_end(conf_group):
    paper = conf_group("scenario", "paper_semicircle")
    paper["path"]["segments"][1]["arc"]["radius"] = 0.3  # < l/2: the inner end would run backwards
    err = _raises(ScenarioError, paper)
    assert err.key == "path.segments[1].arc.radius" and "half the load length" in err.problem


def test_other_malformed_scenarios(conf_group, doorway):
    paper = conf_group("scenario", "paper_semicircle")
    for key, value, expect in [
        ("load_length_m", 0.0, "load_length_m"),
        ("height_m", -0.2, "height_m"),
        ("formation", "echelon", "formation"),
        ("bounds", [1.0, 0.0, 0.0, 1.0], "bounds"),
        ("colour", "red", "colour"),
    ]:
        bad = dict(paper, **{key: value})
        assert _raises(ScenarioError, bad).key == expect
    both = dict(paper, problem={"start": [0, 0, 0], "goal": [1, 1, 0]})
    assert "exactly one of" in _raises(ScenarioError, both).problem
    no_bounds = dict(doorway, bounds=None)
    assert _raises(ScenarioError, no_bounds).key == "bounds"
    doorway["obstacles"][0]["height_m"] = 0.0
    assert _raises(ScenarioError, doorway).key == "obstacles[0].height_m"


def test_waypoint_lists():
    base = {"name": "w", "load_length_m": 0.5, "height_m": 0.2}
    good = dict(
        base,
        waypoints={
            "robot1": [[0, 0.25], [1, 0.25], [2, 0.25, 0.3]],
            "robot2": [[0, -0.25], [1, -0.25], [2, -0.25, 0.3]],
        },
    )
    planned = build_trajectories(good, planner_settings(), 0)
    assert planned.waypoints.shape == (2, 3, 3) and planned.waypoints[0, 2, 2] == 0.3
    assert planned.start_poses[0].theta == pytest.approx(0.0)
    short = dict(base, waypoints={"robot1": [[0, 0.25], [1, 0.25]], "robot2": [[0, -0.25]]})
    assert _raises(ScenarioError, short).key == "waypoints.robot2"
    uneven = dict(base, waypoints={"robot1": [[0, 0.25], [1, 0.25]], "robot2": [[0, -0.25], [1, -0.25], [2, -0.25]]})
    assert _raises(ScenarioError, uneven).key == "waypoints.robot2"
    stretched = dict(base, waypoints={"robot1": [[0, 0.25], [1, 0.25]], "robot2": [[0, -0.25], [1, -0.45]]})
    err = _raises(ScenarioError, stretched)
    assert err.key == "waypoints.robot2[1]" and "load_length_m" in err.problem
    not_a_number = dict(base, waypoints={"robot1": [[0, "x"], [1, 0.25]], "robot2": [[0, -0.25], [1, -0.25]]})
    assert _raises(ScenarioError, not_a_number).key == "waypoints.robot1[0][1]"


def test_planner_choices(doorway, prm, conf_group):
    with pytest.raises(ConfigError) as err:
        PLANNERS.parse({"name": "lazyprm"})
    assert err.value.key == "planner.name"
    assert "bitstar, fmt, none, ompl_prm, prm, prmstar, rrtconnect" in err.value.problem  # OMPL 2.0's: no LazyPRM
    with pytest.raises(ConfigError) as err:
        build_trajectories(doorway, conf_group("planner", "none"), 0)
    assert err.value.key == "planner.name" and "planning problem" in err.value.problem
    with pytest.raises(ConfigError) as err:
        planner_settings(neighbours=0)
    assert err.value.key == "planner.neighbours"
    with pytest.raises(ConfigError) as err:
        planner_settings(turbo=True)
    assert err.value.key == "planner.turbo"


def test_tandem_planning_problem_is_refused(doorway, prm):
    doorway["formation"] = "tandem"
    assert _raises(ScenarioError, doorway, prm).key == "formation"


def test_scenario_errors_are_config_errors():
    # the CLI turns ConfigError (and so ScenarioError) into one line and exit status 2
    assert issubclass(ScenarioError, ConfigError)
    with pytest.raises(ScenarioError):
        Scenario.from_mapping({"name": "x"})


def test_a_given_path_through_an_obstacle_is_refused(conf_group):
    paper = conf_group("scenario", "paper_semicircle")
    paper["obstacles"] = [
        {"name": "bin", "polygon": [[-0.2, 1.0], [0.2, 1.0], [0.2, 1.4], [-0.2, 1.4]], "height_m": 0.5}
    ]
    err = _raises(ScenarioError, paper)
    assert err.key == "path" and "bin" in err.problem
    paper["obstacles"][0]["polygon"] = [[-0.2, -0.2], [0.2, -0.2], [0.2, 0.2], [-0.2, 0.2]]  # inside the turn
    planned = build_trajectories(paper, planner_settings(), 0)
    # inner robot disc edge at 1.0 - 0.22 m from the centre, box corner at 0.2 * sqrt(2) m
    assert planned.metrics["min_clearance_m"] == pytest.approx(0.78 - 0.2 * 2**0.5, abs=0.01)


def test_inputs_can_be_checked_without_planning(conf_group, doorway, prm):
    from methods.planning import check_planning_inputs

    for name in ("doorway", "paper_semicircle", "tandem"):
        assert check_planning_inputs(conf_group("scenario", name), prm) is None
    doorway["problem"]["start"] = [3.0, 1.0, 0.0]
    with pytest.raises(ScenarioError) as err:
        check_planning_inputs(doorway, prm)
    assert err.value.key == "problem.start"
    with pytest.raises(ConfigError) as err:
        check_planning_inputs(conf_group("scenario", "doorway"), conf_group("planner", "none"))
    assert err.value.key == "planner.name"
