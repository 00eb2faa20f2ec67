import math

import numpy as np
import pytest
from ompl import base as ob

from bench.plan_benchmark import planner_settings
from methods.planning import Formation, Obstacle
from methods.planning.dubins_motion_validator import DubinsMotionValidator
from methods.planning.formation_footprint import FormationFootprint
from methods.planning.path_smoothing import best_headings, path_length, smooth_path


def _validator(obstacles=()):
    space = ob.SE2StateSpace()
    si = ob.SpaceInformation(space)
    fp = FormationFootprint(Formation("side_by_side", 0.65), planner_settings(), obstacles, (-5, -5, 10, 5), 0.2)
    v = DubinsMotionValidator(si, fp, 0.625, 0.06)
    v.either_way = False
    return v


def test_open_floor_collapses_to_one_motion():
    v = _validator()
    path = [(0.0, 0.0, 0.0), (1.0, 0.5, math.pi), (2.0, -0.5, -2.0), (4.0, 0.0, 0.0)]
    assert math.isfinite(path_length(path, v))
    out = smooth_path(path, v, 0.625, 10)
    assert out == [path[0], path[-1]]
    assert path_length(out, v) == pytest.approx(4.0)


def test_headings_are_chosen_together_and_never_lengthen():
    wall = (Obstacle(np.array([[1.5, -0.2], [2.5, -0.2], [2.5, 5.0], [1.5, 5.0]]), 1.0, "wall"),)
    v = _validator(wall)
    path = [(0.0, -1.5, 0.0), (2.0, -1.8, math.pi / 2), (4.0, -1.5, 0.0)]  # the middle vertex faces north
    before = path_length(path, v)
    better = best_headings(path, v)
    assert better[0] == path[0] and better[-1] == path[-1] and better[1][:2] == path[1][:2]
    assert path_length(better, v) < before
    smoothed = smooth_path(path, v, 0.625, 10)
    assert path_length(smoothed, v) <= path_length(better, v) + 1e-9
