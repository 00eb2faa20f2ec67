"""The planner's vectorised checker against the plain point-by-point geometry of the re-check."""

import math

import numpy as np
import pytest

from bench.plan_benchmark import planner_settings
from methods.planning import Formation, Obstacle
from methods.planning.formation_footprint import FormationFootprint
from methods.planning.trajectory_check import FootprintShape, closest_approach

BOUNDS = (0.0, 0.0, 6.0, 5.0)
OBSTACLES = (
    Obstacle(np.array([[2.9, 0.0], [3.1, 0.0], [3.1, 1.8], [2.9, 1.8]]), 2.5, "wall"),
    Obstacle(np.array([[1.0, 3.0], [2.0, 3.5], [1.2, 4.2]]), 1.0, "triangle"),
    Obstacle(np.array([[4.0, 2.0], [5.0, 2.0], [5.0, 2.4], [4.4, 2.4], [4.4, 3.2], [4.0, 3.2]]), 1.0, "ell"),
    Obstacle(np.array([[1.0, 1.0], [1.6, 1.0], [1.6, 1.6], [1.0, 1.6]]), 0.1, "low_crate"),
)


def _reference(fp_settings, poses, obstacles=OBSTACLES, bounds=BOUNDS, kind="side_by_side"):
    formation = Formation(kind, 0.65)
    ends = formation.end_points(poses)
    headings = np.stack([poses[:, 2], poses[:, 2]])
    shape = FootprintShape(
        fp_settings.footprint,
        fp_settings.robot_radius_m,
        fp_settings.robot_length_m,
        fp_settings.robot_width_m,
        fp_settings.footprint_offset_m,
    )
    out = []
    for i in range(len(poses)):
        closest = closest_approach(ends[:, i : i + 1], headings[:, i : i + 1], shape, obstacles, bounds, 0.2)
        out.append(closest.clearance_m)
    return np.array(out)


@pytest.mark.parametrize(
    "settings",
    [
        planner_settings(clearance_m=0.05),
        planner_settings(clearance_m=0.0),
        planner_settings(clearance_m=0.05, footprint_offset_m=0.15),
        planner_settings(clearance_m=0.05, footprint="box"),
    ],
    ids=["disc", "disc_no_clearance", "disc_offset", "box"],
)
@pytest.mark.parametrize("kind", ["side_by_side", "tandem"])
def test_checker_agrees_with_the_independent_geometry(settings, kind):
    formation = Formation(kind, 0.65)
    fp = FormationFootprint(formation, settings, OBSTACLES, BOUNDS, 0.2)
    rng = np.random.default_rng(7)
    poses = rng.uniform([0.0, 0.0, -math.pi], [6.0, 5.0, math.pi], (600, 3))
    mask = fp.valid_mask(poses)
    scalar = np.array([fp.valid_pose(*p) for p in poses])
    np.testing.assert_array_equal(mask, scalar)
    clearance = _reference(settings, poses, kind=kind)
    c = settings.clearance_m
    # valid means the clearance is kept for sure ...
    assert np.all(clearance[mask] >= c - 1e-9)
    # ... and the checker refuses only what is closer than the clearance plus its sampling margin
    assert np.all(clearance[~mask] < c + 0.03)
    assert 0.1 < mask.mean() < 0.9


def test_the_rod_passes_over_low_obstacles_but_the_robots_do_not():
    settings = planner_settings(clearance_m=0.02)
    low = (Obstacle(np.array([[0.95, -0.05], [1.05, -0.05], [1.05, 0.05], [0.95, 0.05]]), 0.1, "curb"),)
    fp = FormationFootprint(Formation("side_by_side", 0.65), settings, low, (-2, -2, 4, 4), 0.2)
    # the curb sits under the middle of the rod, between the robots: fine
    assert fp.valid_pose(1.0, 0.0, 0.0)
    # the same curb as a tall post stops the rod
    tall = (Obstacle(low[0].polygon, 1.0, "post"),)
    assert not FormationFootprint(Formation("side_by_side", 0.65), settings, tall, (-2, -2, 4, 4), 0.2).valid_pose(
        1.0, 0.0, 0.0
    )
    # and under a robot the low curb collides
    assert not fp.valid_pose(1.0, 0.325, 0.0)


def test_bounds_are_walls():
    settings = planner_settings(clearance_m=0.05)
    fp = FormationFootprint(Formation("side_by_side", 0.65), settings, (), (0.0, 0.0, 2.0, 2.0), 0.2)
    assert fp.valid_pose(1.0, 1.0, 0.0)
    # heading east, the robots sit at y = 1 +- 0.325 and need 0.27 to the walls
    assert fp.valid_pose(1.0, 0.6, 0.0)
    assert not fp.valid_pose(1.0, 0.58, 0.0)
    assert not fp.valid_pose(1.0, 1.0 + 0.41, 0.0)


def test_no_obstacles_no_bounds():
    fp = FormationFootprint(Formation("tandem", 0.65), planner_settings(), (), None, 0.2)
    assert fp.valid_pose(100.0, -50.0, 1.0) and fp.valid(np.zeros((5, 3)))


def test_a_valid_motion_keeps_the_clearance_between_its_checked_poses():
    """A robot's disc passing an obstacle's corner midway between two checked poses: no dip below clearance_m.

    Swept across the offsets at which the corner comes closest to the clearance: wherever the
    motion validator accepts the motion, the motion sampled every millimetre keeps the clearance.
    """
    from ompl import base as ob

    from methods.planning.dubins_motion_validator import DubinsMotionValidator
    from methods.planning.dubins_path import shortest_dubins

    settings = planner_settings(clearance_m=0.05)
    formation = Formation("side_by_side", 0.65)
    start, goal = (0.0, 0.0, 0.0), (1.2, 0.0, 0.0)
    probe = FormationFootprint(formation, settings, (), None, 0.2)
    validator = DubinsMotionValidator(ob.SpaceInformation(ob.SE2StateSpace()), probe, probe.turn_radius_m, 0.06)
    spacing = 1.2 / math.ceil(1.2 / validator.path_step_m - 1e-12)
    corner_x = 10.5 * spacing  # midway between two checked poses
    side = formation.end_points(np.array([start]))[:, 0, 1].max()  # the end on the +y side
    accepted = 0
    for gap in np.arange(0.045, 0.056, 0.0002):
        y = side + settings.robot_radius_m + gap  # the corner's least distance from the disc
        diamond = np.array([[corner_x, y], [corner_x + 1, y + 1], [corner_x, y + 2], [corner_x - 1, y + 1]])
        obstacle = Obstacle(diamond, 1.0)
        fp = FormationFootprint(formation, settings, (obstacle,), None, 0.2)
        validator.footprint = fp
        validator.lengths.clear()
        if not math.isfinite(validator.forward_length(start, goal)):
            continue
        accepted += 1
        dense = shortest_dubins(start, goal, probe.turn_radius_m).sample(1e-3)[:, :3]
        closest = _reference(settings, dense, obstacles=(obstacle,), bounds=None).min()
        assert closest >= settings.clearance_m - 1e-12, gap
    assert accepted >= 10  # the sweep reaches the offsets the validator accepts


def test_a_validator_checking_coarser_than_its_footprint_is_refused():
    from ompl import base as ob

    from methods.planning.dubins_motion_validator import DubinsMotionValidator

    fp = FormationFootprint(Formation("side_by_side", 0.65), planner_settings(), (), None, 0.2)
    si = ob.SpaceInformation(ob.SE2StateSpace())
    with pytest.raises(ValueError, match="steps <= 0.06 m"):
        DubinsMotionValidator(si, fp, fp.turn_radius_m, 0.1)
    with pytest.raises(ValueError, match="radius >= 0.625 m"):
        DubinsMotionValidator(si, fp, 0.5, 0.06)


def test_the_clearance_also_holds_across_a_junction_of_dubins_pieces():
    """An offset footprint turns a corner where an arc meets the straight: checks must not span it.

    The motion and the obstacle (a tiny triangle) are a case found by a search for the worst
    obstacle spot next to a point's path between two checked poses: with the checks spaced
    evenly over the whole motion, one interval spanned the junction, the validator accepted the
    motion, and the footprint came within 0.04988 m of the obstacle.
    """
    from ompl import base as ob

    from methods.planning.dubins_motion_validator import DubinsMotionValidator
    from methods.planning.dubins_path import shortest_dubins

    settings = planner_settings(clearance_m=0.05, footprint_offset_m=0.15)
    formation = Formation("side_by_side", 0.65)
    start, goal = (0.0, 0.0, 0.0), (0.5947164402830869, 0.0321636624791399, -0.302419951526423)
    corner = np.array([-0.09028813509693774, 0.02966842027566835])
    obstacle = Obstacle(corner + 1e-4 * np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]), 1.0)
    fp = FormationFootprint(formation, settings, (obstacle,), None, 0.2)
    validator = DubinsMotionValidator(ob.SpaceInformation(ob.SE2StateSpace()), fp, fp.turn_radius_m, 0.06)
    path = shortest_dubins(start, goal, fp.turn_radius_m)
    assert path.word == "LSR"
    if math.isfinite(validator.forward_length(start, goal)):
        dense = path.sample(1e-4)[:, :3]
        closest = _reference(settings, dense, obstacles=(obstacle,), bounds=None).min()
        assert closest >= settings.clearance_m - 1e-12


def test_sampling_by_piece_keeps_the_junctions_and_the_step():
    from methods.planning.dubins_path import shortest_dubins

    path = shortest_dubins((0.0, 0.0, 0.0), (0.5947, 0.0322, -0.3024), 0.625)
    poses = path.sample_by_piece(0.03)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(poses[:, :2], axis=0), axis=1))])
    assert np.all(np.diff(s) > 0) and np.diff(s).max() <= 0.03 + 1e-12  # chords no longer than the arcs
    junctions = np.cumsum(path.pieces)[:-1] * path.radius_m
    for j in junctions[np.array(path.pieces[:-1]) > 0]:
        np.testing.assert_allclose(path.at(np.array([j]))[0, :3], poses[np.argmin(np.abs(s - j)), :3], atol=1e-9)
    np.testing.assert_allclose(poses[[0, -1], :3], path.at(np.array([0.0, path.length_m]))[:, :3], atol=1e-12)
