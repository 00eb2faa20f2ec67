"""Scenarios, OMPL planning and post-processing into both robots' end-effector trajectories."""

from methods.planning.build_trajectories import build_trajectories, check_planning_inputs
from methods.planning.formation import Formation
from methods.planning.planned_trajectories import Obstacle
from methods.planning.planner_settings import PlannerSettings
from methods.planning.scenario import Scenario
from methods.planning.segment_path import PathSegment, SegmentPath

__all__ = [
    "Formation",
    "Obstacle",
    "PathSegment",
    "PlannerSettings",
    "Scenario",
    "SegmentPath",
    "build_trajectories",
    "check_planning_inputs",
]
